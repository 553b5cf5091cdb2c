#include "envs/observation_history.hpp"

#include <algorithm>
#include <stdexcept>

#include "core/decorators.hpp"
#include "core/error.hpp"
#include "core/sections.hpp"

namespace marl::envs {

ObservationHistory::ObservationHistory(std::unique_ptr<Environment> inner, int history, bool time)
    : EnvironmentWrapper(*inner), owned_(std::move(inner)), history_(history), time_(time) {
  for (int i = 0; i < owned_->num_agents(); ++i) {
    int size = 1;
    for (int d : owned_->observation_shape(i)) size *= d;
    sizes_.push_back(size);
    frames_.emplace_back(static_cast<std::size_t>(history_) * static_cast<std::size_t>(size));
  }
  filled_.assign(sizes_.size(), 0);
}

std::vector<int> ObservationHistory::observation_shape(int agent) const {
  return {history_ * (1 + sizes_[static_cast<std::size_t>(agent)]) + (time_ ? 1 : 0)};
}

void ObservationHistory::record() {
  newest_ = (newest_ + 1) % history_;
  for (std::size_t i = 0; i < sizes_.size(); ++i) {
    const auto size = static_cast<std::size_t>(sizes_[i]);
    owned_->observe(static_cast<int>(i),
                    {frames_[i].data() + static_cast<std::size_t>(newest_) * size, size});
    filled_[i] = std::min(filled_[i] + 1, history_);
  }
}

void ObservationHistory::clear_and_record() {
  std::fill(filled_.begin(), filled_.end(), 0);
  steps_ = 0;
  record();
}

void ObservationHistory::reset(Rng& rng) {
  owned_->reset(rng);
  clear_and_record();
}

StepStatus ObservationHistory::step(std::span<const int> joint_action, std::span<double> rewards,
                                    Rng& rng) {
  const StepStatus status = owned_->step(joint_action, rewards, rng);
  ++steps_;
  record();
  return status;
}

void ObservationHistory::set_tabular_state(int state) {
  owned_->set_tabular_state(state);
  clear_and_record();
}

void ObservationHistory::observe(int agent, std::span<float> out) const {
  const auto i = static_cast<std::size_t>(agent);
  const auto size = static_cast<std::size_t>(sizes_[i]);
  for (int j = 0; j < history_; ++j) {
    float* frame = out.data() + static_cast<std::size_t>(j) * (1 + size);
    if (j < filled_[i]) {
      const int slot = (newest_ - j + history_) % history_;
      frame[0] = 1.0f;
      const float* src = frames_[i].data() + static_cast<std::size_t>(slot) * size;
      std::copy(src, src + size, frame + 1);
    } else {
      std::fill(frame, frame + 1 + size, 0.0f);
    }
  }
  if (time_) {
    const double limit = owned_->step_limit();
    out[static_cast<std::size_t>(history_) * (1 + size)] =
        static_cast<float>(std::max(0.0, limit - steps_) / limit);
  }
}

namespace {

struct ObservationOptions {
  int history = 1;
  bool time = false;
};

const Fields<ObservationOptions>& observation_fields() {
  static const Fields<ObservationOptions> fields = [] {
    Fields<ObservationOptions> f;
    f.add("history", &ObservationOptions::history,
          "each agent observes its last this many observations, newest first, each after a "
          "presence flag (0 for frames before the episode's start)")
        .in_range(1, 64);
    f.add("time", &ObservationOptions::time,
          "each agent's observation ends with the fraction of the episode's step limit still "
          "to go (environments whose episodes are truncated)");
    return f;
  }();
  return fields;
}

[[maybe_unused]] const bool registered_section = SectionRegistry::global().add(
    table_section("observation", "what each agent observes (decentralized learners)",
                  "observation (for the learners that act on the agents' own observations)",
                  observation_fields()));

[[maybe_unused]] const bool registered_decorator = EnvironmentHooks::global().add_decorator(
    {"observation", false, true,
     [](std::unique_ptr<Environment> env,
        const SectionValues& sections) -> std::unique_ptr<Environment> {
       const auto& options = sections.get<ObservationOptions>("observation");
       return std::make_unique<ObservationHistory>(std::move(env), options.history, options.time);
     }});

}  // namespace
}  // namespace marl::envs
