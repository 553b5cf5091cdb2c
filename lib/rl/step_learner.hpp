#pragma once

#include <algorithm>

#include <limits>
#include <memory>
#include <span>
#include <string>
#include <vector>

#include "core/algorithm.hpp"
#include "core/checkpoint.hpp"
#include "core/evaluation.hpp"
#include "core/fields.hpp"
#include "rl/collector.hpp"
#include "rl/convergence.hpp"
#include "rl/exact_policy_value.hpp"
#include "rl/learner_parts.hpp"
#include "rl/replay.hpp"

namespace marl::rl {

/// The keys every learner stepped by StepLearner has: the discount and the run's length.
struct StepKeys {
  double gamma = 0.99;
  long long total_steps = 50000;
  bool reward_scaling = false;  ///< rewards over the running sd of the return (RewardScaler)
};

/// The keys of the learners that update from a replay memory as they step.
struct ReplayStepKeys : StepKeys {
  long long learning_starts = 1000;
  int train_frequency = 1;  ///< environment steps per update
  int batch_size = 32;
  int n_step = 1;  ///< rewards per stored transition (rl/n_step.hpp)
  /// The minibatch steps a run makes: one every train_frequency steps after learning_starts.
  long long training_steps() const {
    return std::max(0LL, total_steps - learning_starts) / train_frequency;
  }
};

/// gamma and total_steps, bound to the StepKeys a Def derives from.
template <class Def>
void add_step_keys(Fields<Def>& f) {
  f.add("gamma", &StepKeys::gamma, "discount factor").in_range(0, 1);
  f.add("total_steps", &StepKeys::total_steps, "environment steps to train").in_range(1, 1e10);
  add_reward_scaling_key(f, &StepKeys::reward_scaling);
}

/// The step keys and learning_starts, train_frequency and batch_size, bound to the
/// ReplayStepKeys a Def derives from.
template <class Def>
void add_replay_step_keys(Fields<Def>& f, const char* batch_doc) {
  add_step_keys(f);
  f.add("learning_starts", &ReplayStepKeys::learning_starts, "steps before the first update")
      .in_range(0, 1e10);
  f.add("train_frequency", &ReplayStepKeys::train_frequency, "environment steps per update")
      .in_range(1, 1e6);
  f.add("batch_size", &ReplayStepKeys::batch_size, batch_doc).in_range(1, 1e5);
  f.add("n_step", &ReplayStepKeys::n_step,
        "rewards summed before the bootstrap (multi-step returns of the behaviour policy, "
        "uncorrected; the bootstrap discounted by gamma^n_step); 1: one-step targets")
      .in_range(1, kMaxSteps);
}

/// What one curve row of a step learner reports besides the learner's own statistics.
struct StepEvaluation {
  long long step = 0;             ///< environment steps so far
  long long episodes = 0;         ///< training episodes finished
  const ReturnStats* evaluation;  ///< the greedy policy's evaluation
  double train_return;            ///< the last training episode's team return (NaN before one)
  double policy_value;            ///< the exact value of the greedy policy (NaN where unknown)
};

/// The QCurve row (the value learners' curve) of evaluation `e`, with the exploration `epsilon`,
/// the replay's importance exponent `beta` (NaN for uniform replay) and the update statistics
/// since the last row, which then start afresh.
std::vector<double> q_curve_row(const StepEvaluation& e, double epsilon, double beta,
                                UpdateStats& stats, int batch_size);

/// train.csv's columns of a Q-learner: UpdateStats' (updates, loss, td_error_abs_mean, q_mean,
/// grad_norm), then learning_rate and epsilon.
std::vector<CurveWriter::Column> q_training_columns();
/// Their values: `stats`' training window (which then starts afresh), the learning rate of the
/// optimizer's last step and the exploration now.
void q_training_row(UpdateStats& stats, int batch_size, double learning_rate, double epsilon,
                    std::vector<double>& row);

/// Refuses `reference: optimum` (InputError on the reference key) where `env` has no exact model.
void check_reference(const ReferenceDef& reference, const Environment& env, const Params& p);

/// The skeleton of the learners that collect transitions step by step through a Collector
/// (dqn, iql, vdn, qmix, policy_gradient). Its run() owns the loop: collection rounds, the
/// learning cadence, evaluations with their curve rows and the convergence judge, the checkpoint
/// trigger, the training statistics (train.csv every experiment.train_log_every steps), the
/// final metrics and the report. A learner supplies what is its own: how it acts, what it keeps
/// of a transition, how and when it learns, its curve and statistics columns, its state and its
/// saved files. docs/design.md, "One loop for the step learners".
///
/// A round steps every copy once; then each of its counted environment steps gets its turn to
/// learn() in order, as if they had come one after another, each followed by an evaluation when
/// one is due (every evaluation.every steps); after_round() then ends the round (an update at the
/// end of a rollout), the last step's evaluation follows it, and a checkpoint is written when one
/// is due.
///
/// Pipelined (`algorithm.pipeline`), round k + 1 is collected while round k is learned from, on
/// two threads where experiment.threads allows: round k + 1 acts on the acting copy of the
/// networks, which took the online parameters when round k was handed over (a policy one round
/// old), and its transitions are stored once round k's learning is done. The result is the same
/// bytes on one thread and on several; a checkpoint holds the round still to learn from.
class StepLearner : public Algorithm {
 public:
  void run(RunContext& ctx) final;
  bool can_evaluate_saved() const override { return true; }
  bool resumable() const override { return true; }
  bool counts_environment_steps() const override { return true; }

 protected:
  /// The loop's settings: the learner's name in the report ("dqn"), discount and length, how it
  /// collects and what its convergence is judged against.
  struct Loop {
    std::string name;
    double gamma = 0.99;
    long long total_steps = 0;
    CollectionDef collection;  ///< with `pipeline`
    ReferenceDef reference;
    bool reward_scaling = false;  ///< StepKeys::reward_scaling
  };
  virtual Loop loop() const = 0;

  /// Set-up before the first round (or before restoring a checkpoint): networks initialised from
  /// the run's streams, buffers sized for the copies (collector() is ready).
  virtual void begin(RunContext& ctx) = 0;
  /// The curve's columns.
  virtual std::vector<CurveWriter::Column> curve_columns() const = 0;

  /// Copy `copy` stands at the start of an episode (or of the run, or of a restored run): what
  /// the learner reads of it before choosing.
  virtual void observe(int copy) = 0;
  /// Every copy's joint action for the round whose first counted step is `first` + 1 (copy k at
  /// joints[k * agents, (k + 1) * agents)); only the first `counted` copies' steps count.
  virtual void choose(long long first, int counted, std::span<int> joints) = 0;
  /// Counted copy `copy`'s transition, the copy still where the step left it.
  virtual void store(int copy, std::span<const int> joint, std::span<const double> rewards,
                     StepStatus status) = 0;
  /// After the round's `counted` transitions are stored and its finished copies reset.
  virtual void stored(int counted) { (void)counted; }
  /// Pipelined: the acting copy takes the online parameters (at the start, after a restore and
  /// after each round's hand-over). choose() acts on the acting copy; learn(), after_round() and
  /// evaluate() may run meanwhile and touch only the online side.
  virtual void refresh_acting() {}
  /// What follows environment step `step` (an update when one is due, a target's tick).
  virtual void learn(long long step) { (void)step; }
  /// The end of a round after `steps` steps (a rollout learner's update).
  virtual void after_round(long long steps) { (void)steps; }

  /// train.csv's columns of the learner's own statistics, after the loop's (step, episodes,
  /// episode_return_mean, episode_length_mean).
  virtual std::vector<CurveWriter::Column> training_columns() const = 0;
  /// Appends the learner's statistics at environment step `step` in those columns: its means
  /// since the row before (which then start afresh) and its schedules now.
  virtual void training_row(long long step, std::vector<double>& row) = 0;

  /// The greedy policy's evaluation on the run's evaluation instance.
  virtual ReturnStats evaluate(RunContext& ctx) = 0;
  /// The exact value of the greedy policy where the model allows.
  virtual double exact_value(ExactPolicyValue& exact, Environment& env) = 0;
  /// The curve row of evaluation `e` (the learner's statistics since the last row, which it then
  /// starts afresh).
  virtual std::vector<double> curve_row(const StepEvaluation& e) = 0;

  /// The learner's part of a checkpoint, both ways (StateArchive), after the loop's own part.
  virtual void state(StateArchive& a) = 0;
  /// After the last evaluation: the model files and the learner's own metrics.
  virtual void finish(RunContext& ctx) = 0;
  /// What the report adds to its counts (", 12 updates"), and its last line (the network).
  virtual std::string report_counts() const { return {}; }
  virtual std::string describe() const = 0;

  /// The run's collector (from begin() on, during run()).
  Collector& collector() { return *collector_; }
  const Collector& collector() const { return *collector_; }
  /// Whether the run is pipelined (from begin() on).
  bool pipelined() const { return loop_.collection.pipeline; }
  /// Counts the team reward a learner trains on of copy `copy`'s step (store() calls it with
  /// what it keeps, credit included), for the reward scale (StepKeys::reward_scaling).
  void count_reward(int copy, double team_reward, StepStatus status) {
    reward_scaler_.observe(copy, team_reward, status.terminated || status.truncated);
  }
  /// The factor the rewards trained on take now (1 without reward_scaling): a rollout learner
  /// applies it to the rollout before its update, a replay learner to each sampled reward.
  double reward_scale() const { return reward_scaler_.scale(); }

 private:
  /// The learning of the round of `counted` steps after step `first`, its evaluations included.
  void learn_round(RunContext& ctx, long long first, int counted);
  void evaluate_at(RunContext& ctx, long long step);
  /// train.csv's row at `step`: the training episodes that ended since the row before, then the
  /// learner's statistics.
  void log_training_at(RunContext& ctx, long long step);
  void report(RunContext& ctx) const;

  std::unique_ptr<Collector> collector_;
  std::unique_ptr<ExactPolicyValue> exact_;
  std::unique_ptr<ConvergenceJudge> judge_;
  Loop loop_;
  RewardScaler reward_scaler_;
  /// Pipelined: the round collected and stored but not yet learned from.
  long long pending_first_ = 0;
  int pending_counted_ = 0;
  ReturnStats last_eval_;
  std::size_t episode_metrics_ = 0;  ///< the environment's eval_ columns after the learner's
  long long training_every_ = 0;     ///< experiment.train_log_every (0: no train.csv)
  long long training_episodes_ = 0;  ///< training episodes counted into train.csv's rows
  std::vector<double> training_row_;
  double policy_value_ = std::numeric_limits<double>::quiet_NaN();
};

}  // namespace marl::rl
