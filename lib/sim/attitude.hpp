#pragma once

#include <array>
#include <cmath>
#include <limits>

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
/// command with a tilt limit (at most `max_horizontal_acceleration`, tilt_acceleration of the
/// largest tilt) -> the force the rotor must produce (gravity and drag compensated).
Vec3 rotorcraft_force_command(const BodyState& body, const Goal& goal, double mass, double drag,
                              double position_gain, double velocity_gain, double max_speed,
                              double max_horizontal_acceleration);

/// g tan(tilt): the horizontal acceleration a rotorcraft holding its height gets at that tilt.
inline double tilt_acceleration(double tilt) {
  return kGravity * std::tan(tilt);
}

/// 1 - exp(-dt / time_constant): the share of its gap a first-order lag closes in one step.
inline double lag_factor(double dt, double time_constant) {
  return 1.0 - std::exp(-dt / time_constant);
}

/// One value of a function of a vehicle's constants and its step length, computed again only
/// when its arguments change: a vehicle flies at one step, so the lags' exp and the tilt
/// limit's tan cost one call per flight instead of one per physics step (they were a tenth of a
/// rotorcraft's step), with the same bits. Kept in the kind's controller state, which one
/// thread steps.
class StepConstant {
 public:
  template <class F, class... Args>
  double operator()(F f, Args... args) {
    static_assert(sizeof...(Args) <= 2, "at most two arguments");
    const std::array<double, 2> key{static_cast<double>(args)...};
    if (!(key[0] == key_[0] && key[1] == key_[1])) {  // NaN at the start: never equal
      key_ = key;
      value_ = f(args...);
    }
    return value_;
  }

 private:
  std::array<double, 2> key_{std::numeric_limits<double>::quiet_NaN(),
                             std::numeric_limits<double>::quiet_NaN()};
  double value_ = 0;
};

/// Heading of the body x axis projected on the ground, from east, counter-clockwise (rad).
double heading(const Mat3& rotation);

/// The angle in (-pi, pi] equal to `a` modulo 2 pi.
double wrap_angle(double a);

}  // namespace marl::sim
