#pragma once

#include <cstdint>
#include <span>
#include <string>
#include <utility>
#include <vector>

namespace marl {

/// One outcome of an action: the next state, its probability and the reward.
struct Transition {
  int next_state;      ///< index of s'
  double probability;  ///< T(s, a, s')
  double reward;       ///< team reward of this outcome
};

/// The explicit model of a finite MDP (or of an MMDP over its joint state and joint action):
/// what value iteration sweeps and what trajectory-based methods sample from. Immutable: its
/// queries may be made from several threads at once (compile_model does), so a model keeps no
/// mutable cache shared between threads (a thread_local one is fine).
///
/// Conventions: a terminal state is absorbing, transitions(terminal, a) = {(terminal, 1, 0)}, so
/// every row is a probability distribution; outcomes with the same next state are merged.
class TabularModel {
 public:
  virtual ~TabularModel() = default;

  /// The number of states.
  virtual int num_states() const = 0;
  /// The number of (joint) actions.
  virtual int num_actions() const = 0;
  /// Replaces `out` with the outcomes of taking `action` in `state`.
  virtual void transitions(int state, int action, std::vector<Transition>& out) const = 0;
  /// Whether the state ends the episode.
  virtual bool is_terminal(int state) const = 0;
  /// Start states and their probabilities (summing to 1).
  virtual std::vector<std::pair<int, double>> initial_distribution() const = 0;

  /// How a state reads to a person: the column names of values.csv ("row", "col") and the
  /// matching coordinates of one state.
  virtual std::vector<std::string> state_columns() const = 0;
  /// The values of the state variables named by state_columns().
  virtual std::vector<std::int64_t> state_coordinates(int state) const = 0;
  /// A readable name of an action.
  virtual std::string action_name(int action) const = 0;
  /// Whether `action` may be taken in `state` (the joint action mask: every agent's own action
  /// allowed). Learners never take an invalid action; value iteration maximises over valid ones.
  /// A non-terminal state has at least one valid action.
  virtual bool action_valid(int /*state*/, int /*action*/) const { return true; }
  /// The per-agent actions of a (joint) action index; one entry per agent.
  virtual void joint_action(int action, std::span<int> per_agent) const { per_agent[0] = action; }

  /// A human-readable picture of a policy; `greedy[s]` is -1 for terminal states.
  virtual std::string render_policy(std::span<const int> greedy,
                                    std::span<const double> values) const = 0;
};

}  // namespace marl
