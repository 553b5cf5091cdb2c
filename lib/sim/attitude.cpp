#include "sim/attitude.hpp"

#include <algorithm>
#include <cmath>
#include <numbers>

namespace marl::sim {

Mat3 rotation_from_thrust(const Vec3& thrust_direction, double yaw) {
  const Vec3 z = thrust_direction.normalized();
  const Vec3 x_course(std::cos(yaw), std::sin(yaw), 0.0);
  Vec3 y = z.cross(x_course);
  if (y.norm() < 1e-9) y = z.cross(Vec3::UnitY());  // thrust horizontal along the course
  y.normalize();
  Mat3 r;
  r.col(0) = y.cross(z);
  r.col(1) = y;
  r.col(2) = z;
  return r;
}

Vec3 attitude_error(const Mat3& rotation, const Mat3& desired) {
  const Mat3 e = 0.5 * (desired.transpose() * rotation - rotation.transpose() * desired);
  return {e(2, 1), e(0, 2), e(1, 0)};
}

Vec3 rate_control(const Vec3& inertia, const Vec3& rates, const Vec3& desired_rates, double gain) {
  const Vec3 j_w = inertia.cwiseProduct(rates);
  return inertia.cwiseProduct(gain * (desired_rates - rates)) + rates.cross(j_w);
}

Vec3 rotorcraft_force_command(const BodyState& body, const Goal& goal, double mass, double drag,
                              double position_gain, double velocity_gain, double max_speed,
                              double max_horizontal_acceleration) {
  Vec3 v_cmd = position_gain * (goal.target - body.position);
  if (v_cmd.norm() > max_speed) v_cmd *= max_speed / v_cmd.norm();
  Vec3 a_cmd = velocity_gain * (v_cmd - body.velocity);
  a_cmd.z() = std::clamp(a_cmd.z(), -0.5 * kGravity, 0.8 * kGravity);
  const double horizontal = a_cmd.head<2>().norm();
  if (horizontal > max_horizontal_acceleration) {
    a_cmd.head<2>() *= max_horizontal_acceleration / horizontal;
  }
  return mass * (a_cmd + Vec3(0, 0, kGravity)) + drag * body.velocity;
}

double heading(const Mat3& rotation) {
  return std::atan2(rotation(1, 0), rotation(0, 0));
}

double wrap_angle(double a) {
  constexpr double turn = 2 * std::numbers::pi;
  a += std::numbers::pi;
  // fmod's exact remainder without the call: nothing to take off within a turn, one exact
  // subtraction (Sterbenz) within two.
  if (std::abs(a) >= turn)
    a = std::abs(a) < 2 * turn ? a - std::copysign(turn, a) : std::fmod(a, turn);
  if (a <= 0) a += 2 * std::numbers::pi;
  return a - std::numbers::pi;
}

}  // namespace marl::sim
