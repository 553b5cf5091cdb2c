#pragma once

#include <span>
#include <utility>
#include <vector>

#include "core/tabular_model.hpp"

namespace marl {

/// An MMDP whose transition factors per agent: each agent's next local state depends only on its
/// own local state and action, T(s, a, s') = prod_i T_i(l_i, a_i, l'_i), and the agents are
/// coupled only through the reward and termination. The reward of a step is
///
///   R(s, a, s') = state_reward(s) + sum_i r_i(l_i, a_i, l'_i) + arrival_reward(s'),
///
/// with r_i the agent's own part (in each local outcome). A terminal state is absorbing and pays
/// nothing further, as in TabularModel. The joint state index is mixed radix with agent 0 fastest,
/// s = l_0 + L_0 (l_1 + L_1 (...)), the same order as the joint action. Immutable.
///
/// This is what lets exact dynamic programming go past a compiled model: the expectation over s'
/// is a product of per-agent factors, so no joint transition row is ever stored.
class FactoredModel {
 public:
  virtual ~FactoredModel() = default;

  /// The number of agents.
  virtual int num_agents() const = 0;
  /// The number of local states of `agent`.
  virtual int local_states(int agent) const = 0;
  /// The number of actions of `agent`.
  virtual int local_actions(int agent) const = 0;
  /// Whether `agent` may take `action` in local state `local` (the action mask).
  virtual bool local_action_valid(int agent, int local, int action) const = 0;
  /// Replaces `out` with the outcomes of `agent`'s `action` in `local`: distinct next local
  /// states, probabilities summing to 1, and the agent's own reward r_i of each outcome.
  virtual void local_transitions(int agent, int local, int action,
                                 std::vector<Transition>& out) const = 0;
  /// The part of the reward fixed by the state before the step (one entry per agent in `local`).
  virtual double state_reward(std::span<const int> local) const = 0;
  /// The part of the reward paid on arriving in a state.
  virtual double arrival_reward(std::span<const int> local) const = 0;
  /// Whether the state ends the episode.
  virtual bool is_terminal(std::span<const int> local) const = 0;
  /// Start states (one local state per agent) and their probabilities.
  virtual std::vector<std::pair<std::vector<int>, double>> initial_states() const = 0;
};

/// Mixed-radix indexing of a FactoredModel's joint states (agent 0 fastest).
class FactoredIndex {
 public:
  /// The index of `model`'s joint states.
  explicit FactoredIndex(const FactoredModel& model);

  /// The number of agents.
  int agents() const { return static_cast<int>(sizes_.size()); }
  /// prod_i L_i, as a double (it need not fit any integer type the caller uses).
  double size() const { return size_; }
  /// The joint index of one local state per agent.
  std::size_t encode(std::span<const int> local) const;
  /// The local states of a joint index.
  void decode(std::size_t state, std::span<int> local) const;

 private:
  std::vector<int> sizes_;
  double size_ = 1;
};

/// The joint outcomes of a joint action of a factored model, as a TabularModel row: the product
/// of the agents' local outcomes (distinct, as the index is a bijection) with the full reward.
/// A terminal state gives {(state, 1, 0)}. Indices are ints, so the caller's model must fit one.
void factored_transitions(const FactoredModel& model, const FactoredIndex& index,
                          std::span<const int> local, std::span<const int> actions,
                          std::vector<Transition>& out);

}  // namespace marl
