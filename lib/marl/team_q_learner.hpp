#pragma once

#include <memory>
#include <vector>

#include "core/algorithm.hpp"
#include "marl/agent_networks.hpp"
#include "marl/qmix_mixer.hpp"
#include "marl/team_replay.hpp"
#include "nn/loss.hpp"
#include "nn/optimizer.hpp"
#include "rl/convergence.hpp"
#include "rl/learner_parts.hpp"
#include "rl/replay.hpp"

namespace marl::team {

/// How the agents' utilities Q_i(o_i, a_i) make the value that is trained.
enum class Mixing {
  Independent,  ///< iql: each Q_i is its own DQN target (Tan 1993; Tampuu et al. 2017)
  Sum,          ///< vdn: Q_tot = sum_i Q_i (Sunehag et al. 2018)
  Monotonic,    ///< qmix: Q_tot = QMixer(Q_1..Q_n; s) (Rashid et al. 2018)
};

struct TeamQDef {
  Mixing mixing = Mixing::Sum;
  double gamma = 0.99;
  long long total_steps = 50000;
  long long learning_starts = 1000;
  int train_frequency = 1;
  int batch_size = 32;
  rl::TargetUpdater target;
  bool double_dqn = false;
  rl::EpsilonSchedule epsilon;
  nn::LossDef loss;
  bool share_parameters = true;  ///< one utility network with the agent id in its input
  bool own_reward = false;       ///< iql: each agent learns from its own reward, not the team's
  rl::ReferenceDef reference;
  rl::CollectionDef collection;  ///< one environment, or copies stepped together
  QMixer<float>::Def mixer;      ///< qmix only
  nn::NetworkDef network;        ///< the utility network (input: observation [+ agent id])
  nn::OptimizerDef optimizer;
  rl::ReplayDef replay;
};

/// Value-based team learners with decentralized execution: every agent keeps a utility
/// Q_i(o_i, a_i) over its own actions from its own observation, so the network has max_i |A_i|
/// outputs however many agents there are, and the greedy team policy is each agent's masked
/// argmax (an AgentNetworks as DecentralizedPolicy). Training is centralized: team transitions
/// from a TeamReplay, the team reward, and for qmix the global state. Everything else is the
/// dqn learner's parts: epsilon schedule (per agent, over valid actions), TD target with double
/// Q, target networks, uniform or prioritized replay.
class TeamQLearner final : public Algorithm {
 public:
  TeamQLearner(const Environment& env, TeamQDef def);

  void run(RunContext& ctx) override;
  bool reads_state() const override { return def_.mixing == Mixing::Monotonic; }
  bool reads_observations() const override { return true; }
  bool can_evaluate_saved() const override { return true; }
  bool resumable() const override { return true; }
  ReturnStats evaluate_saved(const std::filesystem::path& run_dir, Environment& env,
                             const RngStreams& rngs, int episodes) override;

  const AgentNetworks& agents() const { return online_; }
  long long num_params() const;

  /// One minibatch update from the transitions `indices` of `replay` with importance weights
  /// `weights`; returns the loss and adds the TD errors and Q values to `stats`. (run() calls it;
  /// public for the benchmarks.)
  double update(const TeamReplay& replay, std::span<const std::size_t> indices,
                std::span<const float> weights, rl::UpdateStats& stats);
  /// The TD errors of the latest update, one per sampled transition.
  const std::vector<double>& td_errors() const { return td_; }

 private:
  TeamQDef def_;
  TeamLayout layout_;
  std::vector<int> actions_;
  AgentNetworks online_, target_;
  std::unique_ptr<QMixer<float>> mixer_, target_mixer_;
  std::vector<std::unique_ptr<nn::Optimizer<float>>> optimizers_;  ///< agents' nets, then mixer's
  // Update scratch.
  nn::Matrix<float> x_, x_next_, s_, s_next_, q_chosen_, q_next_, y_, grad_, g_tot_;
  std::vector<int> best_;
  std::vector<double> td_;

  // A Divergence at `step` if a parameter of an agent's or the mixer's network is not finite.
  void require_finite_parameters(long long step) const;
};

}  // namespace marl::team
