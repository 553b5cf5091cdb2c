#pragma once

#include <memory>
#include <utility>
#include <vector>

#include "marl/agent_networks.hpp"
#include "marl/policy_actor.hpp"
#include "marl/team_replay.hpp"
#include "nn/network.hpp"
#include "nn/optimizer.hpp"
#include "rl/convergence.hpp"
#include "rl/learner_parts.hpp"
#include "rl/step_learner.hpp"

namespace marl::team {

struct PolicyGradientDef : rl::StepKeys {
  PolicyGradientDef() { total_steps = 100000; }
  int rollout_steps = 128;     ///< rounds of the copies per update (n-step rollouts)
  double gae_lambda = 0.95;    ///< GAE(lambda); 1 is the Monte-Carlo return, 0 one-step TD
  double entropy_coef = 0.01;  ///< bonus on the sum of the heads' entropies
  /// The bonus after entropy_decay_steps, reached linearly from entropy_coef (-1: entropy_coef,
  /// a constant bonus).
  double entropy_coef_end = -1;
  long long entropy_decay_steps = 0;
  double clip = 0.2;    ///< PPO clipping; 0 is the plain advantage actor-critic
  int epochs = 4;       ///< passes over each rollout
  int minibatches = 4;  ///< per pass
  bool normalize_advantages = true;
  bool value_normalization = false;  ///< PopArt on the critic (rl::ValueNormalizer)

  /// The entropy bonus at environment step `step`.
  double entropy_coef_at(long long step) const {
    if (entropy_coef_end < 0 || entropy_decay_steps <= 0) return entropy_coef;
    const double f =
        std::min(1.0, static_cast<double>(step) / static_cast<double>(entropy_decay_steps));
    return entropy_coef + f * (entropy_coef_end - entropy_coef);
  }
  /// Centralized: one actor on the global state with a head per agent. Decentralized: the
  /// agents share an actor on their own observation plus agent id (MAPPO); the critic is on the
  /// global state either way.
  bool decentralized = true;
  bool credit = false;           ///< the team's reward is the sum of the agents' credits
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
/// is the joint policy's mode). With a gru in `network` the actor is recurrent: its state is
/// carried through each episode as it acts (one per copy and agent), the rollout keeps the state
/// before every step, and the update replays chunks of each copy's consecutive rounds from the
/// state at a chunk's first round; the critic is the same network without the gru.
class PolicyGradient final : public rl::StepLearner {
 public:
  PolicyGradient(const Environment& env, PolicyGradientDef def);
  ~PolicyGradient() override;

  bool reads_state() const override { return true; }
  bool reads_observations() const override { return def_.decentralized; }
  ReturnStats evaluate_saved(const std::filesystem::path& run_dir, Environment& env,
                             const RngStreams& rngs, int episodes) override;
  GreedyPolicy load_policy(const std::filesystem::path& run_dir, const RngStreams& rngs) override;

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
    /// A recurrent actor's state before each step, columns like `inputs` (no rows otherwise):
    /// where the update's sequences start.
    nn::Matrix<float> hidden;
  };
  /// A rollout of `steps` steps sized for this learner (zeros; all actions valid).
  Rollout make_rollout(int steps) const;
  /// The epochs of minibatch updates on a rollout whose advantages and returns are set; writes
  /// the means of the losses, the entropy and the clipped fraction. (run() calls it; public for
  /// the benchmarks.)
  void update(Rollout& r, Rng& rng, double& policy_loss, double& value_loss, double& entropy,
              double& clip_fraction);

 private:
  /// V(s) of the critic in `e`'s state.
  double value_of(const Environment& e);
  /// `each(network, optimizer)` for every trained network: the actor's, then the critic.
  template <class Each>
  void networks(Each&& each) {
    actor_->networks([&](nn::Network<float>& net, bool first) {
      each(net, first ? actor_optimizer_.get() : nullptr);
    });
    each(*critic_, critic_optimizer_.get());
  }

  Loop loop() const override;
  void begin(RunContext& ctx) override;
  std::vector<CurveWriter::Column> curve_columns() const override;
  void observe(int) override {}  // the actor reads each copy as it chooses
  void choose(long long first, int counted, std::span<int> joints) override;
  void store(int copy, std::span<const int> joint, std::span<const double> rewards,
             StepStatus status) override;
  void stored(int counted) override;
  void refresh_acting() override;
  void after_round(long long steps) override;
  ReturnStats evaluate(RunContext& ctx) override;
  double exact_value(rl::ExactPolicyValue& exact, Environment& env) override;
  std::vector<double> curve_row(const rl::StepEvaluation& e) override;
  std::vector<CurveWriter::Column> training_columns() const override;
  void training_row(long long step, std::vector<double>& row) override;
  void state(StateArchive& a) override;
  void finish(RunContext& ctx) override;
  std::string report_counts() const override;
  std::string describe() const override;

  struct Run;  ///< what a run keeps between its steps (from begin())
  std::unique_ptr<Run> run_;

  PolicyGradientDef def_;
  double entropy_coef_ = 0;  ///< the bonus of the update under way (entropy_coef_at)
  /// Sums since train.csv's last row: per update (a rollout's epochs) and per actor step.
  struct TrainingWindow {
    long long updates = 0, actor_norms = 0;
    double policy_loss = 0, value_loss = 0, entropy = 0, clip_fraction = 0, actor_norm = 0;
  } training_;
  /// The critic's PopArt statistics, and the acting critic's copy of them (pipelined).
  rl::ValueNormalizer value_norm_, acting_value_norm_;
  TeamLayout layout_;
  std::vector<int> actions_;
  std::unique_ptr<PolicyActor> actor_;  ///< the execution: decentralized or centralized
  std::unique_ptr<nn::Optimizer<float>> actor_optimizer_;
  std::unique_ptr<nn::Network<float>> critic_;
  std::unique_ptr<nn::Optimizer<float>> critic_optimizer_;
  std::vector<double> probs_;  ///< the update's scratch
  // Pipelined: the actor and critic that choose, the online ones' parameters at the latest
  // hand-over.
  std::unique_ptr<PolicyActor> acting_actor_;
  std::unique_ptr<nn::Network<float>> acting_critic_;
  /// (online, acting) for every network refresh_acting() copies.
  std::vector<std::pair<nn::Network<float>*, nn::Network<float>*>> acting_pairs_;
};

}  // namespace marl::team
