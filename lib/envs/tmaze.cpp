#include "envs/tmaze.hpp"

#include <stdexcept>

#include "core/registry.hpp"

namespace marl::envs {

namespace {
constexpr double kBump = -0.1;
}  // namespace

TMaze::TMaze(int length, int max_steps) : length_(length), max_steps_(max_steps) {
  if (length < 1 || max_steps < 1) throw std::invalid_argument("a T-maze needs length, steps >= 1");
}

void TMaze::reset(Rng& rng) {
  position_ = 0;
  cue_ = 1 + static_cast<int>(rng.below(2));
  steps_ = 0;
  done_ = false;
}

StepStatus TMaze::step(std::span<const int> joint_action, std::span<double> rewards, Rng&) {
  if (done_) throw std::logic_error("TMaze::step called on a finished episode; call reset()");
  const int a = joint_action[0];
  if (a < 0 || a > 2) throw std::out_of_range("TMaze action out of range");
  StepStatus status;
  rewards[0] = 0;
  if (position_ < length_) {
    if (a == 0) {
      ++position_;
    } else {
      rewards[0] = kBump;
    }
  } else if (a == 0) {
    rewards[0] = kBump;
  } else {
    rewards[0] = a == cue_ ? 1.0 : -1.0;
    status.terminated = true;
  }
  ++steps_;
  status.truncated = !status.terminated && steps_ >= max_steps_;
  done_ = status.terminated || status.truncated;
  return status;
}

void TMaze::observe(int, std::span<float> out) const {
  out[0] = position_ == 0 && cue_ == 1 ? 1.0f : 0.0f;
  out[1] = position_ == 0 && cue_ == 2 ? 1.0f : 0.0f;
  out[2] = position_ > 0 && position_ < length_ ? 1.0f : 0.0f;
  out[3] = position_ == length_ ? 1.0f : 0.0f;
}

void TMaze::state(std::span<float> out) const {
  out[0] = static_cast<float>(position_) / static_cast<float>(length_);
  out[1] = cue_ == 1 ? 1.0f : 0.0f;
  out[2] = cue_ == 2 ? 1.0f : 0.0f;
}

namespace {
struct TMazeConfig {
  int length = 10;
  int max_steps = 0;  ///< 0: four times the length
};

const Fields<TMazeConfig>& tmaze_fields() {
  static const Fields<TMazeConfig> fields = [] {
    Fields<TMazeConfig> f;
    f.add("length", &TMazeConfig::length,
          "corridor cells between the cue and the junction (the steps the cue must be "
          "remembered)")
        .in_range(1, 1e6);
    f.add("max_steps", &TMazeConfig::max_steps, "episode step cap; 0: four times the length")
        .in_range(0, 1e9);
    return f;
  }();
  return fields;
}

[[maybe_unused]] const bool registered =
    EnvironmentRegistry::global().add(EnvironmentRegistry::component(
        "tmaze",
        "Bakker's T-maze: remember a cue seen at the start to turn the right way at the end of "
        "a corridor (a memory task for recurrent agents)",
        tmaze_fields(), [](const TMazeConfig& c, const Params&) -> std::unique_ptr<Environment> {
          return std::make_unique<TMaze>(c.length, c.max_steps > 0 ? c.max_steps : 4 * c.length);
        }));
}  // namespace

}  // namespace marl::envs
