#pragma once

#include <filesystem>
#include <functional>
#include <memory>
#include <span>
#include <string>
#include <vector>

#include "core/environment.hpp"
#include "core/evaluation.hpp"
#include "marl/team_replay.hpp"
#include "nn/network.hpp"
#include "nn/optimizer.hpp"

namespace marl::team {

/// The actor of the factorized actor-critic as it executes (policy_gradient's `execution` key):
/// what its network reads of a team step, where each agent's softmax head lies in its output,
/// and which heads share a probability ratio. Decentralized (MAPPO): one network shared by the
/// agents, on each agent's own observation and id, a column and a ratio per agent. Centralized:
/// one network on the global state with a head per agent, a column and a ratio for the team.
class PolicyActor {
 public:
  virtual ~PolicyActor() = default;

  /// "decentralized" or "centralized".
  virtual std::string name() const = 0;
  /// Actor input columns per team step.
  virtual int columns() const = 0;
  /// Rows of an input column.
  virtual int input_size() const = 0;
  /// Whether each agent has a probability ratio of its own (else one for the team).
  virtual bool ratio_per_agent() const = 0;

  /// Writes team step k's input into columns [k * columns(), (k + 1) * columns()) of `in`, from
  /// `e` and its global state `state` (already read).
  virtual void encode(const Environment& e, nn::ConstRef<float> state, nn::Matrix<float>& in,
                      int k) = 0;
  /// The logits of the `steps` team steps of `in`, valid until the next forward.
  virtual nn::ConstRef<float> forward(const nn::Matrix<float>& in, int steps) = 0;
  /// The recurrent state of each input column (0: a feed-forward actor, no gru).
  virtual int state_size() const = 0;
  /// forward() of `steps` team steps laid out step-major over `sequences` team sequences (team
  /// step t * sequences + j is step t of sequence j), from the states `initial` (state_size() x
  /// sequences * columns(); null: zeros), each column marked in `resets` (one per column, or
  /// empty) starting again from zero: nn::Network::forward_sequences.
  virtual nn::ConstRef<float> forward_sequences(const nn::Matrix<float>& in, int steps,
                                                int sequences, const float* initial,
                                                std::span<const std::uint8_t> resets) = 0;
  /// The state after the last step of the latest forward (state_size() x its sequences' columns).
  virtual nn::ConstRef<float> final_state() const = 0;
  /// Agent i's head of team step k in logits (or their gradient) of forward()'s layout at `base`.
  virtual std::span<float> head(float* base, Eigen::Index rows, int k, int i) const = 0;
  /// Clears the gradients before a minibatch.
  virtual void zero_grad() = 0;
  /// The gradient dL/dlogits of the latest forward (of `steps` team steps), then one step of
  /// `optimizer`.
  virtual void learn(const nn::Matrix<float>& grad, int steps, nn::Optimizer<float>& optimizer) = 0;

  /// Each agent's most probable valid action (greedy evaluation); a recurrent actor's carries
  /// its state through the episode.
  virtual GreedyPolicy greedy_policy() = 0;
  /// `each(network, first)` for the actor's networks in a fixed order; `first` marks the one
  /// the optimizer trains.
  virtual void networks(const std::function<void(nn::Network<float>&, bool first)>& each) = 0;
  /// model.bin (and the optimizer's state) into and back from a run folder.
  virtual void save(const std::filesystem::path& dir, nn::Optimizer<float>* optimizer) = 0;
  virtual void load(const std::filesystem::path& dir) = 0;
  /// Its parameters' count and the number of its outputs.
  virtual long long num_params() const = 0;
  virtual int outputs() const = 0;
  /// For the report: the network and how the agents use it.
  virtual std::string describe() const = 0;
};

/// The actor of `decentralized` execution (else centralized) for agents with `actions` actions
/// each in `layout`, its hidden layers `network`, on a global state of shape `state`.
std::unique_ptr<PolicyActor> make_policy_actor(bool decentralized, const TeamLayout& layout,
                                               const std::vector<int>& actions,
                                               const nn::NetworkDef& network,
                                               const nn::Shape& state);

}  // namespace marl::team
