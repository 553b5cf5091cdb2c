#pragma once

#include <array>

#include "sim/attitude.hpp"
#include "sim/vehicle.hpp"

namespace marl::sim {

/// A quadrotor in X configuration, numbers of a 1.5 kg frame (F450 class, 10" props, 4S).
struct MultiRotorParams final : VehicleParams {
  MultiRotorParams() {
    mass = 1.5;                           ///< kg
    inertia = Vec3(0.029, 0.029, 0.055);  ///< kg m^2
    energy_capacity = 5.0 * 14.8 * 3600;  ///< 5 Ah, 4S lithium-polymer: 266 kJ
    refuel_power = 2000;
    physics_dt = 0.05;  ///< s (docs/benchmarks.md, "The physics step")
  }

  double arm = 0.225;                 ///< m, centre to rotor
  double k_thrust = 8.5e-6;           ///< N / (rad/s)^2: rotor thrust k_f w^2
  double k_torque = 1.4e-7;           ///< N m / (rad/s)^2: rotor drag torque k_m w^2
  double max_rotor_speed = 1100;      ///< rad/s
  double motor_time_constant = 0.03;  ///< s, first-order motor lag
  double linear_drag = 0.25;          ///< N / (m/s)
  double rotor_radius = 0.127;        ///< m, for the induced power
  double efficiency = 0.7;            ///< electrical power = induced power / efficiency
  /// Controller: position -> velocity -> acceleration -> attitude -> body rates -> torques.
  double max_speed = 10;       ///< m/s
  double max_tilt = 0.5;       ///< rad
  double position_gain = 1.0;  ///< 1/s
  double velocity_gain = 2.5;  ///< 1/s
  double attitude_gain = 8.0;  ///< 1/s
  double rate_gain = 20.0;     ///< 1/s
  std::string kind() const override { return "multirotor"; }
  std::unique_ptr<VehicleDynamics> make_dynamics() const override;
};

/// The multi-rotor's actuator state: rotor speeds (rad/s), which lag their commands.
struct MultiRotorActuators {
  std::array<double, 4> rotor_speed{};
  StepConstant tilt_limit, motor_lag;  ///< the outer loop's and the motors' constants

  static MultiRotorActuators hovering(const MultiRotorParams& p);
};

/// The X frame's constant geometry: rotor positions, spin directions and the inverse of the
/// mixing matrix (built once per vehicle, not per physics step).
struct MultiRotorMixer {
  explicit MultiRotorMixer(const MultiRotorParams& p);

  std::array<double, 4> x{}, y{}, spin{};
  Eigen::Matrix4d unmix;  ///< [T, tau_x, tau_y, tau_z] -> rotor thrusts
};

/// One physics step of the cascaded controller (position -> velocity -> attitude -> rates ->
/// torques), X-frame motor mixing with thrust saturation, the motors' first-order lag and the
/// forces the rotors then produce: thrust sum k_f w_i^2 along body z, roll and pitch torques
/// from the arm geometry, yaw torque sum s_i k_m w_i^2, linear drag. Gravity is the world's.
/// Power is the rotors' ideal induced power (momentum theory) over the efficiency.
Wrench multirotor_step(const MultiRotorParams& p, const MultiRotorMixer& mixer,
                       MultiRotorActuators& actuators, const BodyState& body, const Vec3& wind,
                       const Goal& goal, double dt);

}  // namespace marl::sim
