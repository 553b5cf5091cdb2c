#include "sim/helicopter.hpp"

#include <algorithm>
#include <cmath>
#include <numbers>

#include "sim/attitude.hpp"

namespace marl::sim {
namespace {
constexpr double kAirDensity = 1.225;
constexpr double kTailRadius = 0.13;  // m
}  // namespace

HelicopterActuators HelicopterActuators::hovering(const HelicopterParams& p) {
  HelicopterActuators a;
  a.thrust = p.mass * kGravity;
  return a;
}

Wrench helicopter_step(const HelicopterParams& p, HelicopterActuators& a, const BodyState& body,
                       const Vec3& wind, const Goal& goal, double dt) {
  const Vec3 force_cmd =
      rotorcraft_force_command(body, goal, p.mass, p.linear_drag, p.position_gain, p.velocity_gain,
                               p.max_speed, a.tilt_limit(tilt_acceleration, p.max_tilt));
  const Vec3 z_body = body.rotation.col(2);
  const double thrust_cmd = std::clamp(force_cmd.dot(z_body), 0.0, p.max_thrust);
  const Mat3 desired = rotation_from_thrust(force_cmd, goal.yaw);
  const Vec3 rates_cmd = -p.attitude_gain * attitude_error(body.rotation, desired);
  const Vec3 torque_cmd = rate_control(p.inertia, body.rates, rates_cmd, p.rate_gain);

  a.thrust += (thrust_cmd - a.thrust) * a.thrust_lag(lag_factor, dt, p.thrust_time_constant);
  const double moment_per_rad = p.hub_height * a.thrust + p.hub_stiffness;
  const double flap_lag = a.flapping_lag(lag_factor, dt, p.flapping_time_constant);
  a.flap_x +=
      (std::clamp(torque_cmd.x() / moment_per_rad, -p.max_flapping, p.max_flapping) - a.flap_x) *
      flap_lag;
  a.flap_y +=
      (std::clamp(torque_cmd.y() / moment_per_rad, -p.max_flapping, p.max_flapping) - a.flap_y) *
      flap_lag;

  // Tip-path-plane normal in the body frame: tilted about x by flap_x and about y by flap_y.
  const Vec3 normal =
      Vec3(std::sin(a.flap_y), -std::sin(a.flap_x), std::cos(a.flap_x) * std::cos(a.flap_y))
          .normalized();
  const Vec3 rotor_force = a.thrust * normal;
  const double reaction = p.reaction_torque_coefficient * a.thrust;  // about -z
  const double tail_thrust =
      std::clamp((torque_cmd.z() + reaction) / p.tail_arm, -p.max_tail_thrust, p.max_tail_thrust);

  Wrench w;
  w.torque = Vec3(0, 0, p.hub_height).cross(rotor_force) +
             p.hub_stiffness * Vec3(a.flap_x, a.flap_y, 0) +
             Vec3(0, 0, p.tail_arm * tail_thrust - reaction);
  w.force = body.rotation * rotor_force - p.linear_drag * (body.velocity - wind);
  const auto induced = [](double thrust, double radius) {
    return std::pow(std::abs(thrust), 1.5) /
           std::sqrt(2 * kAirDensity * std::numbers::pi * radius * radius);
  };
  w.power = (induced(a.thrust, p.rotor_radius) + induced(tail_thrust, kTailRadius)) / p.efficiency;
  return w;
}

namespace {

const Fields<HelicopterParams>& helicopter_fields() {
  static const Fields<HelicopterParams> fields = [] {
    Fields<HelicopterParams> f;
    add_common_vehicle_fields(f);
    f.add("max_thrust", &HelicopterParams::max_thrust, "N, main rotor").greater_than(0);
    f.add("hub_height", &HelicopterParams::hub_height, "m, rotor hub above the centre of mass")
        .at_least(0);
    f.add("hub_stiffness", &HelicopterParams::hub_stiffness, "N m/rad of tip-path-plane tilt")
        .at_least(0);
    f.add("flapping_time_constant", &HelicopterParams::flapping_time_constant, "s").greater_than(0);
    f.add("linear_drag", &HelicopterParams::linear_drag, "N/(m/s)").at_least(0);
    f.add("max_speed", &HelicopterParams::max_speed, "m/s").greater_than(0);
    f.check([](const HelicopterParams& h, const Params& p) {
      if (h.max_thrust < 1.2 * h.mass * kGravity) {
        p.fail("max_thrust", "the main rotor cannot lift 1.2 times the weight");
      }
    });
    return f;
  }();
  return fields;
}

[[maybe_unused]] const bool registered = VehicleKindRegistry::global().add(
    VehicleKindRegistry::component("helicopter", "single-rotor helicopter with a tail rotor",
                                   helicopter_fields(), &make_vehicle<HelicopterParams>));

}  // namespace

std::unique_ptr<VehicleDynamics> HelicopterParams::make_dynamics() const {
  return stepped_dynamics(*this, HelicopterActuators::hovering(*this), &helicopter_step);
}

}  // namespace marl::sim
