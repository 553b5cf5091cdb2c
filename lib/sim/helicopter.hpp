#pragma once

#include "sim/attitude.hpp"
#include "sim/vehicle.hpp"

namespace marl::sim {

/// A single-rotor helicopter of 5 kg (700 class): main-rotor thrust along the tip-path plane,
/// which tilts with a first-order flapping lag and moments through the hub offset and stiffness,
/// tail-rotor yaw torque against the main rotor's reaction torque.
struct HelicopterParams final : VehicleParams {
  HelicopterParams() {
    mass = 5.0;                            ///< kg
    inertia = Vec3(0.18, 0.34, 0.28);      ///< kg m^2
    energy_capacity = 10.0 * 22.2 * 3600;  ///< 10 Ah, 6S: 799 kJ
    refuel_power = 4000;
    physics_dt = 0.05;  ///< s (docs/benchmarks.md, "The physics step")
  }

  double hub_height = 0.25;                   ///< m above the centre of mass
  double hub_stiffness = 60;                  ///< N m / rad of tip-path-plane tilt
  double flapping_time_constant = 0.05;       ///< s
  double max_flapping = 0.2;                  ///< rad
  double thrust_time_constant = 0.05;         ///< s, collective lag
  double max_thrust = 110;                    ///< N (2.2 times the weight)
  double rotor_radius = 0.78;                 ///< m
  double reaction_torque_coefficient = 0.02;  ///< m: main-rotor drag torque per newton of thrust
  double tail_arm = 0.95;                     ///< m
  double max_tail_thrust = 15;                ///< N
  double linear_drag = 0.6;                   ///< N / (m/s)
  double efficiency = 0.6;
  double max_speed = 12;
  double max_tilt = 0.4;
  double position_gain = 0.9;
  double velocity_gain = 2.0;
  double attitude_gain = 6.0;
  double rate_gain = 14.0;
  std::string kind() const override { return "helicopter"; }
  std::unique_ptr<VehicleDynamics> make_dynamics() const override;
};

/// The helicopter's actuator state: main-rotor thrust (collective lag) and the tip-path plane's
/// tilt about body x and y (flapping lag), rad.
struct HelicopterActuators {
  double thrust = 0;
  double flap_x = 0, flap_y = 0;
  StepConstant tilt_limit, thrust_lag, flapping_lag;  ///< the outer loop's and the rotor's

  static HelicopterActuators hovering(const HelicopterParams& p);
};

/// One physics step: the rotorcraft outer loop gives the thrust vector; the attitude controller's
/// roll and pitch torques are produced by tilting the tip-path plane (moment (h T + K_beta) tilt
/// through the hub offset h and hub stiffness K_beta), the yaw torque by the tail rotor, which
/// also cancels the main rotor's reaction torque. Thrust acts along the tilted plane's normal.
Wrench helicopter_step(const HelicopterParams& p, HelicopterActuators& actuators,
                       const BodyState& body, const Vec3& wind, const Goal& goal, double dt);

}  // namespace marl::sim
