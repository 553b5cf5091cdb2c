# Vehicle models of the UAV team world (lib/sim). SI units: kg, m, s, N, rad, J.
# The values are the built-in defaults; a test keeps this file and the code in step.

# A 1.5 kg quadrotor in X configuration (F450 class, 10-inch propellers, 4S battery).
multirotor:
  mass: 1.5                  # kg
  arm: 0.225                 # m, centre to rotor
  k_thrust: 8.5e-6           # N/(rad/s)^2: rotor thrust k_f w^2 (hover at 657 rad/s)
  k_torque: 1.4e-7           # N m/(rad/s)^2: rotor drag torque k_m w^2
  max_rotor_speed: 1100      # rad/s (thrust-to-weight 2.8)
  motor_time_constant: 0.03  # s
  linear_drag: 0.25          # N/(m/s)
  max_speed: 10              # m/s, controller limit
  max_tilt: 0.5              # rad, controller limit
  energy_capacity: 266400    # J: 5 Ah at 14.8 V
  refuel_power: 2000         # J/s regained within the base radius

# A 5 kg single-rotor helicopter (700 class).
helicopter:
  mass: 5.0                  # kg
  max_thrust: 110            # N, main rotor (2.2 times the weight)
  hub_height: 0.25           # m above the centre of mass
  hub_stiffness: 60          # N m/rad of tip-path-plane tilt
  flapping_time_constant: 0.05  # s
  linear_drag: 0.6           # N/(m/s)
  max_speed: 12              # m/s
  energy_capacity: 799200    # J: 10 Ah at 22.2 V
  refuel_power: 4000         # J/s

# The Aerosonde (Beard & McLain, Small Unmanned Aircraft, appendix E), stall speed 15.5 m/s.
fixed_wing:
  mass: 13.5                 # kg
  wing_area: 0.55            # m^2
  max_thrust: 60             # N at full throttle
  cruise_speed: 25           # m/s
  min_speed: 19              # m/s, the controller's floor (1.2 times the stall speed)
  max_bank: 0.6              # rad
  loiter_radius: 120         # m (the tightest turn at cruise and max bank is 93 m)
  energy_capacity: 43000000  # J: 4 kg of fuel at 43 MJ/kg and 25% engine efficiency
  refuel_power: 40000        # J/s
