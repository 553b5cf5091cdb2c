#pragma once

#include "sim/vehicle.hpp"

namespace marl::sim {

// The helicopter's actuator state: main-rotor thrust (collective lag) and the tip-path plane's
// tilt about body x and y (flapping lag), rad.
struct HelicopterActuators {
  double thrust = 0;
  double flap_x = 0, flap_y = 0;

  static HelicopterActuators hovering(const HelicopterParams& p);
};

// One physics step: the rotorcraft outer loop gives the thrust vector; the attitude controller's
// roll and pitch torques are produced by tilting the tip-path plane (moment (h T + K_beta) tilt
// through the hub offset h and hub stiffness K_beta), the yaw torque by the tail rotor, which
// also cancels the main rotor's reaction torque. Thrust acts along the tilted plane's normal.
Wrench helicopter_step(const HelicopterParams& p, HelicopterActuators& actuators,
                       const BodyState& body, const Goal& goal, double dt);

}  // namespace marl::sim
