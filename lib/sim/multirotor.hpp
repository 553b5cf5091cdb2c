#pragma once

#include <array>

#include "sim/vehicle.hpp"

namespace marl::sim {

// The multi-rotor's actuator state: rotor speeds (rad/s), which lag their commands.
struct MultiRotorActuators {
  std::array<double, 4> rotor_speed{};

  static MultiRotorActuators hovering(const MultiRotorParams& p);
};

// The X frame's constant geometry: rotor positions, spin directions and the inverse of the
// mixing matrix (built once per vehicle, not per physics step).
struct MultiRotorMixer {
  explicit MultiRotorMixer(const MultiRotorParams& p);

  std::array<double, 4> x{}, y{}, spin{};
  Eigen::Matrix4d unmix;  // [T, tau_x, tau_y, tau_z] -> rotor thrusts
};

// One physics step of the cascaded controller (position -> velocity -> attitude -> rates ->
// torques), X-frame motor mixing with thrust saturation, the motors' first-order lag and the
// forces the rotors then produce: thrust sum k_f w_i^2 along body z, roll and pitch torques
// from the arm geometry, yaw torque sum s_i k_m w_i^2, linear drag. Gravity is the world's.
// Power is the rotors' ideal induced power (momentum theory) over the efficiency.
Wrench multirotor_step(const MultiRotorParams& p, const MultiRotorMixer& mixer,
                       MultiRotorActuators& actuators, const BodyState& body, const Goal& goal,
                       double dt);

}  // namespace marl::sim
