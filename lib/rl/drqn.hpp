#pragma once

#include <memory>
#include <string>
#include <vector>

#include "nn/loss.hpp"
#include "nn/network.hpp"
#include "nn/optimizer.hpp"
#include "rl/learner_parts.hpp"
#include "rl/q_network.hpp"
#include "rl/replay.hpp"
#include "rl/sequence_replay.hpp"
#include "rl/step_learner.hpp"

namespace marl::rl {

struct DqnDef;

struct DrqnDef : ReplayStepKeys {
  TargetUpdater target;
  bool double_dqn = false;
  EpsilonSchedule epsilon;
  nn::LossDef loss;
  QInput input = QInput::Observations;
  double max_joint_actions = 4096;
  SequenceDef sequence{0, 0};  ///< length 0: whole episodes (the environment's step limit)
  double td_lambda = 0;        ///< > 0: lambda-returns within each chunk (SequenceTargets)
  CollectionDef collection;
  ReferenceDef reference;
  nn::NetworkDef network;  ///< with one gru layer (or none: dqn's lambda-returns)
  nn::OptimizerDef optimizer;
  ReplayDef replay;           ///< its capacity in steps; sampling is uniform
  std::string name = "drqn";  ///< what the run calls it (dqn where dqn's td_lambda made it)
};

/// Deep recurrent Q-learning (Hausknecht and Stone 2015; the training of R2D2, Kapturowski et
/// al. 2019, without its distributed parts): DQN whose network holds a gru, so the greedy
/// action depends on the whole episode so far rather than on the current input alone. Acting
/// carries each copy's recurrent state from step to step and starts it at zero with every
/// episode, in training and in evaluation. Updates replay chunks of episodes (SequenceDef) with
/// backpropagation through time; the TD target of each step is its n-step return within the
/// chunk (shorter where the chunk ends first) bootstrapped from the target network's Q of the
/// state after it, carried along the same chunk, or its lambda-return (td_lambda). The policy
/// depends on the history, so it has no exact value per state: `reference: optimum` is refused.
/// Without a gru it is dqn with lambda-returns (dqn's td_lambda, build_dqn_on_chunks): the same
/// chunks and targets, the greedy policy a function of the state, judged exactly where it can be.
class Drqn final : public StepLearner {
 public:
  Drqn(const Environment& env, DrqnDef def);
  ~Drqn() override;

  bool reads_state() const override { return def_.input == QInput::State; }
  bool reads_observations() const override { return def_.input == QInput::Observations; }
  ReturnStats evaluate_saved(const std::filesystem::path& run_dir, Environment& env,
                             const RngStreams& rngs, int episodes) override;
  GreedyPolicy load_policy(const std::filesystem::path& run_dir, const RngStreams& rngs) override;

  int joint_actions() const { return online_.joint_actions(); }
  int input_size() const { return online_.input_size(); }
  const nn::Network<float>& network() const { return online_.net(); }

 private:
  Loop loop() const override;
  void begin(RunContext& ctx) override;
  std::vector<CurveWriter::Column> curve_columns() const override { return QCurve::columns(); }
  void observe(int copy) override;
  void choose(long long first, int counted, std::span<int> joints) override;
  void store(int copy, std::span<const int> joint, std::span<const double> rewards,
             StepStatus status) override;
  void learn(long long step) override;
  ReturnStats evaluate(RunContext& ctx) override;
  double exact_value(ExactPolicyValue& exact, Environment& env) override;
  std::vector<double> curve_row(const StepEvaluation& e) override;
  std::vector<CurveWriter::Column> training_columns() const override {
    return q_training_columns();
  }
  void training_row(long long step, std::vector<double>& row) override;
  void state(StateArchive& a) override;
  void finish(RunContext& ctx) override;
  std::string describe() const override;

  void update(long long step);

  DrqnDef def_;
  QNetwork online_;
  std::unique_ptr<nn::Network<float>> target_;
  std::unique_ptr<nn::Optimizer<float>> optimizer_;
  struct Run;
  std::unique_ptr<Run> run_;
};

/// dqn with td_lambda > 0: Drqn's chunks of episodes and lambda-returns with dqn's feed-forward
/// network and keys (`def`, read by dqn's table; `p` its section).
std::unique_ptr<Algorithm> build_dqn_on_chunks(const DqnDef& def, const Params& p,
                                               const AlgorithmContext& context);

}  // namespace marl::rl
