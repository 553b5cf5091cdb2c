#pragma once

#include <functional>
#include <memory>
#include <string>
#include <vector>

#include "nn/loss.hpp"
#include "nn/network.hpp"
#include "nn/optimizer.hpp"
#include "rl/convergence.hpp"
#include "rl/learner_parts.hpp"
#include "rl/q_network.hpp"
#include "rl/replay.hpp"
#include "rl/sequence_replay.hpp"
#include "rl/step_learner.hpp"

namespace marl::rl {

struct DqnDef : ReplayStepKeys {
  int epochs = 1;        ///< gradient passes over each sampled batch (report Figure 12)
  TargetUpdater target;  ///< hard copy every hard_every steps, or Polyak averaging per update
  bool double_dqn = false;
  bool value_normalization = false;  ///< PopArt on the Q-network (rl::ValueNormalizer)
  EpsilonSchedule epsilon;
  nn::LossDef loss;
  QInput input = QInput::State;  ///< what the network reads (QInput)
  /// Joint action spaces above this are refused: the output layer grows as prod_i |A_i|.
  double max_joint_actions = 4096;
  CollectionDef collection;  ///< one environment, or copies stepped together
  ReferenceDef reference;    ///< what steps_to_convergence judges (Auto resolved when built)
  /// td_lambda > 0: lambda-returns within chunks of episodes (Drqn's update without a gru).
  SequenceDef sequence{0, 0};
  double td_lambda = 0;
  nn::NetworkDef network;
  nn::OptimizerDef optimizer;
  ReplayDef replay;
};

/// Deep Q-learning (report sections 4.11-4.15): epsilon-greedy steps into a replay memory,
/// minibatch updates of the online network towards r + gamma max_a' Q_target(s', a') (double DQN:
/// Q_target(s', argmax_a' Q_online(s', a'))), target network by hard copies or Polyak averaging.
/// Multi-agent environments are learned centrally over the joint action (agent 0 fastest).
/// With value_normalization the networks learn PopArt-standardised values: the targets, in the
/// rewards' units, update the running mean and sd of every target seen, both networks' output
/// layers are rescaled so that their values in those units stay, and the loss is on the
/// standardised targets (the greedy action, an argmax, is unchanged by the standardisation).
class Dqn final : public StepLearner {
 public:
  Dqn(const Environment& env, DqnDef def);
  ~Dqn() override;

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
  void refresh_acting() override;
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

  /// One minibatch update after environment step `step`.
  void update(long long step);

  DqnDef def_;
  QNetwork online_;
  std::unique_ptr<QNetwork> acting_;  ///< pipelined: the one that chooses
  std::unique_ptr<nn::Network<float>> target_;
  std::unique_ptr<nn::Optimizer<float>> optimizer_;
  struct Run;  ///< what a run keeps between its steps (from begin())
  std::unique_ptr<Run> run_;
};

}  // namespace marl::rl
