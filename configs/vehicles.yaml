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
  physics_dt: 0.05           # s, the kind's physics step (docs/benchmarks.md)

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
  physics_dt: 0.05           # s

# The Aerosonde, a six-degree-of-freedom model. Source of every airframe value (mass, inertia,
# geometry, propeller, every aerodynamic coefficient, the stall blend): R. W. Beard and T. W.
# McLain, Small Unmanned Aircraft: Theory and Practice, Princeton University Press, 2012,
# appendix E, Table E.2 ("Aerosonde UAV"). Coefficients are per radian in the book's body frame
# (x forward, y right, z down). Stall speed of the blended lift model 15.5 m/s. The energy store
# and the last group (surfaces, guidance, speeds) are this project's choices.
fixed_wing:
  mass: 13.5                 # kg
  inertia_x: 0.8244          # kg m^2, J_x
  inertia_y: 1.135           # kg m^2, J_y
  inertia_z: 1.759           # kg m^2, J_z
  inertia_xz: 0.1204         # kg m^2, J_xz
  wing_area: 0.55            # m^2, S
  wing_span: 2.8956          # m, b
  chord: 0.18994             # m, c
  air_density: 1.2682        # kg/m^3
  prop_area: 0.2027          # m^2, S_prop
  k_motor: 80                # m/s of propeller outflow at full throttle
  c_prop: 1.0
  oswald: 0.9                # e
  c_lift_0: 0.28
  c_lift_alpha: 3.45
  c_lift_q: 0
  c_lift_elevator: -0.36
  c_drag_p: 0.0437           # parasitic drag: C_D = C_Dp + C_L^2 / (pi e AR)
  c_drag_q: 0
  c_drag_elevator: 0
  c_m_0: -0.02338
  c_m_alpha: -0.38
  c_m_q: -3.6
  c_m_elevator: -0.5
  c_y_0: 0
  c_y_beta: -0.98
  c_y_p: 0
  c_y_r: 0
  c_y_aileron: 0
  c_y_rudder: -0.17
  c_roll_0: 0
  c_roll_beta: -0.12
  c_roll_p: -0.26
  c_roll_r: 0.14
  c_roll_aileron: 0.08
  c_roll_rudder: 0.105
  c_yaw_0: 0
  c_yaw_beta: 0.25
  c_yaw_p: 0.022
  c_yaw_r: -0.35
  c_yaw_aileron: 0.06
  c_yaw_rudder: -0.032
  stall_angle: 0.4712        # rad, alpha_0 of the blend (eq. 4.9)
  stall_sharpness: 50        # M of the blend
  energy_capacity: 43000000  # J: 4 kg of fuel at 43 MJ/kg and 25% engine efficiency
  refuel_power: 40000        # J/s
  physics_dt: 0.01           # s
  surface_limit: 0.5         # rad, aileron, elevator and rudder
  propulsive_efficiency: 0.6
  cruise_speed: 25           # m/s
  min_speed: 19              # m/s, the autopilot's floor (1.2 times the stall speed)
  max_bank: 0.6              # rad
  max_pitch: 0.3             # rad
  loiter_radius: 120         # m (the tightest turn at cruise and max bank is 93 m)
  heading_gain: 1.2          # rad of bank per rad of course error
