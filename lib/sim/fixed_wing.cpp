#include "sim/fixed_wing.hpp"

#include <algorithm>
#include <cmath>
#include <numbers>

#include "sim/attitude.hpp"

namespace marl::sim {

double FixedWingParams::lift_coefficient(double alpha) const {
  // Beard & McLain eq. 4.9: linear lift blended into flat-plate lift past the stall angle.
  const double m = stall_sharpness, a0 = stall_angle;
  const double num = 1 + std::exp(-m * (alpha - a0)) + std::exp(m * (alpha + a0));
  const double den = (1 + std::exp(-m * (alpha - a0))) * (1 + std::exp(m * (alpha + a0)));
  const double sigma = num / den;
  const double s = std::sin(alpha);
  return (1 - sigma) * (cl0 + cl_alpha * alpha) +
         sigma * (2 * (alpha < 0 ? -1.0 : 1.0) * s * s * std::cos(alpha));
}

double FixedWingParams::stall_speed() const {
  double cl_max = 0;
  for (int i = 0; i <= 1000; ++i) cl_max = std::max(cl_max, lift_coefficient(0.001 * i));
  return std::sqrt(2 * mass * kGravity / (air_density * wing_area * cl_max));
}

AirData air_data(const BodyState& body) {
  AirData a;
  a.airspeed = body.velocity.norm();
  if (a.airspeed < 1e-6) return a;
  const Vec3 v_body = body.rotation.transpose() * body.velocity;
  a.alpha = std::atan2(-v_body.z(), v_body.x());
  a.beta = std::asin(std::clamp(v_body.y() / a.airspeed, -1.0, 1.0));
  return a;
}

BodyState level_cruise(const FixedWingParams& p, const Vec3& position, double course) {
  const double v = p.cruise_speed;
  const double cl = 2 * p.mass * kGravity / (p.air_density * v * v * p.wing_area);
  const double alpha = (cl - p.cl0) / p.cl_alpha;
  BodyState s;
  s.position = position;
  s.velocity = v * Vec3(std::cos(course), std::sin(course), 0);
  s.rotation = (Eigen::AngleAxisd(course, Vec3::UnitZ()) * Eigen::AngleAxisd(-alpha, Vec3::UnitY()))
                   .toRotationMatrix();
  return s;
}

Wrench fixed_wing_step(const FixedWingParams& p, FixedWingActuators& act, const BodyState& body,
                       const Goal& goal, double dt) {
  (void)dt;
  const AirData air = air_data(body);
  const double v = std::max(air.airspeed, 1.0);
  const double q_bar = 0.5 * p.air_density * v * v;
  const double aspect = p.wing_span * p.wing_span / p.wing_area;
  const double cl = p.lift_coefficient(air.alpha);
  const double cl_linear = p.cl0 + p.cl_alpha * air.alpha;
  const double cd = p.cd0 + cl_linear * cl_linear / (std::numbers::pi * p.oswald * aspect);
  const double drag = q_bar * p.wing_area * cd;

  // Guidance.
  const Vec3& pos = body.position;
  const Eigen::Vector2d to_target = goal.target.head<2>() - pos.head<2>();
  const double course = std::atan2(body.velocity.y(), body.velocity.x());
  double course_cmd;
  double roll_feedforward = 0;
  if (to_target.norm() > 2 * p.loiter_radius) {
    course_cmd = std::atan2(to_target.y(), to_target.x());
  } else {
    // The bank a steady left turn of the loiter radius needs, so the course error stays small.
    roll_feedforward = -std::atan(air.airspeed * air.airspeed / (kGravity * p.loiter_radius));
    // Counter-clockwise orbit vector field (Beard & McLain section 10.3 with k = 2).
    const Eigen::Vector2d r = -to_target;
    const double d = r.norm();
    course_cmd = std::atan2(r.y(), r.x()) + std::numbers::pi / 2 +
                 std::atan(2.0 * (d - p.loiter_radius) / p.loiter_radius);
  }
  // Right bank (positive roll) turns clockwise, so a course to the left needs a negative roll.
  const double roll_cmd = std::clamp(
      roll_feedforward - p.heading_gain * wrap_angle(course_cmd - course), -p.max_bank, p.max_bank);
  const double climb = body.velocity.z();
  const double flight_path = std::asin(std::clamp(climb / v, -1.0, 1.0));
  double path_cmd = std::clamp(p.altitude_gain * (goal.target.z() - pos.z()), -0.2, 0.2);
  // Below the speed floor, trade height for speed: the climb command gives way.
  const double speed_deficit = std::max(0.0, p.min_speed - air.airspeed);
  path_cmd -= 0.05 * speed_deficit;
  const double roll = std::atan2(body.rotation(2, 1), body.rotation(2, 2));
  const double pitch = std::asin(std::clamp(body.rotation(2, 0), -1.0, 1.0));
  // Trim angle of attack for the lift that level flight at this bank needs.
  const double cl_needed =
      2 * p.mass * kGravity / (std::cos(roll) * p.air_density * v * v * p.wing_area);
  const double alpha_trim = std::clamp((cl_needed - p.cl0) / p.cl_alpha, -0.1, 0.8 * p.stall_angle);
  const double pitch_cmd =
      std::clamp(alpha_trim + path_cmd + p.climb_gain * 10 * (path_cmd - flight_path), -p.max_pitch,
                 p.max_pitch);
  const double speed_cmd = std::max(p.cruise_speed, p.min_speed);
  act.throttle =
      std::clamp((drag + p.mass * kGravity * std::sin(path_cmd)) / p.max_thrust +
                     p.speed_gain * (speed_cmd - air.airspeed) + (speed_deficit > 0 ? 1.0 : 0.0),
                 0.0, 1.0);

  // Attitude: roll and pitch errors to body rates, plus the coordinated turn's yaw rate and a
  // yaw that removes sideslip. Pitching up is a negative rotation about body y (left).
  const double turn_rate = -kGravity * std::tan(roll) / v;  // about world z
  Vec3 rates_cmd(p.attitude_gain * (roll_cmd - roll), -p.attitude_gain * (pitch_cmd - pitch), 0);
  rates_cmd += body.rotation.transpose() * Vec3(0, 0, turn_rate);
  rates_cmd.z() += 2.0 * air.beta;
  Wrench w;
  w.torque = rate_control(p.inertia, body.rates, rates_cmd, p.rate_gain);

  // Forces: thrust along body x, lift normal to the velocity in the body's x-z plane, drag
  // against the velocity, side force along body y.
  const Vec3 x_body = body.rotation.col(0), y_body = body.rotation.col(1);
  const double thrust = act.throttle * p.max_thrust;
  w.force = thrust * x_body;
  if (air.airspeed > 1e-6) {
    const Vec3 v_hat = body.velocity / air.airspeed;
    Vec3 lift_dir = v_hat.cross(y_body);
    if (lift_dir.norm() > 1e-9) lift_dir.normalize();
    w.force += q_bar * p.wing_area * cl * lift_dir - drag * v_hat +
               q_bar * p.wing_area * p.cy_beta * air.beta * y_body;
  }
  w.power = thrust * air.airspeed / p.propulsive_efficiency;
  return w;
}

namespace {

class FixedWingDynamics final : public VehicleDynamics {
 public:
  explicit FixedWingDynamics(const FixedWingParams& p) : p_(p) {}
  Wrench step(const BodyState& body, const Goal& goal, double dt) override {
    return fixed_wing_step(p_, actuators_, body, goal, dt);
  }

 private:
  const FixedWingParams& p_;
  FixedWingActuators actuators_;
};

const Fields<FixedWingParams>& fixed_wing_fields() {
  static const Fields<FixedWingParams> fields = [] {
    Fields<FixedWingParams> f;
    add_common_vehicle_fields(f);
    f.add("wing_area", &FixedWingParams::wing_area, "m^2").greater_than(0);
    f.add("max_thrust", &FixedWingParams::max_thrust, "N at full throttle").greater_than(0);
    f.add("cruise_speed", &FixedWingParams::cruise_speed, "m/s").greater_than(0);
    f.add("min_speed", &FixedWingParams::min_speed, "m/s, must be above the stall speed")
        .greater_than(0);
    f.add("max_bank", &FixedWingParams::max_bank, "rad").in_range(0.05, 1.2);
    f.add("loiter_radius", &FixedWingParams::loiter_radius,
          "m, must be a turn the bank limit allows")
        .greater_than(0);
    f.check([](const FixedWingParams& w, const Params& p) {
      if (w.min_speed <= w.stall_speed()) {
        p.fail("min_speed",
               "must be above the stall speed of " + std::to_string(w.stall_speed()) + " m/s");
      }
      if (w.cruise_speed < w.min_speed) p.fail("cruise_speed", "must be at least min_speed");
      const double turn = w.cruise_speed * w.cruise_speed / (kGravity * std::tan(w.max_bank));
      if (w.loiter_radius < turn) {
        p.fail("loiter_radius", "tighter than the " + std::to_string(turn) +
                                    " m turn the bank limit allows at cruise speed");
      }
    });
    return f;
  }();
  return fields;
}

[[maybe_unused]] const bool registered = VehicleKindRegistry::global().add(
    VehicleKindRegistry::component("fixed_wing", "fixed-wing aircraft (Aerosonde)",
                                   fixed_wing_fields(), &make_vehicle<FixedWingParams>));

}  // namespace

std::unique_ptr<VehicleDynamics> FixedWingParams::make_dynamics() const {
  return std::make_unique<FixedWingDynamics>(*this);
}

BodyState FixedWingParams::start_state(const Vec3& position) const {
  return level_cruise(*this, position, 0.0);
}

}  // namespace marl::sim
