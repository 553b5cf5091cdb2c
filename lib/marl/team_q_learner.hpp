#pragma once

#include <memory>
#include <vector>

#include "core/registry.hpp"
#include "marl/agent_networks.hpp"
#include "marl/mixer.hpp"
#include "marl/team_replay.hpp"
#include "nn/loss.hpp"
#include "nn/optimizer.hpp"
#include "rl/convergence.hpp"
#include "rl/learner_parts.hpp"
#include "rl/replay.hpp"
#include "rl/sequence_replay.hpp"
#include "rl/step_learner.hpp"

namespace marl::team {

struct TeamQDef : rl::ReplayStepKeys {
  MixerSpec mixer;  ///< how the utilities are mixed (register_mixer sets it from the config)
  rl::TargetUpdater target;
  bool double_dqn = false;
  bool value_normalization = false;  ///< PopArt on the trained values (rl::ValueNormalizer)
  rl::EpsilonSchedule epsilon;
  nn::LossDef loss;
  bool share_parameters = true;  ///< one utility network with the agent id in its input
  /// Train on each agent's credit (Environment::credit) in place of its reward: the team's is
  /// then their sum, and iql's reward: own each agent's.
  bool credit = false;
  rl::ReferenceDef reference;
  /// A gru in `network`: the chunks trained (length 0: whole episodes up to the step limit).
  rl::SequenceDef sequence{0, 0};
  double td_lambda = 0;          ///< a gru in `network`: lambda-returns within each chunk
  rl::CollectionDef collection;  ///< one environment, or copies stepped together
  nn::NetworkDef network;        ///< the utility network (input: observation [+ agent id])
  nn::OptimizerDef optimizer;
  rl::ReplayDef replay;
};

/// Value-based team learners with decentralized execution: every agent keeps a utility
/// Q_i(o_i, a_i) over its own actions from its own observation, so the network has max_i |A_i|
/// outputs however many agents there are, and the greedy team policy is each agent's masked
/// argmax (an AgentNetworks as DecentralizedPolicy). Training is centralized: team transitions
/// from a TeamReplay, the team reward, and the global state where the mixer reads it; a Mixer
/// (mixer.hpp, one file each: iql, vdn, qmix) makes the values trained from the utilities.
/// Everything else is the dqn learner's parts: epsilon schedule (per agent, over valid actions),
/// TD target with double Q, target networks, uniform or prioritized replay.
class TeamQLearner final : public rl::StepLearner {
 public:
  TeamQLearner(const Environment& env, TeamQDef def);
  ~TeamQLearner() override;

  bool reads_state() const override { return mixer_->reads_state(); }
  bool reads_observations() const override { return true; }
  ReturnStats evaluate_saved(const std::filesystem::path& run_dir, Environment& env,
                             const RngStreams& rngs, int episodes) override;
  GreedyPolicy load_policy(const std::filesystem::path& run_dir, const RngStreams& rngs) override;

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
  std::unique_ptr<AgentNetworks> acting_;  ///< pipelined: the ones that choose
  std::unique_ptr<Mixer> mixer_, target_mixer_;
  /// The mixers' own networks, taken once (networks() is called on every step otherwise).
  std::vector<nn::Network<float>*> mixer_nets_, target_mixer_nets_;
  std::vector<std::unique_ptr<nn::Optimizer<float>>> optimizers_;  ///< agents' nets, then mixer's
  // Update scratch.
  nn::Matrix<float> s_, s_next_, q_chosen_, q_next_, y_, grad_, g_tot_;
  std::vector<float> value_weights_;  ///< a per-agent mixer's importance weights
  std::vector<int> best_;
  std::vector<double> td_;
  std::vector<double> discounts_;   ///< [k]: gamma^k, the bootstrap of a k-step transition
  rl::ValueNormalizer value_norm_;  ///< value_normalization
  std::vector<double> targets_;     ///< value_normalization: a batch's targets, rewards' units
  // Weighted QMIX's scratch: every agent's action taken and greedy one, Q*^ at the greedy ones.
  std::vector<int> taken_, greedy_joint_;
  nn::Matrix<float> central_at_greedy_, g_central_;

  /// Weighted QMIX: trains Q*^ on the targets y_ (one step of its gradient, added to its
  /// network's) and sets value_weights_ to each transition's weight in the loss of Q_tot
  /// (`q_tot`, mixed from the online utilities `q` of every action in s); returns Q*^'s loss.
  double train_central(CentralValue& central, const TeamReplay& replay,
                       std::span<const std::size_t> indices, std::span<const float> weights,
                       const nn::Matrix<float>& q, const nn::Matrix<float>& q_tot);

  // A Divergence at `step` if a parameter of an agent's or the mixer's network is not finite.
  void require_finite_parameters(long long step) const;
  /// `each(online, target, optimizer)` for every trained network: the agents', then the mixer's.
  template <class Each>
  void networks(Each&& each) {
    std::size_t o = 0;
    for (int k = 0; k < online_.num_networks(); ++k) {
      each(online_.net(k), target_.net(k), optimizers_[o++].get());
    }
    for (std::size_t k = 0; k < mixer_nets_.size(); ++k) {
      each(*mixer_nets_[k], *target_mixer_nets_[k], optimizers_[o++].get());
    }
  }
  /// Every agent's observation and mask and the global state of `e`.
  void read(const Environment& e, std::vector<float>& o, std::vector<std::uint8_t>& m,
            std::vector<float>& s) const;

  Loop loop() const override;
  void begin(RunContext& ctx) override;
  std::vector<CurveWriter::Column> curve_columns() const override { return rl::QCurve::columns(); }
  void observe(int copy) override;
  void choose(long long first, int counted, std::span<int> joints) override;
  void store(int copy, std::span<const int> joint, std::span<const double> rewards,
             StepStatus status) override;
  void refresh_acting() override;
  void learn(long long step) override;
  ReturnStats evaluate(RunContext& ctx) override;
  double exact_value(rl::ExactPolicyValue& exact, Environment& env) override;
  std::vector<double> curve_row(const rl::StepEvaluation& e) override;
  std::vector<CurveWriter::Column> training_columns() const override {
    return rl::q_training_columns();
  }
  void training_row(long long step, std::vector<double>& row) override;
  void state(StateArchive& a) override;
  void finish(RunContext& ctx) override;
  std::string describe() const override;

  struct Run;  ///< what a run keeps between its steps (from begin())
  std::unique_ptr<Run> run_;
};

/// The keys of every team Q-learner, whatever its mixer, bound to the TeamQDef a Def derives
/// from; the reference keys close the table (add_team_q_reference_keys), after the mixer's own.
template <class Def>
void add_team_q_keys(Fields<Def>& f) {
  rl::add_replay_step_keys(f, "team transitions per minibatch");
  rl::add_collection_keys(f, &TeamQDef::collection);
  rl::add_pipeline_key(f, &TeamQDef::collection);
  rl::add_target_keys(f, &TeamQDef::target);
  f.add("double_dqn", &TeamQDef::double_dqn,
        "double Q targets: the online utilities pick each agent's next action");
  f.add("value_normalization", &TeamQDef::value_normalization,
        "PopArt on the trained values (Q_tot, or iql's utilities): they learn the targets "
        "standardised by the running mean and sd of every target seen, and the mixer's output "
        "layers (and the utilities' where the values are their sum or themselves), online and "
        "target, are rescaled as those change so that the values stay (van Hasselt et al. "
        "2016); the curve's loss is then in standardised units, td_error_abs_mean and q_mean in "
        "the rewards'");
  rl::add_epsilon_keys(f, &TeamQDef::epsilon);
  rl::add_loss_keys(f, &TeamQDef::loss);
  f.add("share_parameters", &TeamQDef::share_parameters,
        "one utility network for all agents, with the one-hot agent id appended to the input");
  rl::add_credit_key(f, &TeamQDef::credit,
                     " (the team's reward is their sum, iql's reward: own each agent's)");
  rl::add_sequence_keys(
      f, &TeamQDef::sequence, &TeamQDef::td_lambda,
      {"a gru in network.layers or td_lambda > 0: ", "a gru in network.layers: ",
       "; above 0 a feed-forward network trains on chunks of episodes too (sequence_length)"});
}

/// PopArt's rescaling (Mixer::rescale_values) of a team learner's values, online (`online`
/// mixed by `mixer`) and target, by `r`: the feed-forward and the recurrent learners' one way.
void rescale_team_values(rl::ValueNormalizer::Rescale r, AgentNetworks& online, Mixer& mixer,
                         AgentNetworks& target, Mixer& target_mixer);

/// The team Q-learner of a read config section (the environment checked against it).
std::unique_ptr<Algorithm> build_team_q_learner(TeamQDef def, const Params& p,
                                                const AlgorithmContext& context);

/// Registers the team Q-learner of mixer M as the algorithm `name`: its keys are every team
/// learner's, then the mixer's own (M::Def, bound by M::add_keys), then the reference keys.
/// A mixer is one file: the class and this one line,
///   const bool registered = register_mixer<SumMixer>("vdn", "value decomposition ...");
template <class M>
bool register_mixer(const char* name, const char* summary) {
  struct Def : TeamQDef {
    typename M::Def keys;
  };
  static const Fields<Def> fields = [] {
    Fields<Def> f;
    add_team_q_keys(f);
    M::add_keys(f, &Def::keys);
    rl::add_reference_keys(f, &TeamQDef::reference);
    return f;
  }();
  const std::string algorithm = name;
  const auto make = [](const typename M::Def& keys) -> MixerFactory {
    return [keys](const TeamLayout& layout) { return std::make_unique<M>(keys, layout); };
  };
  add_mixer_spec({algorithm, make(typename M::Def{})});
  return AlgorithmRegistry::global().add(AlgorithmRegistry::component(
      algorithm, summary, fields,
      [algorithm, make](Def def, const Params& p, const AlgorithmContext& context) {
        def.mixer = {algorithm, make(def.keys)};
        return build_team_q_learner(std::move(def), p, context);
      }));
}

}  // namespace marl::team
