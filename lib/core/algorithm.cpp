#include "core/algorithm.hpp"

#include <cmath>
#include <cstring>
#include <fstream>
#include <iterator>
#include <limits>
#include <ostream>
#include <stdexcept>

#include "core/error.hpp"

namespace marl {

RunContext::RunContext(Environment& env, const RngStreams& rngs, EvaluationSettings evaluation,
                       std::filesystem::path run_dir, std::ostream* console,
                       ProgressSettings progress)
    : env_(env),
      rngs_(rngs),
      evaluation_(evaluation),
      run_dir_(std::move(run_dir)),
      console_(console),
      progress_(progress, console, progress.label) {}

const std::function<std::unique_ptr<Environment>()>& RunContext::environment_factory() const {
  if (!factory_) throw std::logic_error("RunContext: no environment factory was set");
  return factory_;
}

Environment& RunContext::evaluation_env() {
  if (!evaluation_env_) {
    if (!factory_) throw std::logic_error("this run cannot build an evaluation environment");
    evaluation_env_ = factory_();
  }
  return *evaluation_env_;
}

std::vector<Environment*> RunContext::evaluation_envs(Environment& first) {
  std::vector<Environment*> envs{&first};
  if (!factory_) return envs;
  while (parallel_envs_.size() + 1 < static_cast<std::size_t>(threads_)) {
    parallel_envs_.push_back(factory_());
  }
  for (std::size_t i = 0; i + 1 < static_cast<std::size_t>(threads_); ++i) {
    envs.push_back(parallel_envs_[i].get());
  }
  return envs;
}

void TimedCurve::open(const std::filesystem::path& dir, const std::string& name,
                      std::vector<CurveWriter::Column> columns, bool rate,
                      const CurvePosition* restored, long long restored_units) {
  std::vector<CurveWriter::Column> wall = {{"row", CurveWriter::ColumnKind::Int}, {"wall_time_s"}};
  if (rate) wall.push_back({columns.at(0).name + "s_per_second"});
  rate_ = rate;
  last_units_ = static_cast<double>(restored ? restored_units : 0);
  last_elapsed_ = 0;
  const std::filesystem::path values_path = dir / (name + ".csv");
  const std::filesystem::path wall_path = dir / (name + "_wall.csv");
  if (!restored) {
    values_ = CurveWriter(values_path, std::move(columns));
    wall_ = CurveWriter(wall_path, std::move(wall));
    return;
  }
  values_ = CurveWriter::resume(values_path, std::move(columns), restored->bytes);
  rows_ = restored->rows;
  std::error_code ec;
  std::filesystem::path wall_partial = wall_path;
  wall_partial += ".partial";
  const auto wall_size = std::filesystem::file_size(wall_partial, ec);
  if (!ec && wall_size >= restored->wall_bytes) {
    wall_ = CurveWriter::resume(wall_path, std::move(wall), restored->wall_bytes);
    return;
  }
  wall_ = CurveWriter(wall_path, std::move(wall));
  std::vector<double> lost(wall_.columns().size(), std::numeric_limits<double>::quiet_NaN());
  for (long long row = 0; row < rows_; ++row) {
    lost[0] = static_cast<double>(row);
    wall_.append(lost);
  }
  lost_ = rows_;
}

void TimedCurve::append(std::span<const double> row, double elapsed) {
  values_.append(row);
  const double index = static_cast<double>(rows_++);
  if (!rate_) {
    const double wall[] = {index, elapsed};
    wall_.append(wall);
    return;
  }
  const double units = row.empty() ? 0 : row[0];
  const double seconds = elapsed - last_elapsed_;
  const double wall[] = {
      index, elapsed,
      seconds > 0 ? (units - last_units_) / seconds : std::numeric_limits<double>::quiet_NaN()};
  wall_.append(wall);
  last_units_ = units;
  last_elapsed_ = elapsed;
}

void TimedCurve::finish() {
  values_.finish();
  wall_.finish();
}

double RunContext::elapsed() const {
  return std::chrono::duration<double>(std::chrono::steady_clock::now() - start_).count();
}

void RunContext::begin_curve(std::vector<CurveWriter::Column> columns) {
  curve_.open(run_dir_, "curves", std::move(columns), false, restored_ ? &restored_curve_ : nullptr,
              restored_ ? restored_->units : 0);
}

void RunContext::begin_training_log(std::vector<CurveWriter::Column> columns) {
  training_.open(run_dir_, "train", std::move(columns), true,
                 restored_ ? &restored_training_ : nullptr, restored_ ? restored_->units : 0);
}

void RunContext::log_training(std::span<const double> row) {
  training_.append(row, elapsed());
}

namespace {
constexpr char kCheckpointMagic[8] = {'M', 'A', 'R', 'L', 'C', 'K', 'P', 'T'};
// 2: the step learners' state in the order of their one state function (the loop's part, then
// the learner's); a version-1 checkpoint is passed over, and resume starts the run again.
// 3: the actor-critic's rollout so far and a pipelined run's pending round. 4: the replay
// memories' n-step counts and the n-step windows. 5: the step learners' reward scalers.
// 6: evaluations count terminated episodes; 7: the run's resolved config, checked on resume.
// 8: train.csv's position, the collector's episode lengths and the window's finished episodes.
constexpr std::uint32_t kCheckpointVersion = 8;
}  // namespace

void RunContext::set_restored(RestoredCheckpoint restored, CurvePosition curve,
                              CurvePosition training) {
  last_checkpoint_units_ = restored.units;
  restored_ = std::move(restored);
  restored_curve_ = curve;
  restored_training_ = training;
}

bool RunContext::checkpoint_due(long long units) const {
  if (checkpoints_.every > 0 && units - last_checkpoint_units_ >= checkpoints_.every) return true;
  return checkpoints_.seconds > 0 &&
         std::chrono::duration<double>(std::chrono::steady_clock::now() - last_checkpoint_)
                 .count() >= checkpoints_.seconds;
}

void RunContext::save_checkpoint(long long units, const std::function<void(StateWriter&)>& save) {
  // Counted first, then written into a buffer of that size: a replay memory of several gigabytes
  // is held once more, not up to three times while a growing buffer moves.
  StateWriter count = StateWriter::counting();
  save(count);
  StateWriter learner;
  learner.reserve(count.size());
  save(learner);
  // The header, the learner's state and the checksum go to the file piece by piece: a replay
  // memory of several gigabytes is held once, not copied into one buffer with the header.
  StateWriter head;
  for (char c : kCheckpointMagic) head.put(c);
  head.put(kCheckpointVersion);
  head.put(static_cast<std::int64_t>(units));
  for (const CurvePosition& at : {curve_.position(), training_.position()}) {
    head.put(at.bytes);
    head.put(at.wall_bytes);
    head.put(static_cast<std::int64_t>(at.rows));
  }
  head.put_text(config_);
  head.put(static_cast<std::uint64_t>(learner.bytes().size()));  // the learner state's length
  const std::uint64_t checksum = fnv1a64(learner.bytes(), fnv1a64(head.bytes()));
  const std::string_view tail(reinterpret_cast<const char*>(&checksum), sizeof checksum);
  // The new file complete under its own name first; then the old one steps aside. A kill between
  // the renames leaves checkpoint.new and checkpoint.prev.bin, both whole.
  const std::filesystem::path next = run_dir_ / "checkpoint.new";
  write_file_atomically(next, {head.bytes(), learner.bytes(), tail});
  std::error_code ec;
  if (std::filesystem::exists(run_dir_ / "checkpoint.bin", ec)) {
    std::filesystem::rename(run_dir_ / "checkpoint.bin", run_dir_ / "checkpoint.prev.bin", ec);
  }
  std::filesystem::rename(next, run_dir_ / "checkpoint.bin", ec);
  if (ec) throw std::runtime_error("cannot write checkpoint.bin: " + ec.message());
  last_checkpoint_units_ = units;
  last_checkpoint_ = std::chrono::steady_clock::now();
}

void RunContext::remove_checkpoints() const {
  std::error_code ec;
  for (const char* name :
       {"checkpoint.bin", "checkpoint.prev.bin", "checkpoint.new", "checkpoint.new.tmp"}) {
    std::filesystem::remove(run_dir_ / name, ec);
  }
}

std::optional<CheckpointFile> read_checkpoint(const std::filesystem::path& path, std::string* why) {
  auto refuse = [why](const char* reason) -> std::optional<CheckpointFile> {
    if (why) *why = reason;
    return std::nullopt;
  };
  std::error_code ec;
  if (!std::filesystem::exists(path, ec)) return refuse("");
  if (!std::filesystem::is_regular_file(path, ec)) return refuse("not a regular file");
  std::ifstream in(path, std::ios::binary);
  const std::string bytes((std::istreambuf_iterator<char>(in)), std::istreambuf_iterator<char>());
  if (bytes.size() < sizeof(std::uint64_t)) return refuse("truncated");
  const std::size_t end = bytes.size() - sizeof(std::uint64_t);
  std::uint64_t stored;
  std::memcpy(&stored, bytes.data() + end, sizeof stored);
  if (fnv1a64(std::string_view(bytes).substr(0, end)) != stored) {
    return refuse("corrupt: its checksum does not match (truncated or overwritten)");
  }
  try {
    StateReader r(std::string_view(bytes).substr(0, end), path.string());
    for (char c : kCheckpointMagic) {
      if (r.get<char>() != c) return refuse("not a marl-run checkpoint");
    }
    if (r.get<std::uint32_t>() != kCheckpointVersion) {
      return refuse("written by another version of marl-run (another checkpoint format)");
    }
    CheckpointFile file;
    file.restored.units = r.get<std::int64_t>();
    for (CurvePosition* at : {&file.curve, &file.training}) {
      at->bytes = r.get<std::uint64_t>();
      at->wall_bytes = r.get<std::uint64_t>();
      at->rows = r.get<std::int64_t>();
    }
    file.config = r.get_text();
    file.restored.learner = r.get_text();
    file.restored.file = path.string();
    if (!r.at_end()) return refuse("corrupt: bytes after its end");
    return file;
  } catch (const InputError&) {
    return refuse("corrupt: its header cannot be read");
  }
}

void RunContext::log(std::span<const double> row) {
  curve_.append(row, elapsed());
  if (row.empty()) return;
  last_at_ = row[0];
  for (std::size_t i = 0; i < row.size(); ++i) {
    if (std::isinf(row[i])) {
      throw Divergence(curve_.columns()[0].name, static_cast<long long>(row[0]),
                       "the curve's " + curve_.columns()[i].name, row[i]);
    }
  }
}

void RunContext::set_metric(const std::string& key, Value value) {
  if (const double* v = std::get_if<double>(&value); v && std::isinf(*v)) {
    const auto& columns = curve_.columns();
    throw Divergence(columns.empty() ? "unit" : columns[0].name, static_cast<long long>(last_at_),
                     "the result " + key, *v);
  }
  metrics_.set(key, std::move(value));
}

void RunContext::write_artifact(std::string_view name, std::string_view content) const {
  write_file_atomically(run_dir_ / std::string(name), content);
}

void RunContext::print(std::string_view text) const {
  progress_.finish();
  if (console_) *console_ << text << (text.ends_with('\n') ? "" : "\n") << std::flush;
}

void RunContext::finish() {
  curve_.finish();
  training_.finish();
}

}  // namespace marl

namespace marl {

std::vector<std::pair<std::string, Value>> evaluation_fields(const ReturnStats& stats) {
  std::vector<std::pair<std::string, Value>> fields = {
      {"return_mean", stats.return_mean},
      {"return_std", stats.return_std},
      {"discounted_return_mean", stats.discounted_return_mean},
      {"episodes", static_cast<std::int64_t>(stats.episodes)},
      // Where an episode can end before the step cap (a meeting, a goal, a crash): how often.
      {"terminated_fraction", stats.episodes > 0
                                  ? static_cast<double>(stats.terminated) / stats.episodes
                                  : std::numeric_limits<double>::quiet_NaN()}};
  // Each agent's own return, where there are several.
  const std::vector<double>& agents = stats.agent_return_means;
  for (std::size_t i = 0; agents.size() > 1 && i < agents.size(); ++i) {
    fields.emplace_back("return_mean_agent" + std::to_string(i), agents[i]);
  }
  // What the domain measures beside the return (Environment::episode_metric_names).
  for (std::size_t k = 0; k < stats.metric_names.size(); ++k) {
    fields.emplace_back(stats.metric_names[k], stats.metric_means[k]);
  }
  return fields;
}

void set_evaluation_metrics(RunContext& ctx, const ReturnStats& stats) {
  for (auto& [key, value] : evaluation_fields(stats)) ctx.set_metric("eval_" + key, value);
}

}  // namespace marl

namespace marl {

ReturnStats Algorithm::evaluate_saved(const std::filesystem::path& run_dir, Environment&,
                                      const RngStreams&, int) {
  throw InputError({run_dir.string(), 0, 0}, "",
                   "this run's algorithm saves no model; nothing to evaluate");
}

GreedyPolicy Algorithm::load_policy(const std::filesystem::path& run_dir, const RngStreams&) {
  throw InputError({run_dir.string(), 0, 0}, "",
                   "this run's algorithm saves no model of a policy over what its agents observe "
                   "(its policy is a table over the environment's states, or a rule); marl-run "
                   "eval evaluates it");
}

}  // namespace marl
