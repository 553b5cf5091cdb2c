#pragma once

#include <cstdint>
#include <span>
#include <vector>

#include "core/environment.hpp"

namespace marl {

/// What a policy sees of an environment, given from outside: each agent's observation and
/// action mask, and the global state, written into its buffers by code that steps the
/// environment itself (Python's, through marl_run.load_policy), with the shapes and action
/// counts of the environment it was made like. A saved policy (GreedyPolicy::act) reads it as
/// it reads the environment it was trained on; it cannot be reset or stepped, and a policy that
/// reads more than observations, masks and the state is refused where it is loaded.
class ObservedEnvironment final : public Environment {
 public:
  /// Buffers of `like`'s shapes: observations and state zero, every action valid.
  explicit ObservedEnvironment(const Environment& like);

  /// Agent `agent`'s observation (observation_shape(agent) numbers, row-major) to write.
  std::span<float> observation(int agent);
  /// Agent `agent`'s action mask (num_actions(agent) entries, 1 where valid) to write.
  std::span<std::uint8_t> mask(int agent);
  /// The global state (state_shape() numbers) to write.
  std::span<float> global_state() { return state_; }

  int num_agents() const override { return static_cast<int>(actions_.size()); }
  int num_actions(int agent) const override;
  std::vector<int> observation_shape(int agent) const override;
  std::vector<int> state_shape() const override { return state_shape_; }
  void reset(Rng& rng) override;
  StepStatus step(std::span<const int> joint_action, std::span<double> rewards, Rng& rng) override;
  int step_limit() const override { return step_limit_; }
  void observe(int agent, std::span<float> out) const override;
  void state(std::span<float> out) const override;
  void action_mask(int agent, std::span<std::uint8_t> mask) const override;
  bool forbids_masked_actions() const override { return forbids_masked_; }

 private:
  std::vector<int> actions_;
  std::vector<std::vector<int>> observation_shapes_;
  std::vector<int> state_shape_;
  int step_limit_;
  bool forbids_masked_;
  std::vector<std::vector<float>> observations_;
  std::vector<std::vector<std::uint8_t>> masks_;
  std::vector<float> state_;
};

}  // namespace marl
