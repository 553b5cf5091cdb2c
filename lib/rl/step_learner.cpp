#include "rl/step_learner.hpp"

#include <limits>
#include <sstream>

#include "core/overlap.hpp"

namespace marl::rl {

void StepLearner::run(RunContext& ctx) {
  loop_ = loop();
  collector_ = std::make_unique<Collector>(ctx, loop_.collection, loop_.total_steps);
  reward_scaler_ = RewardScaler(loop_.reward_scaling, loop_.gamma, collector_->size());
  begin(ctx);
  // The exact value of the greedy policy where the model allows; convergence is judged on it
  // (reference: optimum) or on the Monte-Carlo return (reference: value). `reference: none` asks
  // for no exact solution at all: solving it can take longer than the run (39 s for PST with
  // three UAVs), so policy_value and optimal_value are then left out.
  if (loop_.reference.kind != ReferenceDef::Kind::None) {
    exact_ = ExactPolicyValue::create(ctx.env(), loop_.gamma);
  }
  judge_ = std::make_unique<ConvergenceJudge>(
      loop_.reference, exact_ ? exact_->optimal_value() : std::numeric_limits<double>::quiet_NaN());
  std::vector<CurveWriter::Column> columns = curve_columns();
  const std::vector<std::string> metrics = ctx.env().episode_metric_names();
  for (const std::string& name : metrics) columns.push_back(CurveWriter::Column{"eval_" + name});
  episode_metrics_ = metrics.size();
  ctx.begin_curve(std::move(columns));
  training_every_ = ctx.training_log_every();
  if (training_every_ > 0) {
    using Col = CurveWriter::Column;
    std::vector<Col> training = {Col{"step", CurveWriter::ColumnKind::Int},
                                 Col{"episodes", CurveWriter::ColumnKind::Int},
                                 Col{"episode_return_mean"}, Col{"episode_length_mean"}};
    for (Col& c : training_columns()) training.push_back(std::move(c));
    ctx.begin_training_log(std::move(training));
  }

  // Everything the rest of the run depends on; the copies' episodes are replayed from their
  // resets. Pipelined, the round still to learn from.
  const auto state_of_run = [&](StateArchive& a) {
    collector_->state(a);
    if (pipelined()) {
      a.counter(pending_counted_, 0, collector_->size(), "pending round");
      pending_first_ = collector_->steps() - pending_counted_;
    }
    a.value(policy_value_);
    a.part(last_eval_);
    a.part(*judge_);
    a.counter(training_episodes_, 0LL, collector_->episodes(), "training episodes logged");
    reward_scaler_.state(a);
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
  if (pipelined()) refresh_acting();

  const long long total = loop_.total_steps;
  const auto choose_round = [&](long long first) {
    collector_->act([&](int counting, std::span<int> joints) { choose(first, counting, joints); });
  };
  const auto hand_over = [&] {
    const int counted = collector_->hand_over(
        [&](int k, std::span<const int> joint, std::span<const double> rewards, StepStatus status) {
          store(k, joint, rewards, status);
        },
        [&](int k) { observe(k); });
    stored(counted);
    return counted;
  };
  const auto checkpoint_if_due = [&] {
    const long long steps = collector_->steps();
    if (steps < total && ctx.checkpoint_due(steps)) {
      ctx.save_checkpoint(steps, [&](StateWriter& w) {
        StateArchive a(w);
        state_of_run(a);
      });
    }
  };
  if (!pipelined()) {
    while (collector_->steps() < total) {
      const long long first = collector_->steps();
      choose_round(first);
      learn_round(ctx, first, hand_over());
      checkpoint_if_due();
    }
  } else {
    // Round k + 1 is collected while round k is learned from: the two touch disjoint state (the
    // copies and the acting networks against the replay, the online networks and the curve), so
    // one thread doing one after the other gives the same bytes.
    Overlap overlap(ctx.threads());
    while (collector_->steps() < total || pending_counted_ > 0) {
      const long long first = collector_->steps();
      const bool collect = first < total;
      overlap.run(
          [&] {
            if (collect) choose_round(first);
          },
          [&] {
            if (pending_counted_ > 0) learn_round(ctx, pending_first_, pending_counted_);
          });
      pending_first_ = first;
      pending_counted_ = collect ? hand_over() : 0;
      if (collect) refresh_acting();
      checkpoint_if_due();
    }
  }

  finish(ctx);
  judge_->set_metrics(ctx);
  ctx.set_metric("steps", static_cast<std::int64_t>(total));
  ctx.set_metric("episodes", static_cast<std::int64_t>(collector_->episodes()));
  set_evaluation_metrics(ctx, last_eval_);
  if (exact_) ctx.set_metric("policy_value", policy_value_);
  if (reward_scaler_.enabled()) ctx.set_metric("reward_scale", reward_scale());
  report(ctx);
}

void StepLearner::learn_round(RunContext& ctx, long long first, int counted) {
  const long long total = loop_.total_steps, last = first + counted;
  // A row comes after all that its step causes: the round's last step's after the round's end
  // (a rollout's update).
  const auto training_due = [&](long long step) {
    return training_every_ > 0 && (step % training_every_ == 0 || step == total);
  };
  for (long long step = first + 1; step <= last; ++step) {
    learn(step);
    if (step != last && training_due(step)) log_training_at(ctx, step);
    // The last step's evaluation waits for the end of its round: it is of the saved policy.
    if (step % ctx.evaluation().every == 0 && step != total) evaluate_at(ctx, step);
    // On the timer (--progress-interval), not only at evaluations; cheap when nothing is due.
    ctx.progress(step, total,
                 last_eval_.episodes > 0 ? last_eval_.return_mean
                                         : std::numeric_limits<double>::quiet_NaN());
  }
  after_round(last);
  if (training_due(last)) log_training_at(ctx, last);
  if (last == total) evaluate_at(ctx, total);
}

void StepLearner::log_training_at(RunContext& ctx, long long step) {
  long long episodes = 0, steps = 0;
  double returns = 0;
  collector_->take_episodes(step, [&](const Collector::FinishedEpisode& e) {
    ++episodes;
    returns += e.team_return;
    steps += e.length;
  });
  training_episodes_ += episodes;
  const double none = std::numeric_limits<double>::quiet_NaN();
  const double n = static_cast<double>(episodes);
  training_row_.assign({static_cast<double>(step), static_cast<double>(training_episodes_),
                        episodes > 0 ? returns / n : none,
                        episodes > 0 ? static_cast<double>(steps) / n : none});
  training_row(step, training_row_);
  ctx.log_training(training_row_);
}

void StepLearner::evaluate_at(RunContext& ctx, long long step) {
  // Evaluations run on their own instance of the environment, so the training episodes go on
  // where they were.
  last_eval_ = evaluate(ctx);
  if (exact_) policy_value_ = exact_value(*exact_, ctx.evaluation_env());
  judge_->add(step, policy_value_, last_eval_.return_mean);
  std::vector<double> row = curve_row(
      {step, collector_->episodes(), &last_eval_, collector_->last_return(), policy_value_});
  for (std::size_t k = 0; k < episode_metrics_; ++k) {
    row.push_back(k < last_eval_.metric_means.size() ? last_eval_.metric_means[k]
                                                     : std::numeric_limits<double>::quiet_NaN());
  }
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

std::vector<CurveWriter::Column> q_training_columns() {
  std::vector<CurveWriter::Column> columns = UpdateStats::training_columns();
  columns.push_back({"learning_rate"});
  columns.push_back({"epsilon"});
  return columns;
}

void q_training_row(UpdateStats& stats, int batch_size, double learning_rate, double epsilon,
                    std::vector<double>& row) {
  stats.take_training(batch_size, row);
  row.push_back(learning_rate);
  row.push_back(epsilon);
}

void check_reference(const ReferenceDef& reference, const Environment& env, const Params& p) {
  if (reference.kind == ReferenceDef::Kind::Optimum && !ExactPolicyValue::available(env)) {
    p.fail("reference", ExactPolicyValue::kWhenUnavailable);
  }
}

}  // namespace marl::rl
