#pragma once

#include <algorithm>
#include <cstdint>
#include <span>
#include <stdexcept>
#include <string>
#include <vector>

#include "core/rng.hpp"
#include "core/tabular_model.hpp"

namespace marl {

class FactoredModel;

/// How a step ended the episode, if it did.
struct StepStatus {
  bool terminated = false;  ///< reached a terminal state of the task
  bool truncated = false;   ///< stopped by the step cap
};

/// A multi-agent environment in the style of PettingZoo's parallel API; a single-agent domain
/// has num_agents() == 1. The constant model (map, dynamics parameters) is shared and never
/// changes; an Environment object holds only the mutable episode state. All randomness comes
/// from the Rng passed in, so any episode can be replayed from a seed.
class Environment {
 public:
  virtual ~Environment() = default;

  /// The number of agents (1 for a single-agent domain).
  virtual int num_agents() const = 0;
  /// The number of actions of `agent`.
  virtual int num_actions(int agent) const = 0;
  /// The shape of `agent`'s local observation.
  virtual std::vector<int> observation_shape(int agent) const = 0;
  /// The shape of the global state (for centralized learners).
  virtual std::vector<int> state_shape() const = 0;

  /// Starts an episode, drawing from `rng`.
  virtual void reset(Rng& rng) = 0;
  /// One action per agent in, one reward per agent out (`rewards` has num_agents() entries).
  virtual StepStatus step(std::span<const int> joint_action, std::span<double> rewards,
                          Rng& rng) = 0;

  /// The most steps an episode can take, positive: the cap where it is truncated, or a proven
  /// bound where it always terminates sooner. Every environment has one, so no evaluation or
  /// training episode can run forever; the evaluation loop enforces it (tests/envs check every
  /// registered environment against it), and observation.time divides by it.
  virtual int step_limit() const = 0;

  /// The names of what the domain measures of an episode beside its return (a mission's mean
  /// cell age, its coverage, each vehicle's energy): evaluations report their means over the
  /// episodes as eval_<name> (summary.json, eval.json and the learning curve). None by default.
  virtual std::vector<std::string> episode_metric_names() const { return {}; }
  /// The episode's values of episode_metric_names(), one each, read once the episode has ended
  /// (terminated or cut at the step limit) and before the next reset.
  virtual void episode_metrics(std::span<double> /*out*/) const {}

  /// Whether step() also works out each agent's own credit for the step (credit()).
  virtual bool has_credit() const { return false; }
  /// Each agent's own share of the last step's outcome (num_agents() entries): what a learner
  /// that trains on credit instead of the team reward sees, its sum over the episode and the
  /// agents equal to the team return up to terms no action changes (the domain says which).
  /// Learners are evaluated on step()'s rewards whatever they trained on.
  virtual void credit(std::span<double> /*out*/) const {
    throw std::logic_error("this environment works out no per-agent credit");
  }

  /// The agent's local observation and the global state, written into `out` (sized by the
  /// matching shape).
  virtual void observe(int agent, std::span<float> out) const = 0;
  /// Writes the global state.
  virtual void state(std::span<float> out) const = 0;

  /// Which of the agent's actions can change the state in the current state (1) and which leave
  /// it unchanged (0), or, where forbids_masked_actions(), may not be taken at all (0); domains
  /// without invalid actions keep the default, all 1.
  virtual void action_mask(int /*agent*/, std::span<std::uint8_t> mask) const {
    std::fill(mask.begin(), mask.end(), std::uint8_t{1});
  }

  /// Whether an action outside action_mask() is forbidden (step() refuses it), so that every
  /// learner must choose among the valid actions; false where a masked action is a mere no-op.
  virtual bool forbids_masked_actions() const { return false; }

  /// The explicit model, when the domain has one (nullptr otherwise), and the index of the
  /// current state in it.
  virtual const TabularModel* tabular_model() const { return nullptr; }
  /// The per-agent factored model, when the domain has one (nullptr otherwise): exact dynamic
  /// programming then scales past the compiled tabular model.
  virtual const FactoredModel* factored_model() const { return nullptr; }
  /// The index of the current state in tabular_model() (domains with one).
  virtual int tabular_state() const {
    throw std::logic_error("this environment has no tabular model");
  }
  /// A hand-written policy of the domain (a scripted patrol, say) for baselines: whether there is
  /// one, and its joint action in the current state. It may keep its own state, which reset()
  /// clears.
  virtual bool has_heuristic() const { return false; }
  /// The domain's hand-written policy's joint action (has_heuristic()).
  virtual void heuristic_action(std::span<int> /*joint_action*/) {
    throw std::logic_error("this environment has no heuristic policy");
  }

  /// Puts the episode in tabular state `state` with a fresh step count, so a learner's policy can
  /// be read off in every state and evaluated exactly against the model.
  virtual void set_tabular_state(int /*state*/) {
    throw std::logic_error("this environment has no tabular model");
  }
};

}  // namespace marl
