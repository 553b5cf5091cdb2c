#pragma once

#include <memory>
#include <vector>

#include "core/algorithm.hpp"
#include "marl/agent_networks.hpp"
#include "marl/team_replay.hpp"
#include "nn/network.hpp"
#include "nn/optimizer.hpp"
#include "rl/convergence.hpp"
#include "rl/learner_parts.hpp"

namespace marl::team {

struct PolicyGradientDef {
  double gamma = 0.99;
  long long total_steps = 100000;
  int rollout_steps = 128;     ///< rounds of the copies per update (n-step rollouts)
  double gae_lambda = 0.95;    ///< GAE(lambda); 1 is the Monte-Carlo return, 0 one-step TD
  double entropy_coef = 0.01;  ///< bonus on the sum of the heads' entropies
  double clip = 0.2;           ///< PPO clipping; 0 is the plain advantage actor-critic
  int epochs = 4;              ///< passes over each rollout
  int minibatches = 4;         ///< per pass
  bool normalize_advantages = true;
  /// Centralized: one actor on the global state with a head per agent. Decentralized: the
  /// agents share an actor on their own observation plus agent id (MAPPO); the critic is on the
  /// global state either way.
  bool decentralized = true;
  rl::CollectionDef collection;  ///< a rollout holds rollout_steps steps of every copy
  rl::ReferenceDef reference;
  nn::NetworkDef network;  ///< the hidden layers of the actor and of the critic
  nn::OptimizerDef optimizer;
};

/// Advantage actor-critic with a factorized policy (report section 7, Figure 18): one network,
/// n softmax heads of |A_i| logits, joint policy = product of the heads, so the output grows as
/// sum_i |A_i|; a learned value baseline V(s) on the global state; GAE(lambda) advantages over
/// n-step rollouts (truncation bootstraps from V of the cut state); entropy bonus; optional PPO
/// clipping over several epochs of minibatches. Evaluation is greedy (each head's mode, which
/// is the joint policy's mode).
class PolicyGradient final : public Algorithm {
 public:
  PolicyGradient(const Environment& env, PolicyGradientDef def);

  void run(RunContext& ctx) override;
  bool reads_state() const override { return true; }
  bool reads_observations() const override { return def_.decentralized; }
  bool can_evaluate_saved() const override { return true; }
  bool resumable() const override { return true; }
  ReturnStats evaluate_saved(const std::filesystem::path& run_dir, Environment& env,
                             const RngStreams& rngs, int episodes) override;

  long long num_params() const;
  int actor_outputs() const;

  /// One rollout: what acting recorded, and the advantages computed from it.
  struct Rollout {
    int steps = 0;                    ///< T
    int columns_per_step = 1;         ///< actor columns per step: n decentralized, 1 centralized
    nn::Matrix<float> inputs;         ///< actor inputs, column t * columns_per_step + i
    nn::Matrix<float> states;         ///< critic inputs, column t
    std::vector<int> actions;         ///< [t * n + i]
    std::vector<std::uint8_t> masks;  ///< [(t * n + i) * max_actions + a]
    std::vector<double> logp_old;     ///< per ratio group: [t * n + i] or [t]
    std::vector<double> rewards, values, cut_values, advantages, returns;
    std::vector<std::uint8_t> terminated, done;
  };
  /// A rollout of `steps` steps sized for this learner (zeros; all actions valid).
  Rollout make_rollout(int steps) const;
  /// The epochs of minibatch updates on a rollout whose advantages and returns are set; writes
  /// the means of the losses, the entropy and the clipped fraction. (run() calls it; public for
  /// the benchmarks.)
  void update(Rollout& r, Rng& rng, double& policy_loss, double& value_loss, double& entropy,
              double& clip_fraction);

 private:
  JointPolicy greedy_policy();

  PolicyGradientDef def_;
  TeamLayout layout_;
  std::vector<int> actions_;
  std::vector<int> offsets_;                   ///< centralized: each head's first logit
  std::unique_ptr<AgentNetworks> agents_;      ///< decentralized actor
  std::unique_ptr<nn::Network<float>> actor_;  ///< centralized actor
  std::unique_ptr<nn::Network<float>> critic_;
  std::vector<std::unique_ptr<nn::Optimizer<float>>> actor_optimizer_;  ///< one, as save() takes
  std::unique_ptr<nn::Optimizer<float>> critic_optimizer_;
  nn::Matrix<float> single_;
  std::vector<float> obs_scratch_;
  std::vector<std::uint8_t> mask_scratch_;
  std::vector<double> probs_;
};

}  // namespace marl::team
