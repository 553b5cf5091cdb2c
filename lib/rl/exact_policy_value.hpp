#pragma once

#include <functional>
#include <memory>
#include <span>
#include <vector>

#include "core/environment.hpp"
#include "core/evaluation.hpp"
#include "core/factored_model.hpp"
#include "rl/q_network.hpp"
#include "rl/tabular.hpp"

namespace marl::rl {

/// The exact value of a learner's greedy policy from the start distribution, next to the optimum
/// V*(start) from value iteration, for environments with a tabular model. Monte-Carlo evaluation
/// returns are noisy, and two equally optimal policies can score differently on the same random
/// numbers; this is the noise-free yardstick for "has reached the optimum".
///
/// Two ways to get there. A model of at most kMaxRows (state, action) pairs is compiled: V* by
/// value iteration on it, a policy's value by evaluating it in every state. A larger one with a
/// factored model (PST at n = 3: 5.45 million states x 27 joint actions) gets V* from
/// FactoredBellman, and a policy is evaluated on the states it reaches from the start only: the
/// policy is asked in each reached state, the joint outcomes come from the model's rows, and its
/// Bellman equation is iterated on that graph. Both are exact to 1e-12 in the value.
class ExactPolicyValue {
 public:
  /// Models with more (state, action) pairs than this are not compiled: evaluation of a policy
  /// then costs more than the training between two evaluations.
  static constexpr double kMaxRows = 5e6;
  /// Past this many joint states, not even the factored way is tried: its vectors are per state,
  /// and a solve of 10^8 states takes longer than most runs it would judge (PST at n = 3, 5.45
  /// million states, solves in seconds; 4-agent Rendezvous on 10x10, 6.6*10^7, in tens of minutes).
  static constexpr double kMaxFactoredStates = 1e7;
  /// Why a learner's `reference: optimum` is refused where it is not available().
  static constexpr const char* kWhenUnavailable =
      "the optimum needs an environment with a tabular model of at most 5e6 (state, action) "
      "pairs, or a factored model of at most 1e7 joint states, whose solution fits the memory "
      "limit (experiment.memory_limit)";

  /// Whether the environment has a tabular model small enough to compile, or a factored one
  /// small enough to solve, within the run's MemoryBudget.
  static bool available(const Environment& env);
  /// nullptr when it is not available().
  static std::unique_ptr<ExactPolicyValue> create(const Environment& env, double gamma);

  /// The compiled way.
  ExactPolicyValue(const TabularModel& model, double gamma);
  /// The factored way (`model` and `factored` describe the same MMDP).
  ExactPolicyValue(const TabularModel& model, const FactoredModel& factored, double gamma);

  double optimal_value() const { return optimal_value_; }
  int num_states() const { return tabular_.num_states(); }
  /// The states the last policy evaluated reached from the start (all of them when compiled).
  std::size_t reached_states() const { return reached_; }

  /// sum_s0 p(s0) V^pi(s0) for the deterministic policy pi[s] (a joint action index of the model).
  double value(std::span<const int> policy) const;

  /// The network's greedy joint action (among the valid ones) in every state. Moves `env` through
  /// the states, so the caller resets it afterwards. Compiled models only.
  void greedy_policy(QNetwork& q, Environment& env, std::vector<int>& policy) const;
  /// value() of that greedy policy (same caveat about `env`).
  double greedy_value(QNetwork& q, Environment& env);
  /// value() of any deterministic joint policy, asked in every state of the model (the
  /// decentralized learners' policies read the agents' observations there). Same caveat.
  double value_of(const JointPolicy& policy, Environment& env);

 private:
  double start_value(std::span<const double> v) const;
  /// The factored way: the value of the policy whose joint action in state s is action_of(s).
  double reached_value(const std::function<int(int)>& action_of) const;

  const TabularModel& tabular_;
  bool compiled_ = true;
  CompiledModel model_;  ///< compiled way only
  double gamma_;
  double optimal_value_ = 0;
  std::vector<int> policy_;  ///< scratch of greedy_value
  mutable std::size_t reached_ = 0;
  mutable std::vector<int> slot_;  ///< factored way: state -> reached index, -1 (scratch)
};

}  // namespace marl::rl
