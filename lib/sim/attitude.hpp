#pragma once

#include "sim/vehicle.hpp"

namespace marl::sim {

/// The rotation whose z axis is `thrust_direction` and whose x axis points as close to `yaw`
/// as that allows (Lee, Leok & McClamroch 2010).
Mat3 rotation_from_thrust(const Vec3& thrust_direction, double yaw);

/// The geometric attitude error 1/2 vee(R_d^T R - R^T R_d), body frame.
Vec3 attitude_error(const Mat3& rotation, const Mat3& desired);

/// Body torque that tracks the body rates `desired_rates`: J k (w_d - w) + w x J w.
Vec3 rate_control(const Vec3& inertia, const Vec3& rates, const Vec3& desired_rates, double gain);

/// The rotorcraft outer loop: position error -> saturated velocity command -> acceleration
/// command with a tilt limit -> the force the rotor must produce (gravity and drag compensated).
Vec3 rotorcraft_force_command(const BodyState& body, const Goal& goal, double mass, double drag,
                              double position_gain, double velocity_gain, double max_speed,
                              double max_tilt);

/// Heading of the body x axis projected on the ground, from east, counter-clockwise (rad).
double heading(const Mat3& rotation);

/// The angle in (-pi, pi] equal to `a` modulo 2 pi.
double wrap_angle(double a);

}  // namespace marl::sim
