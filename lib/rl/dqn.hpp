#pragma once

#include <functional>
#include <memory>
#include <string>
#include <vector>

#include "core/algorithm.hpp"
#include "nn/loss.hpp"
#include "nn/network.hpp"
#include "nn/optimizer.hpp"
#include "rl/convergence.hpp"
#include "rl/learner_parts.hpp"
#include "rl/q_network.hpp"
#include "rl/replay.hpp"

namespace marl::rl {

struct DqnDef {
  double gamma = 0.99;
  long long total_steps = 50000;
  long long learning_starts = 1000;
  int train_frequency = 1;  ///< environment steps per update
  int batch_size = 32;
  int epochs = 1;        ///< gradient passes over each sampled batch (report Figure 12)
  TargetUpdater target;  ///< hard copy every hard_every steps, or Polyak averaging per update
  bool double_dqn = false;
  EpsilonSchedule epsilon;
  nn::LossDef loss;
  bool one_hot_input = false;  ///< one-hot of the tabular state instead of the global state
  /// Joint action spaces above this are refused: the output layer grows as prod_i |A_i|.
  double max_joint_actions = 4096;
  CollectionDef collection;  ///< one environment, or copies stepped together
  ReferenceDef reference;    ///< what steps_to_convergence judges (Auto resolved when built)
  nn::NetworkDef network;
  nn::OptimizerDef optimizer;
  ReplayDef replay;
};

/// Deep Q-learning (report sections 4.11-4.15): epsilon-greedy steps into a replay memory,
/// minibatch updates of the online network towards r + gamma max_a' Q_target(s', a') (double DQN:
/// Q_target(s', argmax_a' Q_online(s', a'))), target network by hard copies or Polyak averaging.
/// Multi-agent environments are learned centrally over the joint action (agent 0 fastest).
class Dqn final : public Algorithm {
 public:
  Dqn(const Environment& env, DqnDef def);

  void run(RunContext& ctx) override;
  bool reads_state() const override { return !def_.one_hot_input; }
  bool can_evaluate_saved() const override { return true; }
  bool resumable() const override { return true; }
  ReturnStats evaluate_saved(const std::filesystem::path& run_dir, Environment& env,
                             const RngStreams& rngs, int episodes) override;

  int joint_actions() const { return online_.joint_actions(); }
  int input_size() const { return online_.input_size(); }
  const nn::Network<float>& network() const { return online_.net(); }

 private:
  DqnDef def_;
  QNetwork online_;
  std::unique_ptr<nn::Network<float>> target_;
  std::unique_ptr<nn::Optimizer<float>> optimizer_;
};

}  // namespace marl::rl
