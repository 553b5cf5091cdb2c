#pragma once

#include <functional>
#include <memory>
#include <span>
#include <string>
#include <vector>

#include "core/rng.hpp"
#include "marl/team_replay.hpp"
#include "nn/network.hpp"

namespace marl::team {

class CentralValue;

/// How the team Q-learner turns the agents' utilities Q_i(o_i, a_i) into the values it trains
/// (EPyMARL's mixers): each utility its own value (independent learners), their sum (VDN), a
/// monotonic state-conditioned mixing (QMIX), or anything else that is differentiable in the
/// utilities. One file per mixer, registered with register_mixer (team_q_learner.hpp);
/// docs/design.md, "Adding a mixer". The learner keeps an online and a target mixer of the same
/// kind: the target's forward() mixes the bootstrap utilities, the online one's the utilities of
/// the actions taken, and backward() carries the loss gradient back to them.
class Mixer {
 public:
  virtual ~Mixer() = default;

  /// Whether every agent trains a value of its own (independent learners: forward() returns one
  /// value per agent and transition) instead of one team value Q_tot per transition.
  virtual bool per_agent() const { return false; }
  /// Whether forward() reads the global state.
  virtual bool reads_state() const { return false; }
  /// Whether an agent's target takes its own reward instead of the team's (per_agent() only).
  virtual bool own_rewards() const { return false; }

  /// The trained values of the utilities `q` (agents x batch) in the global states `s`
  /// (state size x batch; empty unless reads_state()): 1 x batch, or 1 x (agents x batch) with
  /// agent i's at columns [i * batch, (i + 1) * batch) when per_agent(). Valid until the next call.
  virtual const nn::Matrix<float>& forward(const nn::Matrix<float>& q,
                                           const nn::Matrix<float>& s) = 0;
  /// dL/dq (agents x batch) of dL/d(values) `grad` (forward()'s shape) for the latest forward,
  /// adding the gradients of the mixer's own parameters.
  virtual const nn::Matrix<float>& backward(const nn::Matrix<float>& grad) = 0;

  /// The mixer's own networks, in a fixed order: trained by the learner's optimizer, copied to
  /// the target mixer, checkpointed and saved as mixer<k>.bin. None for a mixer without
  /// parameters.
  virtual std::vector<nn::Network<float>*> networks() { return {}; }
  /// Draws the networks' initial parameters (in networks() order unless the mixer says).
  virtual void initialize(Rng& rng) {
    for (nn::Network<float>* net : networks()) net->initialize(rng);
  }

  /// PopArt's "preserving outputs precisely" (rl::ValueNormalizer, value_normalization):
  /// changes the mixer's networks and, where its values are made of the utilities with no
  /// network between (each agent's own, their sum), the utility networks `utilities` (one per
  /// agent, or the one they share) so that every value forward() returns becomes
  /// scale * value + shift. With scale > 0 every agent's greedy action stays its own.
  virtual void rescale_values(float scale, float shift,
                              std::span<nn::Network<float>* const> utilities) = 0;

  /// Weighted QMIX's unrestricted joint-action value, when the mixer has one: the learner then
  /// bootstraps from it, trains it alongside, and weighs the mixed values' loss by it
  /// (central_value.hpp). Its network is the last of networks().
  virtual CentralValue* central() { return nullptr; }

  /// The parameters of the mixer's networks.
  long long num_params() {
    long long total = 0;
    for (nn::Network<float>* net : networks()) total += net->num_params();
    return total;
  }
};

/// A mixer's maker: the mixer for a team of `layout` (its agents, global state and actions),
/// with the keys of its config section already read.
using MixerFactory = std::function<std::unique_ptr<Mixer>(const TeamLayout& layout)>;

/// A registered mixer by its algorithm name (iql, vdn, qmix, ...): the name and its maker with
/// the defaults of its keys.
struct MixerSpec {
  std::string name;
  MixerFactory make;
};

/// The registered mixer `name` with its keys' defaults (for tests and benchmarks that build a
/// team learner without a config); std::invalid_argument naming the registered ones otherwise.
MixerSpec mixer_spec(const std::string& name);
/// Records `spec` for mixer_spec() (register_mixer does it).
bool add_mixer_spec(MixerSpec spec);

}  // namespace marl::team
