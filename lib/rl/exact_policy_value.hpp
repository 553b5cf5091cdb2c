#pragma once

#include <memory>
#include <span>
#include <vector>

#include "core/environment.hpp"
#include "core/evaluation.hpp"
#include "rl/q_network.hpp"
#include "rl/tabular.hpp"

namespace marl::rl {

/// The exact value of a learner's greedy policy from the start distribution, next to the optimum
/// V*(start) from value iteration, for environments with a tabular model. Monte-Carlo evaluation
/// returns are noisy, and two equally optimal policies can score differently on the same random
/// numbers; this is the noise-free yardstick for "has reached the optimum".
class ExactPolicyValue {
 public:
  /// Models with more (state, action) pairs than this are not compiled: evaluation of a policy
  /// then costs more than the training between two evaluations.
  static constexpr double kMaxRows = 5e6;

  /// Whether the environment has a tabular model small enough to compile.
  static bool available(const Environment& env);
  /// nullptr when it is not available().
  static std::unique_ptr<ExactPolicyValue> create(const Environment& env, double gamma);

  ExactPolicyValue(const TabularModel& model, double gamma);

  double optimal_value() const { return optimal_value_; }
  int num_states() const { return model_.num_states; }

  /// sum_s0 p(s0) V^pi(s0) for the deterministic policy pi[s] (a joint action index of the model).
  double value(std::span<const int> policy) const;

  /// The network's greedy joint action in every state. Moves `env` through the states, so the
  /// caller resets it afterwards.
  void greedy_policy(QNetwork& q, Environment& env, std::vector<int>& policy) const;
  /// value() of that greedy policy (same caveat about `env`).
  double greedy_value(QNetwork& q, Environment& env);
  /// value() of any deterministic joint policy, asked in every state of the model (the
  /// decentralized learners' policies read the agents' observations there). Same caveat.
  double value_of(const JointPolicy& policy, Environment& env);

 private:
  double start_value(std::span<const double> v) const;

  CompiledModel model_;
  double gamma_;
  double optimal_value_ = 0;
  std::vector<int> policy_;  ///< scratch of greedy_value
};

}  // namespace marl::rl
