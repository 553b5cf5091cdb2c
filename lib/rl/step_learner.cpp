#include "rl/step_learner.hpp"

#include <sstream>

namespace marl::rl {

void StepLearner::run(RunContext& ctx) {
  loop_ = loop();
  collector_ = std::make_unique<Collector>(ctx, loop_.collection, loop_.total_steps);
  begin(ctx);
  // The exact value of the greedy policy where the model allows; convergence is judged on it
  // (reference: optimum) or on the Monte-Carlo return (reference: value).
  exact_ = ExactPolicyValue::create(ctx.env(), loop_.gamma);
  judge_ = std::make_unique<ConvergenceJudge>(
      loop_.reference, exact_ ? exact_->optimal_value() : std::numeric_limits<double>::quiet_NaN());
  ctx.begin_curve(curve_columns());

  // Everything the rest of the run depends on; the copies' episodes are replayed from their
  // resets.
  const auto state_of_run = [&](StateArchive& a) {
    collector_->state(a);
    a.value(policy_value_);
    a.part(last_eval_);
    a.part(*judge_);
    state(a);
    a.finish("this run");
  };
  if (const RestoredCheckpoint* restored = ctx.restored()) {
    StateReader r(restored->learner, restored->file);
    StateArchive a(r);
    state_of_run(a);
  } else {
    collector_->start();
  }
  for (int k = 0; k < collector_->size(); ++k) observe(k);

  const long long total = loop_.total_steps;
  while (collector_->steps() < total) {
    const long long first = collector_->steps();
    const int counted = collector_->round(
        [&](int counting, std::span<int> joints) { choose(first, counting, joints); },
        [&](int k, std::span<const int> joint, std::span<const double> rewards, StepStatus status) {
          store(k, joint, rewards, status);
        },
        [&](int k) { observe(k); });
    for (long long step = first + 1; step <= first + counted; ++step) {
      learn(step);
      // The last step's evaluation waits for the end of its round: it is of the saved policy.
      if (step % ctx.evaluation().every == 0 && step != total) evaluate_at(ctx, step);
    }
    const long long steps = collector_->steps();
    const bool may_checkpoint = after_round(steps);
    if (steps == total) evaluate_at(ctx, steps);
    if (may_checkpoint && steps < total && ctx.checkpoint_due(steps)) {
      ctx.save_checkpoint(steps, [&](StateWriter& w) {
        StateArchive a(w);
        state_of_run(a);
      });
    }
  }

  finish(ctx);
  judge_->set_metrics(ctx);
  ctx.set_metric("steps", static_cast<std::int64_t>(total));
  ctx.set_metric("episodes", static_cast<std::int64_t>(collector_->episodes()));
  set_evaluation_metrics(ctx, last_eval_);
  // Each agent's own return, where there are several.
  const std::vector<double>& agents = last_eval_.agent_return_means;
  for (std::size_t i = 0; agents.size() > 1 && i < agents.size(); ++i) {
    ctx.set_metric("eval_return_mean_agent" + std::to_string(i), agents[i]);
  }
  if (exact_) ctx.set_metric("policy_value", policy_value_);
  report(ctx);
}

void StepLearner::evaluate_at(RunContext& ctx, long long step) {
  // Evaluations run on their own instance of the environment, so the training episodes go on
  // where they were.
  last_eval_ = evaluate(ctx);
  if (exact_) policy_value_ = exact_value(*exact_, ctx.evaluation_env());
  judge_->add(step, policy_value_, last_eval_.return_mean);
  const std::vector<double> row = curve_row(
      {step, collector_->episodes(), &last_eval_, collector_->last_return(), policy_value_});
  ctx.log(row);
  ctx.progress(step, loop_.total_steps, last_eval_.return_mean);
}

void StepLearner::report(RunContext& ctx) const {
  std::ostringstream out;
  out << loop_.name << ": " << loop_.total_steps << " steps, " << collector_->episodes()
      << " episodes" << report_counts() << "; greedy return " << last_eval_.return_mean << " +- "
      << last_eval_.return_std << " over " << last_eval_.episodes << " episodes";
  const std::string verdict = judge_->report();
  if (!verdict.empty() && exact_) out << "; policy value " << policy_value_;
  out << verdict << "\n" << describe();
  ctx.print(out.str());
}

std::vector<double> q_curve_row(const StepEvaluation& e, double epsilon, double beta,
                                UpdateStats& stats, int batch_size) {
  QCurve::Point point;
  point.step = e.step;
  point.episode = e.episodes;
  point.evaluation = *e.evaluation;
  point.train_return = e.train_return;
  point.epsilon = epsilon;
  point.beta = beta;
  point.policy_value = e.policy_value;
  const auto row = QCurve::row(point, stats, batch_size);
  stats.reset();
  return {row.begin(), row.end()};
}

void check_reference(const ReferenceDef& reference, const Environment& env, const Params& p) {
  if (reference.kind == ReferenceDef::Kind::Optimum && !ExactPolicyValue::available(env)) {
    p.fail("reference", ExactPolicyValue::kWhenUnavailable);
  }
}

}  // namespace marl::rl
