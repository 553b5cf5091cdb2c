#pragma once

#include "sim/vehicle.hpp"

namespace marl::sim {

// The fixed-wing's actuator and guidance state.
struct FixedWingActuators {
  double throttle = 0.5;  // 0..1
};

// Airspeed, angle of attack and sideslip of a body moving with `velocity` (still air).
struct AirData {
  double airspeed = 0;
  double alpha = 0;  // rad, positive nose above the velocity
  double beta = 0;   // rad, positive with the air coming from the left
};
AirData air_data(const BodyState& body);

// Level flight at cruise speed along `course` (rad from east), pitched up by the angle of
// attack whose lift carries the weight: the state a fixed-wing starts an episode in.
BodyState level_cruise(const FixedWingParams& p, const Vec3& position, double course);

// One physics step: guidance (straight to the target when far, a counter-clockwise orbit of
// loiter_radius around it when near: it cannot hover), bank-limited coordinated turns, altitude
// by pitch, airspeed by throttle with a floor at min_speed that takes priority over climbing;
// then the aerodynamic forces (lift and drag from alpha with the blended stall model, side
// force from sideslip), thrust along body x and the autopilot's torque. Power is thrust times
// airspeed over the propulsive efficiency.
Wrench fixed_wing_step(const FixedWingParams& p, FixedWingActuators& actuators,
                       const BodyState& body, const Goal& goal, double dt);

}  // namespace marl::sim
