#include "envs/cartpole.hpp"

#include <cmath>
#include <stdexcept>

#include "core/registry.hpp"

namespace marl::envs {

namespace {
constexpr double kGravity = 9.8, kMassCart = 1.0, kMassPole = 0.1;
constexpr double kTotalMass = kMassCart + kMassPole, kLength = 0.5;
constexpr double kPoleMassLength = kMassPole * kLength, kForceMag = 10.0, kTau = 0.02;
constexpr double kThetaThreshold = 12 * 2 * M_PI / 360, kXThreshold = 2.4;
}  // namespace

void CartPole::reset(Rng& rng) {
  auto u = [&] { return -0.05 + 0.1 * rng.uniform(); };
  s_.x = u();
  s_.x_dot = u();
  s_.theta = u();
  s_.theta_dot = u();
  steps_ = 0;
  done_ = false;
}

StepStatus CartPole::step(std::span<const int> joint_action, std::span<double> rewards, Rng&) {
  if (done_) throw std::logic_error("CartPole::step called on a finished episode; call reset()");
  const int a = joint_action[0];
  if (a != 0 && a != 1) throw std::out_of_range("CartPole action out of range");
  const double force = a == 1 ? kForceMag : -kForceMag;
  const double cos_t = std::cos(s_.theta), sin_t = std::sin(s_.theta);
  const double temp = (force + kPoleMassLength * s_.theta_dot * s_.theta_dot * sin_t) / kTotalMass;
  const double theta_acc = (kGravity * sin_t - cos_t * temp) /
                           (kLength * (4.0 / 3.0 - kMassPole * cos_t * cos_t / kTotalMass));
  const double x_acc = temp - kPoleMassLength * theta_acc * cos_t / kTotalMass;
  // Gymnasium's default "euler" integrator: positions first, from the old velocities.
  s_.x += kTau * s_.x_dot;
  s_.x_dot += kTau * x_acc;
  s_.theta += kTau * s_.theta_dot;
  s_.theta_dot += kTau * theta_acc;
  ++steps_;
  StepStatus status;
  status.terminated = s_.x < -kXThreshold || s_.x > kXThreshold || s_.theta < -kThetaThreshold ||
                      s_.theta > kThetaThreshold;
  status.truncated = !status.terminated && steps_ >= max_steps_;
  rewards[0] = 1.0;
  done_ = status.terminated || status.truncated;
  return status;
}

void CartPole::observe(int, std::span<float> out) const {
  out[0] = static_cast<float>(s_.x);
  out[1] = static_cast<float>(s_.x_dot);
  out[2] = static_cast<float>(s_.theta);
  out[3] = static_cast<float>(s_.theta_dot);
}

namespace {
struct CartPoleConfig {
  int max_steps = 500;
};

const Fields<CartPoleConfig>& cartpole_fields() {
  static const Fields<CartPoleConfig> fields = [] {
    Fields<CartPoleConfig> f;
    f.add("max_steps", &CartPoleConfig::max_steps, "episode step cap (CartPole-v1: 500)")
        .in_range(1, 1e9);
    return f;
  }();
  return fields;
}

[[maybe_unused]] const bool registered =
    EnvironmentRegistry::global().add(EnvironmentRegistry::component(
        "cartpole", "Gymnasium's CartPole-v1 with its exact dynamics, bounds, reward and cap",
        cartpole_fields(),
        [](const CartPoleConfig& c, const Params&) -> std::unique_ptr<Environment> {
          return std::make_unique<CartPole>(c.max_steps);
        }));
}  // namespace

}  // namespace marl::envs
