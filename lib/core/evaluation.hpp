#pragma once

#include <functional>
#include <span>
#include <string>
#include <vector>

#include "core/checkpoint.hpp"
#include "core/environment.hpp"
#include "core/rng.hpp"

namespace marl {

/// Fills one action per agent for the environment's current state.
using JointPolicy = std::function<void(const Environment&, std::span<int>)>;

/// A greedy policy as a run executes it: the joint action for the environment's current state,
/// what clears its memory of the episode at each start (empty for a memoryless one), and what
/// of the environment it reads beside the agents' observations and action masks.
struct GreedyPolicy {
  JointPolicy act;                           ///< the joint action in the current state
  std::function<void()> episode_start = {};  ///< after each reset (a recurrent memory)
  bool reads_state = false;                  ///< Environment::state(): a centralized policy
  bool reads_state_index = false;            ///< Environment::tabular_state(): a table over states
};

/// Statistics of an evaluation over several episodes.
struct ReturnStats {
  int episodes = 0;                   ///< episodes run
  double return_mean = 0;             ///< undiscounted team return per episode
  double return_std = 0;              ///< sample standard deviation (n - 1); 0 for a single episode
  double discounted_return_mean = 0;  ///< mean discounted team return
  double steps_mean = 0;              ///< mean episode length
  std::vector<double> agent_return_means;  ///< each agent's own undiscounted return, averaged
  int terminated = 0;  ///< episodes that reached a terminal state (the rest hit the step cap)
  /// The environment's episode_metric_names(); empty where the environment measures nothing
  /// beside the return.
  std::vector<std::string> metric_names = {};
  /// Their means over the episodes, summed in episode order (NaN for an evaluation of none).
  std::vector<double> metric_means = {};

  /// Into a checkpoint.
  void save(StateWriter& w) const;
  /// Back from a checkpoint.
  void load(StateReader& r);
};

/// One evaluation thread's own environment instance and policy: a policy may keep scratch
/// buffers (a network's activations), so threads never share one.
struct EvaluationWorker {
  Environment* env;    ///< this thread's instance of the environment
  JointPolicy policy;  ///< this thread's policy
  /// Called after each reset, before the policy's first action: where a policy keeps a memory
  /// of its episode (a recurrent network's state), it starts afresh there.
  std::function<void()> episode_start = {};
};

/// Runs `episodes` episodes of the policy from reset() to termination or the environment's step
/// cap, shared out among the workers, one thread each. Episode e draws from its own stream
/// (evaluation_episode_stream: substream e of one seed drawn from `rng`) and the statistics are
/// summed in episode order, so the numbers are the same for any number of workers. Returns are
/// team returns (the sum over agents). Returns that overflow a double give infinite means (never
/// NaN), which a run's curve and metrics report as a divergence. An episode that passes the
/// environment's step_limit() without ending is a std::logic_error: no evaluation runs forever.
ReturnStats evaluate_policy(std::span<EvaluationWorker> workers, int episodes, double gamma,
                            Rng& rng);
/// The stream that episode `episode` of an evaluation drawing from `rng` plays on (evaluate_policy
/// gives it that one), for code that replays an evaluation's episodes one at a time.
Rng evaluation_episode_stream(Rng rng, std::uint64_t episode);
/// One policy on several environments at once: for a policy that is safe to call from several
/// threads (a const function of the state, a table lookup).
ReturnStats evaluate_policy(std::span<Environment* const> envs, const JointPolicy& policy,
                            int episodes, double gamma, Rng& rng);
/// The same on one environment and policy, on the caller's thread.
ReturnStats evaluate_policy(Environment& env, const JointPolicy& policy, int episodes, double gamma,
                            Rng& rng);
/// A greedy policy with its episode starts on one environment, on the caller's thread.
ReturnStats evaluate_policy(Environment& env, const GreedyPolicy& policy, int episodes,
                            double gamma, Rng& rng);

}  // namespace marl
