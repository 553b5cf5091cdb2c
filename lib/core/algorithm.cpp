#include "core/algorithm.hpp"

#include <stdexcept>

#include <ostream>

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

Environment& RunContext::evaluation_env() {
  if (!evaluation_env_) {
    if (!factory_) throw std::logic_error("this run cannot build an evaluation environment");
    evaluation_env_ = factory_();
  }
  return *evaluation_env_;
}

void RunContext::begin_curve(std::vector<CurveWriter::Column> columns) {
  curve_ = CurveWriter(run_dir_ / "curves.csv", std::move(columns));
  wall_ = CurveWriter(run_dir_ / "curves_wall.csv",
                      {{"row", CurveWriter::ColumnKind::Int}, {"wall_time_s"}});
}

void RunContext::log(std::span<const double> row) {
  curve_.append(row);
  const double elapsed =
      std::chrono::duration<double>(std::chrono::steady_clock::now() - start_).count();
  const double wall[] = {static_cast<double>(rows_++), elapsed};
  wall_.append(wall);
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
  wall_.finish();
}

}  // namespace marl

namespace marl {

void set_evaluation_metrics(RunContext& ctx, const ReturnStats& stats) {
  ctx.set_metric("eval_return_mean", stats.return_mean);
  ctx.set_metric("eval_return_std", stats.return_std);
  ctx.set_metric("eval_discounted_return_mean", stats.discounted_return_mean);
  ctx.set_metric("eval_episodes", static_cast<std::int64_t>(stats.episodes));
}

}  // namespace marl

namespace marl {

ReturnStats Algorithm::evaluate_saved(const std::filesystem::path& run_dir, Environment&,
                                      const RngStreams&, int) {
  throw InputError({run_dir.string(), 0, 0}, "",
                   "this run's algorithm saves no model; nothing to evaluate");
}

}  // namespace marl
