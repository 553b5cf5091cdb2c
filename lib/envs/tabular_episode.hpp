#pragma once

#include <stdexcept>
#include <string>
#include <utility>

#include "core/environment.hpp"
#include "core/tabular_model.hpp"

namespace marl::envs {

/// The mutable state of one episode of a single-agent environment over a tabular model (its
/// state index, the steps taken, whether it ended), shared by GridWorld and BlocksWorld, with the
/// tabular face a planner or an exact evaluation uses.
class TabularEpisode : public Environment {
 public:
  int tabular_state() const override { return state_; }
  /// The episode continues from `state` (std::out_of_range outside the model), at step 0.
  void set_tabular_state(int state) override {
    const TabularModel& m = *tabular_model();
    if (state < 0 || state >= m.num_states()) {
      throw std::out_of_range(name_ + " state " + std::to_string(state) + " out of range");
    }
    state_ = state;
    steps_ = 0;
    done_ = m.is_terminal(state);
  }

 protected:
  /// `name` names the environment in messages.
  explicit TabularEpisode(std::string name) : name_(std::move(name)) {}

  int state_ = 0;
  int steps_ = 0;
  bool done_ = true;

 private:
  std::string name_;
};

}  // namespace marl::envs
