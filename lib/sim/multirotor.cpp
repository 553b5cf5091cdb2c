#include "sim/multirotor.hpp"

#include <algorithm>
#include <cmath>
#include <numbers>

#include "sim/attitude.hpp"

namespace marl::sim {
namespace {

constexpr double kAirDensity = 1.225;  // kg/m^3, sea level

// Rotor i sits at 45 + 90 i degrees; s_i alternates so that opposite rotors spin alike.
struct Geometry {
  std::array<double, 4> x, y, spin;
  Eigen::Matrix4d unmix;  // [T, tau_x, tau_y, tau_z] -> rotor thrusts
};

Geometry geometry(const MultiRotorParams& p) {
  Geometry g;
  Eigen::Matrix4d mix;
  for (int i = 0; i < 4; ++i) {
    const double angle = std::numbers::pi / 4 + i * std::numbers::pi / 2;
    g.x[static_cast<std::size_t>(i)] = p.arm * std::cos(angle);
    g.y[static_cast<std::size_t>(i)] = p.arm * std::sin(angle);
    g.spin[static_cast<std::size_t>(i)] = i % 2 == 0 ? 1.0 : -1.0;
    mix(0, i) = 1;
    mix(1, i) = g.y[static_cast<std::size_t>(i)];
    mix(2, i) = -g.x[static_cast<std::size_t>(i)];
    mix(3, i) = g.spin[static_cast<std::size_t>(i)] * p.k_torque / p.k_thrust;
  }
  g.unmix = mix.inverse();
  return g;
}

}  // namespace

MultiRotorActuators MultiRotorActuators::hovering(const MultiRotorParams& p) {
  MultiRotorActuators a;
  a.rotor_speed.fill(std::sqrt(p.mass * kGravity / 4 / p.k_thrust));
  return a;
}

Wrench multirotor_step(const MultiRotorParams& p, MultiRotorActuators& actuators,
                       const BodyState& body, const Goal& goal, double dt) {
  const Geometry g = geometry(p);
  const Vec3 force_cmd = rotorcraft_force_command(
      body, goal, p.mass, p.linear_drag, p.position_gain, p.velocity_gain, p.max_speed, p.max_tilt);
  const Vec3 z_body = body.rotation.col(2);
  const double max_rotor_thrust = p.k_thrust * p.max_rotor_speed * p.max_rotor_speed;
  const double thrust_cmd = std::clamp(force_cmd.dot(z_body), 0.0, 4 * max_rotor_thrust);
  const Mat3 desired = rotation_from_thrust(force_cmd, goal.yaw);
  const Vec3 rates_cmd = -p.attitude_gain * attitude_error(body.rotation, desired);
  const Vec3 torque_cmd = rate_control(p.inertia, body.rates, rates_cmd, p.rate_gain);

  const Eigen::Vector4d rotor_cmd =
      g.unmix * Eigen::Vector4d(thrust_cmd, torque_cmd.x(), torque_cmd.y(), torque_cmd.z());
  const double lag = 1.0 - std::exp(-dt / p.motor_time_constant);
  Wrench w;
  double thrust = 0;
  const double induced =
      1.0 / std::sqrt(2 * kAirDensity * std::numbers::pi * p.rotor_radius * p.rotor_radius);
  for (std::size_t i = 0; i < 4; ++i) {
    const double f_cmd = std::clamp(rotor_cmd[static_cast<Eigen::Index>(i)], 0.0, max_rotor_thrust);
    double& speed = actuators.rotor_speed[i];
    speed += (std::sqrt(f_cmd / p.k_thrust) - speed) * lag;
    const double f = p.k_thrust * speed * speed;
    thrust += f;
    w.torque += Vec3(g.y[i] * f, -g.x[i] * f, g.spin[i] * p.k_torque * speed * speed);
    w.power += f * std::sqrt(f) * induced / p.efficiency;
  }
  w.force = thrust * z_body - p.linear_drag * body.velocity;
  return w;
}

}  // namespace marl::sim
