#pragma once

#include <algorithm>
#include <chrono>
#include <filesystem>
#include <functional>
#include <iosfwd>
#include <memory>
#include <optional>
#include <string>
#include <string_view>
#include <vector>

#include "core/checkpoint.hpp"
#include "core/environment.hpp"
#include "core/evaluation.hpp"
#include "core/progress.hpp"
#include "core/results.hpp"
#include "core/rng.hpp"
#include "core/schema.hpp"

namespace marl {

/// The `evaluation:` section: how often and how long the greedy policy is evaluated, and its video.
struct EvaluationSettings {
  int episodes = 100;  ///< greedy evaluation episodes per evaluation
  int every = 1;       ///< evaluate every this many of the algorithm's units (sweeps, steps, ...)
  bool video = false;  ///< after the run, replay the saved policy into evaluation.avi
  int video_episodes = 1;  ///< episodes in the video
  int frame_size = 480;    ///< pixels
  /// After the run, replay the saved policy and write what the environment's recorder records of
  /// it (EnvironmentHooks::trajectory_recorder) to evaluation.trajectory.jsonl.
  bool trajectory = false;
  double trajectory_rate = 10;  ///< Hz: samples per second of simulated time
  int trajectory_episodes = 1;  ///< episodes recorded
};

/// When a resumable learner writes its checkpoint (experiment.checkpoint_every and
/// checkpoint_seconds): after `every` of its units, or `seconds` of wall-clock time, whichever
/// comes first; 0 turns that trigger off. The learner takes it at its next point of rest (an
/// episode boundary), so a checkpoint never changes what the run computes.
struct CheckpointSettings {
  /// The default of experiment.checkpoint_seconds: a killed run loses five minutes at most.
  static constexpr double kDefaultSeconds = 300;
  long long every = 0;               ///< learner units (steps, iterations); 0: off
  double seconds = kDefaultSeconds;  ///< wall-clock seconds; 0: off
};

/// Where a curve file and its wall-clock file stood at a checkpoint.
struct CurvePosition {
  std::uint64_t bytes = 0;       ///< the curve's .partial length
  std::uint64_t wall_bytes = 0;  ///< its wall-clock file's
  long long rows = 0;            ///< rows written
};

/// A curve of results beside the wall-clock times of its rows: NAME.csv holds the rows, the same
/// bytes on every run of a seed, and NAME_wall.csv each row's index and time (and, with a rate,
/// the first column's units per second since the row before).
class TimedCurve {
 public:
  /// Opens `dir`/NAME.csv and its wall-clock file, or continues both from `restored` (a resume at
  /// `restored_units` of the first column). Wall-clock times are not results: when their file was
  /// lost or cut, the rows up to the checkpoint get NaN times and the run goes on.
  void open(const std::filesystem::path& dir, const std::string& name,
            std::vector<CurveWriter::Column> columns, bool rate, const CurvePosition* restored,
            long long restored_units);
  /// Whether open() was called and finish() not yet.
  bool is_open() const { return values_.is_open(); }
  /// Appends `row` and its time, `elapsed` seconds since the process began the run.
  void append(std::span<const double> row, double elapsed);
  /// The columns in order.
  const std::vector<CurveWriter::Column>& columns() const { return values_.columns(); }
  /// Where both files stand (for a checkpoint).
  CurvePosition position() const { return {values_.bytes_written(), wall_.bytes_written(), rows_}; }
  /// The rows whose wall-clock times were lost before a resume.
  long long wall_times_lost() const { return lost_; }
  /// Closes both files under their final names.
  void finish();

 private:
  CurveWriter values_, wall_;
  long long rows_ = 0, lost_ = 0;
  bool rate_ = false;
  double last_units_ = 0, last_elapsed_ = 0;  ///< where the rate counts from
};

/// A checkpoint read back for `marl-run resume`: where the learner was, and its state.
struct RestoredCheckpoint {
  long long units = 0;  ///< the learner's units done at the checkpoint
  std::string file;     ///< which checkpoint file it came from
  std::string learner;  ///< the learner's own bytes (StateWriter)
};

/// Everything an algorithm may touch while it runs. It never opens files itself: curves,
/// artifacts and metrics go through here into the run folder, and randomness comes from the
/// named streams.
class RunContext {
 public:
  /// A context over the run folder `run_dir`; `console` may be nullptr (a quiet run).
  RunContext(Environment& env, const RngStreams& rngs, EvaluationSettings evaluation,
             std::filesystem::path run_dir, std::ostream* console, ProgressSettings progress = {});

  /// The environment to train on.
  Environment& env() { return env_; }
  /// A second instance of the environment for evaluations during training, so that an
  /// evaluation never cuts the training episode short. Built on first use by the factory the
  /// runner provides (set_environment_factory); a logic error without one.
  Environment& evaluation_env();
  /// The environments of an evaluation on threads() threads: `first` (the instance the learner
  /// evaluates on) and threads() - 1 more built by the factory and kept for the next call; only
  /// `first` without a factory.
  std::vector<Environment*> evaluation_envs(Environment& first);
  /// How to build evaluation_env() (the runner sets it).
  void set_environment_factory(std::function<std::unique_ptr<Environment>()> factory) {
    factory_ = std::move(factory);
  }
  /// The factory of more instances of the training environment (a logic error without one).
  const std::function<std::unique_ptr<Environment>()>& environment_factory() const;
  /// The run's named random streams.
  const RngStreams& rngs() const { return rngs_; }
  /// The evaluation settings of the config.
  const EvaluationSettings& evaluation() const { return evaluation_; }

  /// The learning curve (curves.csv): declare the columns once, then append rows. The wall-clock
  /// time of each row goes to curves_wall.csv, so curves.csv stays identical between runs.
  void begin_curve(std::vector<CurveWriter::Column> columns);
  /// Appends one row, a value per declared column. A row with an infinity (a return or value
  /// that overflowed) is kept, and the run stops there as diverged (a Divergence in the unit of
  /// the first column). NaN stays what it is in a curve: no value this row.
  void log(std::span<const double> row);

  /// Environment steps between the rows of training statistics (experiment.train_log_every; 0:
  /// none), which the step learners write to train.csv.
  long long training_log_every() const { return training_log_every_; }
  /// Sets training_log_every() (the runner, from the config).
  void set_training_log_every(long long every) { training_log_every_ = every; }
  /// The training statistics (train.csv, its times and steps per second in train_wall.csv):
  /// declare the columns once, then append rows; like the curve, its bytes are the same on every
  /// run of a seed and continue exactly across a resume.
  void begin_training_log(std::vector<CurveWriter::Column> columns);
  /// Appends one row of training statistics (an infinite loss is written as it is; the curve's
  /// rows judge divergence).
  void log_training(std::span<const double> row);

  /// A further result file in the run folder (values.csv, policy.txt, a model).
  void write_artifact(std::string_view name, std::string_view content) const;
  /// A final metric for summary.json; an infinite one stops the run as diverged (at the last
  /// curve row), since a result of -inf is an overflow, not an answer.
  void set_metric(const std::string& key, Value value);
  /// A line for the person watching (nothing when running quietly).
  void print(std::string_view text) const;
  /// `done` of `total` units of work so far, and the latest evaluation return (NaN if none).
  void progress(long long done, long long total, double latest_eval) {
    progress_.update(done, total, latest_eval);
  }

  /// Called by the runner after Algorithm::run returns.
  void finish();

  /// How checkpoints are triggered (the runner sets it from the config).
  void set_checkpoints(CheckpointSettings settings) { checkpoints_ = settings; }
  /// The worker threads a learner may use (experiment.threads resolved: at least 1). Results
  /// never depend on it.
  int threads() const { return threads_; }
  /// The run's resolved config, written into every checkpoint so that resume can refuse a
  /// config edited since (the runner sets it).
  void set_config(std::string resolved_yaml) { config_ = std::move(resolved_yaml); }
  /// Sets threads() (the runner, from experiment.threads; at least 1).
  void set_threads(int threads) { threads_ = std::max(1, threads); }
  /// Makes this context resume from `restored`: begin_curve and begin_training_log continue
  /// their files where the checkpoint left them, and restored() gives the learner its state.
  void set_restored(RestoredCheckpoint restored, CurvePosition curve, CurvePosition training);
  /// The checkpoint to resume from, or nullptr for a fresh run.
  const RestoredCheckpoint* restored() const { return restored_ ? &*restored_ : nullptr; }
  /// Whether a checkpoint is due at `units` of the learner's work.
  bool checkpoint_due(long long units) const;
  /// Writes checkpoint.bin atomically: the curve so far (its length), `units`, and what `save`
  /// writes of the learner's state; the previous checkpoint is kept as checkpoint.prev.bin.
  /// `save` is called twice (to count the bytes, then to write them), so it must only read.
  void save_checkpoint(long long units, const std::function<void(StateWriter&)>& save);
  /// Removes the checkpoint files (the run completed).
  void remove_checkpoints() const;
  /// The curve rows whose wall-clock times were lost before a resume (their file gone or cut);
  /// they are NaN in curves_wall.csv.
  long long wall_times_lost() const { return curve_.wall_times_lost(); }
  /// The same of train.csv's rows (train_wall.csv).
  long long training_wall_times_lost() const { return training_.wall_times_lost(); }
  /// The metrics set so far.
  const JsonObject& metrics() const { return metrics_; }
  /// The run folder.
  const std::filesystem::path& run_dir() const { return run_dir_; }

 private:
  Environment& env_;
  std::function<std::unique_ptr<Environment>()> factory_;
  std::unique_ptr<Environment> evaluation_env_;
  std::vector<std::unique_ptr<Environment>> parallel_envs_;  ///< evaluation_envs() beyond the first
  const RngStreams& rngs_;
  EvaluationSettings evaluation_;
  std::filesystem::path run_dir_;
  std::ostream* console_;
  mutable Progress progress_;
  TimedCurve curve_, training_;
  long long training_log_every_ = 0;
  double last_at_ = 0;  ///< the first column of the curve's last row: where the run stands
  std::chrono::steady_clock::time_point start_ = std::chrono::steady_clock::now();
  JsonObject metrics_;
  CheckpointSettings checkpoints_;
  long long last_checkpoint_units_ = 0;
  std::chrono::steady_clock::time_point last_checkpoint_ = std::chrono::steady_clock::now();
  int threads_ = 1;
  std::string config_;
  std::optional<RestoredCheckpoint> restored_;
  CurvePosition restored_curve_, restored_training_;
  double elapsed() const;
};

/// A checkpoint file as read back: the learner's part and where the curve files stood.
struct CheckpointFile {
  RestoredCheckpoint restored;  ///< the learner's state and units
  CurvePosition curve;          ///< curves.csv and curves_wall.csv at the checkpoint
  CurvePosition training;       ///< train.csv and train_wall.csv (zero where there is none)
  std::string config;           ///< the run's config.resolved.yaml when it was written
};

/// The checkpoint in `path`, or nothing when the file is missing, truncated, corrupted (its
/// checksum) or of another format version; then `why` (if given) says which, empty when the file
/// does not exist.
std::optional<CheckpointFile> read_checkpoint(const std::filesystem::path& path,
                                              std::string* why = nullptr);

/// One greedy evaluation's statistics, named once for summary.json (with an eval_ prefix) and
/// eval.json (without): return_mean, return_std, discounted_return_mean, episodes,
/// terminated_fraction, and each agent's own return (return_mean_agent0, return_mean_agent1, ...)
/// where there are several.
std::vector<std::pair<std::string, Value>> evaluation_fields(const ReturnStats& stats);

/// The final greedy evaluation as summary metrics: evaluation_fields with the eval_ prefix.
void set_evaluation_metrics(RunContext& ctx, const ReturnStats& stats);

/// A planning or learning method. It owns its loop (a value-iteration sweep and a DQN step loop
/// differ) and reports through the RunContext.
class Algorithm {
 public:
  virtual ~Algorithm() = default;
  /// Plans or learns, logging through `ctx`.
  virtual void run(RunContext& ctx) = 0;
  /// Reloads the model that run() saved in `run_dir` and evaluates its greedy policy for
  /// `episodes` episodes from the "evaluation" stream (marl-run eval). Algorithms that save no
  /// model refuse with an InputError.
  /// Whether the algorithm learns from Environment::state() (a decorator that replaces the global
  /// state, such as pixels:, is refused for the others: its section would be silently ignored).
  virtual bool reads_state() const { return false; }
  /// Whether its unit (evaluation.every, checkpoint_every, the curve's first column) is the
  /// environment step (the step learners) rather than a sweep, trajectory or iteration.
  virtual bool counts_environment_steps() const { return false; }
  /// Whether the algorithm's agents act on Environment::observe() (a decorator that changes the
  /// observations, such as observation.history, is refused for the others).
  virtual bool reads_observations() const { return false; }
  /// Whether evaluate_saved works for this algorithm (checked before a run that needs it).
  virtual bool can_evaluate_saved() const { return false; }
  /// Whether run() writes checkpoints (RunContext::save_checkpoint) and resumes from
  /// RunContext::restored(), reproducing the uninterrupted run byte for byte.
  virtual bool resumable() const { return false; }
  /// See the comment above: the saved policy of `run_dir` evaluated on `env`.
  virtual ReturnStats evaluate_saved(const std::filesystem::path& run_dir, Environment& env,
                                     const RngStreams& rngs, int episodes);
  /// The greedy policy run() saved in `run_dir`, reloaded: what evaluate_saved plays, for code
  /// that steps the environment itself and shows the policy what the agents see through an
  /// ObservedEnvironment (marl_run.load_policy). It refers into this Algorithm, which must
  /// outlive it. The default refuses with an InputError: a planner's or a baseline's policy is
  /// its table or its rule, not a saved model.
  virtual GreedyPolicy load_policy(const std::filesystem::path& run_dir, const RngStreams& rngs);
};

}  // namespace marl
