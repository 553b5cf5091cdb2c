#include "sim/multirotor.hpp"

#include <algorithm>
#include <cmath>
#include <numbers>

#include "sim/attitude.hpp"

namespace marl::sim {
namespace {
constexpr double kAirDensity = 1.225;  // kg/m^3, sea level
}  // namespace

// Rotor i sits at 45 + 90 i degrees; s_i alternates so that opposite rotors spin alike.
MultiRotorMixer::MultiRotorMixer(const MultiRotorParams& p) {
  Eigen::Matrix4d mix;
  for (std::size_t i = 0; i < 4; ++i) {
    const double angle = std::numbers::pi / 4 + static_cast<double>(i) * std::numbers::pi / 2;
    x[i] = p.arm * std::cos(angle);
    y[i] = p.arm * std::sin(angle);
    spin[i] = i % 2 == 0 ? 1.0 : -1.0;
    const auto c = static_cast<Eigen::Index>(i);
    mix(0, c) = 1;
    mix(1, c) = y[i];
    mix(2, c) = -x[i];
    mix(3, c) = spin[i] * p.k_torque / p.k_thrust;
  }
  unmix = mix.inverse();
}

MultiRotorActuators MultiRotorActuators::hovering(const MultiRotorParams& p) {
  MultiRotorActuators a;
  a.rotor_speed.fill(std::sqrt(p.mass * kGravity / 4 / p.k_thrust));
  return a;
}

Wrench multirotor_step(const MultiRotorParams& p, const MultiRotorMixer& g,
                       MultiRotorActuators& actuators, const BodyState& body, const Vec3& wind,
                       const Goal& goal, double dt) {
  const Vec3 force_cmd =
      rotorcraft_force_command(body, goal, p.mass, p.linear_drag, p.position_gain, p.velocity_gain,
                               p.max_speed, actuators.tilt_limit(tilt_acceleration, p.max_tilt));
  const Vec3 z_body = body.rotation.col(2);
  const double max_rotor_thrust = p.k_thrust * p.max_rotor_speed * p.max_rotor_speed;
  const double thrust_cmd = std::clamp(force_cmd.dot(z_body), 0.0, 4 * max_rotor_thrust);
  const Mat3 desired = rotation_from_thrust(force_cmd, goal.yaw);
  const Vec3 rates_cmd = -p.attitude_gain * attitude_error(body.rotation, desired);
  const Vec3 torque_cmd = rate_control(p.inertia, body.rates, rates_cmd, p.rate_gain);

  const Eigen::Vector4d rotor_cmd =
      g.unmix * Eigen::Vector4d(thrust_cmd, torque_cmd.x(), torque_cmd.y(), torque_cmd.z());
  const double lag = actuators.motor_lag(lag_factor, dt, p.motor_time_constant);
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
  w.force = thrust * z_body - p.linear_drag * (body.velocity - wind);
  return w;
}

namespace {

const Fields<MultiRotorParams>& multirotor_fields() {
  static const Fields<MultiRotorParams> fields = [] {
    Fields<MultiRotorParams> f;
    add_common_vehicle_fields(f);
    f.add("arm", &MultiRotorParams::arm, "m, centre to rotor").greater_than(0);
    f.add("k_thrust", &MultiRotorParams::k_thrust, "N/(rad/s)^2, rotor thrust k_f w^2")
        .greater_than(0);
    f.add("k_torque", &MultiRotorParams::k_torque, "N m/(rad/s)^2, rotor drag torque k_m w^2")
        .greater_than(0);
    f.add("max_rotor_speed", &MultiRotorParams::max_rotor_speed, "rad/s").greater_than(0);
    f.add("motor_time_constant", &MultiRotorParams::motor_time_constant, "s, first-order motor lag")
        .greater_than(0);
    f.add("linear_drag", &MultiRotorParams::linear_drag, "N/(m/s)").at_least(0);
    f.add("max_speed", &MultiRotorParams::max_speed, "m/s, controller's speed limit")
        .greater_than(0);
    f.add("max_tilt", &MultiRotorParams::max_tilt, "rad, controller's tilt limit")
        .in_range(0.05, 1.2);
    f.check([](const MultiRotorParams& m, const Params& p) {
      const double max_thrust = 4 * m.k_thrust * m.max_rotor_speed * m.max_rotor_speed;
      if (max_thrust < 1.2 * m.mass * kGravity) {
        p.fail("max_rotor_speed", "the rotors cannot lift 1.2 times the weight (" +
                                      std::to_string(max_thrust) + " N)");
      }
    });
    return f;
  }();
  return fields;
}

[[maybe_unused]] const bool registered = VehicleKindRegistry::global().add(
    VehicleKindRegistry::component("multirotor", "quadrotor in X configuration",
                                   multirotor_fields(), &make_vehicle<MultiRotorParams>));

}  // namespace

std::unique_ptr<VehicleDynamics> MultiRotorParams::make_dynamics() const {
  return stepped_dynamics(
      *this, MultiRotorActuators::hovering(*this),
      [mixer = MultiRotorMixer(*this)](const MultiRotorParams& p, MultiRotorActuators& actuators,
                                       const BodyState& body, const Vec3& wind, const Goal& goal,
                                       double dt) {
        return multirotor_step(p, mixer, actuators, body, wind, goal, dt);
      });
}

}  // namespace marl::sim
