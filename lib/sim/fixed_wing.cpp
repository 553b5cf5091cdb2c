#include "sim/fixed_wing.hpp"

#include <algorithm>
#include <cmath>
#include <numbers>
#include <stdexcept>
#include <string>

#include "sim/attitude.hpp"

namespace marl::sim {

namespace {

// This project's body frame (x forward, y left, z up) and the book's (x forward, y right, z
// down) differ by the sign of y and z; the map is its own inverse.
Vec3 flip(const Vec3& v) {
  return {v.x(), -v.y(), -v.z()};
}

double clamp_abs(double v, double limit) {
  return std::clamp(v, -limit, limit);
}

}  // namespace

double FixedWingParams::lift_coefficient(double alpha) const {
  return lift_coefficient(alpha, std::sin(alpha), std::cos(alpha));
}

double FixedWingParams::lift_coefficient(double alpha, double sin_alpha, double cos_alpha) const {
  // Beard & McLain eq. 4.9: linear lift blended into flat-plate lift past the stall angle.
  const double m = stall_sharpness, a0 = stall_angle;
  const double below = std::exp(-m * (alpha - a0)), above = std::exp(m * (alpha + a0));
  const double num = 1 + below + above;
  const double den = (1 + below) * (1 + above);
  const double sigma = num / den;
  const double s = sin_alpha;
  return (1 - sigma) * (c_lift_0 + c_lift_alpha * alpha) +
         sigma * (2 * (alpha < 0 ? -1.0 : 1.0) * s * s * cos_alpha);
}

double FixedWingParams::stall_speed() const {
  double cl_max = 0;
  for (int i = 0; i <= 1000; ++i) cl_max = std::max(cl_max, lift_coefficient(0.001 * i));
  return std::sqrt(2 * mass * kGravity / (air_density * wing_area * cl_max));
}

AirData air_data(const BodyState& body, const Vec3& wind) {
  return air_data(flip(body.rotation.transpose() * (body.velocity - wind)));
}

AirData air_data(const Vec3& v) {
  AirData a;
  a.velocity = v;
  a.airspeed = v.norm();
  if (a.airspeed < 1e-6) return a;
  a.alpha = std::atan2(v.z(), v.x());
  a.beta = std::asin(std::clamp(v.y() / a.airspeed, -1.0, 1.0));
  return a;
}

BodyWrench fixed_wing_forces(const FixedWingParams& p, const AirData& air, const Vec3& rates,
                             const FixedWingControls& c) {
  BodyWrench out;
  const double va = air.airspeed;
  out.thrust = 0.5 * p.air_density * p.prop_area * p.c_prop *
               (std::pow(p.k_motor * c.throttle, 2) - va * va);  // eq. 4.15
  out.force.x() = out.thrust;
  if (va < 1e-6) return out;
  const double alpha = air.alpha, beta = air.beta;
  const double ca = std::cos(alpha), sa = std::sin(alpha);
  const double qs = 0.5 * p.air_density * va * va * p.wing_area;
  const double pr = rates.x(), q = rates.y(), r = rates.z();
  const double qc = p.chord * q / (2 * va);  // non-dimensional rates
  const double pb = p.wing_span * pr / (2 * va), rb = p.wing_span * r / (2 * va);
  const double cl_linear = p.c_lift_0 + p.c_lift_alpha * alpha;
  const double lift =
      qs * (p.lift_coefficient(alpha, sa, ca) + p.c_lift_q * qc + p.c_lift_elevator * c.elevator);
  const double drag =
      qs * (p.c_drag_p + cl_linear * cl_linear / (std::numbers::pi * p.oswald * p.aspect_ratio()) +
            p.c_drag_q * qc + p.c_drag_elevator * c.elevator);
  out.force.x() += -ca * drag + sa * lift;
  out.force.z() = -sa * drag - ca * lift;
  out.force.y() = qs * (p.c_y_0 + p.c_y_beta * beta + p.c_y_p * pb + p.c_y_r * rb +
                        p.c_y_aileron * c.aileron + p.c_y_rudder * c.rudder);
  out.moment.x() = qs * p.wing_span *
                   (p.c_roll_0 + p.c_roll_beta * beta + p.c_roll_p * pb + p.c_roll_r * rb +
                    p.c_roll_aileron * c.aileron + p.c_roll_rudder * c.rudder);
  out.moment.y() =
      qs * p.chord * (p.c_m_0 + p.c_m_alpha * alpha + p.c_m_q * qc + p.c_m_elevator * c.elevator);
  out.moment.z() = qs * p.wing_span *
                   (p.c_yaw_0 + p.c_yaw_beta * beta + p.c_yaw_p * pb + p.c_yaw_r * rb +
                    p.c_yaw_aileron * c.aileron + p.c_yaw_rudder * c.rudder);
  return out;
}

namespace {

// Elevator that zeroes the pitching moment at angle of attack alpha with no pitch rate.
double moment_trim_elevator(const FixedWingParams& p, double alpha) {
  return -(p.c_m_0 + p.c_m_alpha * alpha) / p.c_m_elevator;
}

// The body-z force of level flight at alpha (pitch = alpha): aerodynamics plus gravity.
double level_normal_force(const FixedWingParams& p, double airspeed, double alpha) {
  FixedWingControls c;
  c.elevator = moment_trim_elevator(p, alpha);
  const Vec3 v(airspeed * std::cos(alpha), 0, airspeed * std::sin(alpha));
  return fixed_wing_forces(p, v, Vec3::Zero(), c).force.z() + p.mass * kGravity * std::cos(alpha);
}

}  // namespace

FixedWingTrim trim_level(const FixedWingParams& p, double airspeed) {
  // Lift grows with alpha up to the stall, so the normal force falls through zero once there.
  double lo = -0.2, hi = 0.9 * p.stall_angle;
  if (level_normal_force(p, airspeed, hi) > 0 || level_normal_force(p, airspeed, lo) < 0) {
    throw std::invalid_argument("no level trim at " + std::to_string(airspeed) +
                                " m/s: below the stall speed");
  }
  for (int k = 0; k < 200 && hi - lo > 1e-15; ++k) {
    const double mid = 0.5 * (lo + hi);
    (level_normal_force(p, airspeed, mid) > 0 ? lo : hi) = mid;
  }
  FixedWingTrim t;
  t.alpha = 0.5 * (lo + hi);
  t.elevator = moment_trim_elevator(p, t.alpha);
  FixedWingControls c;
  c.elevator = t.elevator;
  const Vec3 v(airspeed * std::cos(t.alpha), 0, airspeed * std::sin(t.alpha));
  const BodyWrench idle = fixed_wing_forces(p, v, Vec3::Zero(), c);
  // Thrust that zeroes the axial force with gravity's component along the climbing nose.
  const double thrust = p.mass * kGravity * std::sin(t.alpha) - (idle.force.x() - idle.thrust);
  const double outflow_squared =
      2 * thrust / (p.air_density * p.prop_area * p.c_prop) + airspeed * airspeed;
  t.throttle = std::sqrt(std::max(0.0, outflow_squared)) / p.k_motor;
  if (t.throttle > 1) {
    throw std::invalid_argument("no level trim at " + std::to_string(airspeed) +
                                " m/s: beyond full throttle");
  }
  return t;
}

Eigen::Matrix4d longitudinal_model(const FixedWingParams& p, double airspeed) {
  const FixedWingTrim t = trim_level(p, airspeed);
  FixedWingControls c;
  c.elevator = t.elevator;
  c.throttle = t.throttle;
  // Beard & McLain eqs. 3.14-3.17 in the plane of symmetry (v = p = r = phi = 0).
  const auto f = [&](const Eigen::Vector4d& x) {
    const double u = x[0], w = x[1], q = x[2], theta = x[3];
    const BodyWrench bw = fixed_wing_forces(p, Vec3(u, 0, w), Vec3(0, q, 0), c);
    return Eigen::Vector4d(-q * w - kGravity * std::sin(theta) + bw.force.x() / p.mass,
                           q * u + kGravity * std::cos(theta) + bw.force.z() / p.mass,
                           bw.moment.y() / p.inertia.y(), q);
  };
  const Eigen::Vector4d x0(airspeed * std::cos(t.alpha), airspeed * std::sin(t.alpha), 0, t.alpha);
  Eigen::Matrix4d a;
  for (int j = 0; j < 4; ++j) {
    const double h = 1e-6 * std::max(1.0, std::abs(x0[j]));
    Eigen::Vector4d up = x0, down = x0;
    up[j] += h;
    down[j] -= h;
    a.col(j) = (f(up) - f(down)) / (2 * h);
  }
  return a;
}

BodyState trimmed_flight(const FixedWingParams& p, const Vec3& position, double course,
                         double airspeed) {
  const double alpha = trim_level(p, airspeed).alpha;
  BodyState s;
  s.position = position;
  s.velocity = airspeed * Vec3(std::cos(course), std::sin(course), 0);
  // Nose up by alpha: a negative rotation about this project's body y (left).
  s.rotation = (Eigen::AngleAxisd(course, Vec3::UnitZ()) * Eigen::AngleAxisd(-alpha, Vec3::UnitY()))
                   .toRotationMatrix();
  return s;
}

BodyState level_cruise(const FixedWingParams& p, const Vec3& position, double course) {
  return trimmed_flight(p, position, course, p.cruise_speed);
}

// Successive loop closure at cruise (Beard & McLain chapter 6), in the book's frame. The
// transfer-function coefficients a_* are those of sections 5.4 and 6.1; each loop's natural
// frequency follows from the surface limit over the largest error it should use it for, and
// each outer loop is a bandwidth separation slower than the loop inside it.
FixedWingAutopilot::FixedWingAutopilot(const FixedWingParams& p)
    : trim_(trim_level(p, p.cruise_speed)) {
  const double va = p.cruise_speed, rho = p.air_density, s = p.wing_area, b = p.wing_span,
               c = p.chord;
  const double limit = p.surface_limit;
  // Roll: phi'' = -a1 phi' + a2 delta_a, with the rolling and yawing moments coupled by J_xz.
  const double jx = p.inertia.x(), jz = p.inertia.z(), jxz = p.inertia_xz;
  const double gamma = jx * jz - jxz * jxz;
  const double c_p_p = jz / gamma * p.c_roll_p + jxz / gamma * p.c_yaw_p;
  const double c_p_aileron = jz / gamma * p.c_roll_aileron + jxz / gamma * p.c_yaw_aileron;
  const double q_bar = 0.5 * rho * va * va;
  const double a_roll1 = -q_bar * s * b * c_p_p * b / (2 * va);
  const double a_roll2 = q_bar * s * b * c_p_aileron;
  const double roll_error_max = 0.5;  // rad of bank error at full aileron
  kp_roll = limit / roll_error_max * (a_roll2 > 0 ? 1 : -1);
  const double w_roll = std::sqrt(std::abs(a_roll2) * std::abs(kp_roll));
  kd_roll = (2 * 0.9 * w_roll - a_roll1) / a_roll2;
  ki_roll = 0.1 * w_roll * kp_roll;  // a decade below the loop's bandwidth
  // Pitch: theta'' = -a1 theta' - a2 theta + a3 delta_e.
  const double k_pitch = q_bar * c * s / p.inertia.y();
  const double a_pitch1 = -k_pitch * p.c_m_q * c / (2 * va);
  const double a_pitch2 = -k_pitch * p.c_m_alpha;
  const double a_pitch3 = k_pitch * p.c_m_elevator;
  const double pitch_error_max = 0.175;  // rad (10 degrees) at full elevator
  kp_pitch = limit / pitch_error_max * (a_pitch3 > 0 ? 1 : -1);
  const double w_pitch = std::sqrt(a_pitch2 + kp_pitch * a_pitch3);
  kd_pitch = (2 * 0.7 * w_pitch - a_pitch1) / a_pitch3;
  const double pitch_dc = kp_pitch * a_pitch3 / (a_pitch2 + kp_pitch * a_pitch3);
  // Altitude from pitch: h ~ Va theta / s, closed by a PI loop 15 times slower than pitch.
  const double w_altitude = w_pitch / 15;
  kp_altitude = 2 * 0.9 * w_altitude / (pitch_dc * va);
  ki_altitude = w_altitude * w_altitude / (pitch_dc * va);
  // Airspeed from throttle: Va' = -a1 Va + a2 delta_t.
  FixedWingControls trim_controls;
  trim_controls.elevator = trim_.elevator;
  trim_controls.throttle = trim_.throttle;
  const Vec3 v(va * std::cos(trim_.alpha), 0, va * std::sin(trim_.alpha));
  const BodyWrench at_trim = fixed_wing_forces(p, v, Vec3::Zero(), trim_controls);
  const double drag_coefficient =
      -(at_trim.force.x() - at_trim.thrust) / (q_bar * s);  // axial, near the drag at small alpha
  const double a_speed1 =
      rho * va * s * drag_coefficient / p.mass + rho * p.prop_area * p.c_prop * va / p.mass;
  const double a_speed2 =
      rho * p.prop_area * p.c_prop * p.k_motor * p.k_motor * trim_.throttle / p.mass;
  const double w_speed = 0.8;
  kp_speed = (2 * 0.9 * w_speed - a_speed1) / a_speed2;
  ki_speed = w_speed * w_speed / a_speed2;
  // Yaw damper: the Dutch roll's yaw rate r' = N_beta beta + N_r r + N_delta_r delta_r damped to
  // zeta = 0.7 about the turn's own yaw rate.
  const double n_beta = q_bar * s * b * p.c_yaw_beta / jz;
  const double n_r = q_bar * s * b * p.c_yaw_r * b / (2 * va) / jz;
  const double n_rudder = q_bar * s * b * p.c_yaw_rudder / jz;
  const double w_dutch = std::sqrt(std::max(n_beta, 1e-6));
  kd_yaw = std::max(0.0, (-2 * 0.7 * w_dutch - n_r) / n_rudder);
  // Sideslip: the weathercock stiffness N_beta makes steady sideslip -N_delta_r / N_beta per
  // radian of rudder, so an integral of gain k closes with time constant N_beta / (-N_rudder k)
  // (1 s below); a positive rudder yaws the nose left, raising the sideslip.
  ki_sideslip = n_beta / std::max(-n_rudder, 1e-6);
  kp_sideslip = 0.1 * ki_sideslip;
  roll_integral_limit_ = 0.5 * limit / ki_roll;
  sideslip_integral_limit_ = limit / ki_sideslip;
  altitude_integral_limit_ = 0.1 / ki_altitude;
  cl_trim_ =
      2 * p.mass * kGravity / (p.air_density * p.cruise_speed * p.cruise_speed * p.wing_area);
}

FixedWingControls FixedWingAutopilot::step(const FixedWingParams& p, const BodyState& body,
                                           const AirData& air, const FixedWingCommand& command,
                                           double dt) {
  const double va = std::max(air.airspeed, 1.0);
  const Mat3& r = body.rotation;
  const double roll = std::atan2(r(2, 1), r(2, 2));
  const double pitch = std::asin(std::clamp(r(2, 0), -1.0, 1.0));
  const Vec3 rates = flip(body.rates);  // p, q, r in the book's frame
  const double limit = p.surface_limit;
  FixedWingControls c;

  const double bank = clamp_abs(command.bank, p.max_bank);
  roll_integral_ = clamp_abs(roll_integral_ + (bank - roll) * dt, roll_integral_limit_);
  c.aileron =
      clamp_abs(kp_roll * (bank - roll) - kd_roll * rates.x() + ki_roll * roll_integral_, limit);
  // The yaw rate of a coordinated turn at this bank, g sin(phi) / Va about body z.
  const double turn_yaw_rate = kGravity * std::sin(roll) / va;
  sideslip_integral_ = clamp_abs(sideslip_integral_ + air.beta * dt, sideslip_integral_limit_);
  c.rudder = clamp_abs(kd_yaw * (rates.z() - turn_yaw_rate) - kp_sideslip * air.beta -
                           ki_sideslip * sideslip_integral_,
                       limit);

  const double altitude_error = command.altitude - body.position.z();
  if (std::abs(altitude_error) < 5) {
    altitude_integral_ = std::clamp(altitude_integral_ + altitude_error * dt,
                                    -altitude_integral_limit_, altitude_integral_limit_);
  }
  // Level flight at this speed and bank needs C_L = 2 m g / (rho Va^2 S cos phi): the pitch
  // feed-forward is the trim's plus the angle of attack for the extra lift.
  const double cl_needed = 2 * p.mass * kGravity /
                           (p.air_density * va * va * p.wing_area * std::max(std::cos(roll), 0.3));
  const double pitch_feedforward =
      trim_.alpha + std::clamp((cl_needed - cl_trim_) / p.c_lift_alpha, -0.1, 0.2);
  const double speed_deficit = std::max(0.0, p.min_speed - air.airspeed);
  const double pitch_cmd = clamp_abs(pitch_feedforward + kp_altitude * altitude_error +
                                         ki_altitude * altitude_integral_ - 0.05 * speed_deficit,
                                     p.max_pitch);
  c.elevator =
      clamp_abs(trim_.elevator + kp_pitch * (pitch_cmd - pitch) - kd_pitch * rates.y(), limit);

  const double speed_error = command.airspeed - air.airspeed;
  const double throttle = trim_.throttle + kp_speed * speed_error + ki_speed * speed_integral_;
  // Integrate only while the throttle is not saturated in the error's direction.
  if ((throttle < 1 || speed_error < 0) && (throttle > 0 || speed_error > 0)) {
    speed_integral_ += speed_error * dt;
  }
  c.throttle = speed_deficit > 0 ? 1.0 : std::clamp(throttle, 0.0, 1.0);
  return c;
}

Wrench fixed_wing_step(const FixedWingParams& p, FixedWingAutopilot& autopilot,
                       const BodyState& body, const Vec3& wind, const Goal& goal, double dt) {
  // Guidance, over the ground.
  const Vec3& pos = body.position;
  const Eigen::Vector2d to_target = goal.target.head<2>() - pos.head<2>();
  const double course = std::atan2(body.velocity.y(), body.velocity.x());
  double course_cmd;
  double roll_feedforward = 0;
  if (to_target.norm() > 2 * p.loiter_radius) {
    course_cmd = std::atan2(to_target.y(), to_target.x());
  } else {
    // The bank a steady left turn of the loiter radius needs, so the course error stays small.
    const double ground_speed = body.velocity.head<2>().norm();
    roll_feedforward = -std::atan(ground_speed * ground_speed / (kGravity * p.loiter_radius));
    // Counter-clockwise orbit vector field (Beard & McLain section 10.3 with k = 2).
    const Eigen::Vector2d r = -to_target;
    const double d = r.norm();
    course_cmd = std::atan2(r.y(), r.x()) + std::numbers::pi / 2 +
                 std::atan(2.0 * (d - p.loiter_radius) / p.loiter_radius);
  }
  // Right bank (positive roll) turns clockwise, so a course to the left needs a negative roll.
  FixedWingCommand command;
  command.bank = roll_feedforward - p.heading_gain * wrap_angle(course_cmd - course);
  command.altitude = goal.target.z();
  command.airspeed = std::max(p.cruise_speed, p.min_speed);
  const AirData air = air_data(body, wind);
  return fixed_wing_wrench(p, body, air, autopilot.step(p, body, air, command, dt));
}

Wrench fixed_wing_wrench(const FixedWingParams& p, const BodyState& body, const AirData& air,
                         const FixedWingControls& controls) {
  const BodyWrench bw = fixed_wing_forces(p, air, flip(body.rates), controls);
  Wrench w;
  w.force = body.rotation * flip(bw.force);
  w.torque = flip(bw.moment);
  w.power = std::max(0.0, bw.thrust) * air.airspeed / p.propulsive_efficiency;
  return w;
}

namespace {

const Fields<FixedWingParams>& fixed_wing_fields() {
  static const Fields<FixedWingParams> fields = [] {
    using P = FixedWingParams;
    Fields<P> f;
    add_common_vehicle_fields(f);
    f.add(
         "inertia_x", [](P& p) -> double& { return p.inertia.x(); }, "kg m^2, J_x")
        .greater_than(0);
    f.add(
         "inertia_y", [](P& p) -> double& { return p.inertia.y(); }, "kg m^2, J_y")
        .greater_than(0);
    f.add(
         "inertia_z", [](P& p) -> double& { return p.inertia.z(); }, "kg m^2, J_z")
        .greater_than(0);
    f.add("inertia_xz", &P::inertia_xz, "kg m^2, J_xz (z down)");
    f.add("wing_area", &P::wing_area, "m^2, S").greater_than(0);
    f.add("wing_span", &P::wing_span, "m, b").greater_than(0);
    f.add("chord", &P::chord, "m, mean aerodynamic chord c").greater_than(0);
    f.add("air_density", &P::air_density, "kg/m^3").greater_than(0);
    f.add("prop_area", &P::prop_area, "m^2, S_prop").greater_than(0);
    f.add("k_motor", &P::k_motor, "m/s of propeller outflow at full throttle").greater_than(0);
    f.add("c_prop", &P::c_prop, "propeller coefficient").greater_than(0);
    f.add("oswald", &P::oswald, "Oswald efficiency e").in_range(0.1, 1);
    const std::pair<const char*, double P::*> coefficients[] = {
        {"c_lift_0", &P::c_lift_0},
        {"c_lift_alpha", &P::c_lift_alpha},
        {"c_lift_q", &P::c_lift_q},
        {"c_lift_elevator", &P::c_lift_elevator},
        {"c_drag_p", &P::c_drag_p},
        {"c_drag_q", &P::c_drag_q},
        {"c_drag_elevator", &P::c_drag_elevator},
        {"c_m_0", &P::c_m_0},
        {"c_m_alpha", &P::c_m_alpha},
        {"c_m_q", &P::c_m_q},
        {"c_m_elevator", &P::c_m_elevator},
        {"c_y_0", &P::c_y_0},
        {"c_y_beta", &P::c_y_beta},
        {"c_y_p", &P::c_y_p},
        {"c_y_r", &P::c_y_r},
        {"c_y_aileron", &P::c_y_aileron},
        {"c_y_rudder", &P::c_y_rudder},
        {"c_roll_0", &P::c_roll_0},
        {"c_roll_beta", &P::c_roll_beta},
        {"c_roll_p", &P::c_roll_p},
        {"c_roll_r", &P::c_roll_r},
        {"c_roll_aileron", &P::c_roll_aileron},
        {"c_roll_rudder", &P::c_roll_rudder},
        {"c_yaw_0", &P::c_yaw_0},
        {"c_yaw_beta", &P::c_yaw_beta},
        {"c_yaw_p", &P::c_yaw_p},
        {"c_yaw_r", &P::c_yaw_r},
        {"c_yaw_aileron", &P::c_yaw_aileron},
        {"c_yaw_rudder", &P::c_yaw_rudder},
    };
    for (const auto& [name, member] : coefficients) {
      f.add(name, member, "per rad (Beard & McLain Table E.2)").in_range(-100, 100);
    }
    f.add("stall_angle", &P::stall_angle, "rad, alpha_0 of the stall blend").in_range(0.1, 1.2);
    f.add("stall_sharpness", &P::stall_sharpness, "M of the stall blend").greater_than(0);
    f.add("surface_limit", &P::surface_limit, "rad, largest surface deflection")
        .in_range(0.05, 1.0);
    f.add("propulsive_efficiency", &P::propulsive_efficiency, "thrust power / shaft power")
        .in_range(0.05, 1);
    f.add("cruise_speed", &P::cruise_speed, "m/s").greater_than(0);
    f.add("min_speed", &P::min_speed, "m/s, must be above the stall speed").greater_than(0);
    f.add("max_bank", &P::max_bank, "rad").in_range(0.05, 1.2);
    f.add("max_pitch", &P::max_pitch, "rad").in_range(0.05, 0.8);
    f.add("loiter_radius", &P::loiter_radius, "m, must be a turn the bank limit allows")
        .greater_than(0);
    f.add("heading_gain", &P::heading_gain, "rad of bank per rad of course error").greater_than(0);
    f.check([](const P& w, const Params& p) {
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
      try {
        trim_level(w, w.cruise_speed);
        trim_level(w, w.min_speed);
      } catch (const std::invalid_argument& e) {
        p.fail("cruise_speed", std::string("the airframe cannot fly level: ") + e.what());
      }
    });
    return f;
  }();
  return fields;
}

[[maybe_unused]] const bool registered = VehicleKindRegistry::global().add(
    VehicleKindRegistry::component("fixed_wing",
                                   "six-degree-of-freedom fixed-wing aircraft (Aerosonde, "
                                   "Beard & McLain 2012)",
                                   fixed_wing_fields(), &make_vehicle<FixedWingParams>));

}  // namespace

std::unique_ptr<VehicleDynamics> FixedWingParams::make_dynamics() const {
  return stepped_dynamics(*this, FixedWingAutopilot(*this), &fixed_wing_step);
}

BodyState FixedWingParams::start_state(const Vec3& position) const {
  return level_cruise(*this, position, 0.0);
}

}  // namespace marl::sim
