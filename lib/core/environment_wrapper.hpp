#pragma once

#include "core/environment.hpp"

namespace marl {

/// An environment that forwards everything to the one it wraps; decorators (pixel observations,
/// video recording, observation history) override what they change.
class EnvironmentWrapper : public Environment {
 public:
  /// Wraps `inner`, which must outlive the wrapper (decorators own it).
  explicit EnvironmentWrapper(Environment& inner) : inner_(inner) {}

  /// The wrapped environment.
  const Environment& inner() const { return inner_; }
  /// The wrapped environment.
  Environment& inner() { return inner_; }

  int num_agents() const override { return inner_.num_agents(); }
  int num_actions(int agent) const override { return inner_.num_actions(agent); }
  std::vector<int> observation_shape(int agent) const override {
    return inner_.observation_shape(agent);
  }
  std::vector<int> state_shape() const override { return inner_.state_shape(); }
  void reset(Rng& rng) override { inner_.reset(rng); }
  StepStatus step(std::span<const int> joint_action, std::span<double> rewards, Rng& rng) override {
    return inner_.step(joint_action, rewards, rng);
  }
  int step_limit() const override { return inner_.step_limit(); }
  std::vector<std::string> episode_metric_names() const override {
    return inner_.episode_metric_names();
  }
  void episode_metrics(std::span<double> out) const override { inner_.episode_metrics(out); }
  bool has_credit() const override { return inner_.has_credit(); }
  void credit(std::span<double> out) const override { inner_.credit(out); }
  void observe(int agent, std::span<float> out) const override { inner_.observe(agent, out); }
  void state(std::span<float> out) const override { inner_.state(out); }
  void action_mask(int agent, std::span<std::uint8_t> mask) const override {
    inner_.action_mask(agent, mask);
  }
  bool forbids_masked_actions() const override { return inner_.forbids_masked_actions(); }
  const TabularModel* tabular_model() const override { return inner_.tabular_model(); }
  const FactoredModel* factored_model() const override { return inner_.factored_model(); }
  int tabular_state() const override { return inner_.tabular_state(); }
  bool has_heuristic() const override { return inner_.has_heuristic(); }
  void heuristic_action(std::span<int> joint_action) override {
    inner_.heuristic_action(joint_action);
  }
  void set_tabular_state(int state) override { inner_.set_tabular_state(state); }

 private:
  Environment& inner_;
};

}  // namespace marl
