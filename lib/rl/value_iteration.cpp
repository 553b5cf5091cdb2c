#include "rl/value_iteration.hpp"

#include <climits>
#include <cmath>
#include <limits>
#include <sstream>

#include "core/evaluation.hpp"
#include "core/memory.hpp"
#include "core/registry.hpp"
#include "core/text.hpp"
#include "rl/planner_curve.hpp"

namespace marl::rl {

ValueIteration::ValueIteration(const TabularModel& model, ValueIterationDef def, int threads)
    : model_(model), def_(def), compiled_(compile_model(model, threads)) {}

void ValueIteration::run(RunContext& ctx) {
  const CompiledModel& m = compiled_;
  const auto S = static_cast<std::size_t>(m.num_states);
  const auto A = static_cast<std::size_t>(m.num_actions);
  std::vector<double> q_next, v(S);
  if (q_.empty()) reserve_huge(q_, S * A);
  reserve_huge(q_next, S * A);
  q_.assign(S * A, 0.0);
  q_next.resize(S * A);
  std::vector<int> per_agent(static_cast<std::size_t>(ctx.env().num_agents()));
  const JointPolicy greedy = [&](const Environment& env, std::span<int> action) {
    const std::size_t s = static_cast<std::size_t>(env.tabular_state());
    model_.joint_action(greedy_action({q_.data() + s * A, A}), action);
  };

  // backups: Q(s, a) updates; model_calls: transitions read (the compiled model's entries once
  // when it was built, then once per sweep), the same axes as TBVI's curve.
  const auto entries = static_cast<double>(m.next_state.size());
  const PlannerCurve curve{"iteration", "bellman_residual", "the Bellman residual"};
  ctx.begin_curve(curve.columns());
  const double nan = std::numeric_limits<double>::quiet_NaN();
  double residual = nan, q_start = 0;
  ReturnStats last_eval;
  int iteration = 0;
  bool converged = false;
  // Everything the later sweeps depend on: Q (the evaluations restart their stream each time).
  const auto state_of_run = [&](StateArchive& a) {
    a.counter(iteration, 1, def_.max_iterations - 1, "iteration");
    a.values(residual, q_start);
    a.part(last_eval);
    a.array(std::span<double>(q_));
    a.finish("value iteration");
  };
  if (const RestoredCheckpoint* restored = ctx.restored()) {
    StateReader r(restored->learner, restored->file);
    StateArchive a(r);
    state_of_run(a);
  }
  while (iteration < def_.max_iterations && !converged) {
    residual = bellman_sweep(m, def_.gamma, q_, q_next, v, ctx.threads());
    q_.swap(q_next);
    ++iteration;
    converged = residual < def_.eta;
    state_values(m, q_, v, ctx.threads());
    q_start = 0;
    for (const auto& [s, p] : m.initial) q_start += p * v[static_cast<std::size_t>(s)];
    ReturnStats eval{0, nan, nan, nan, nan, {}};
    const bool last = converged || iteration == def_.max_iterations;
    if (iteration % ctx.evaluation().every == 0 || last) {
      // Every evaluation replays the same random numbers (common random numbers), so the curve
      // moves with the policy, not with evaluation noise.
      Rng rng = ctx.rngs().stream("evaluation");
      // The greedy policy reads the table only, so the threads share it.
      eval = evaluate_policy(ctx.evaluation_envs(ctx.env()), greedy, ctx.evaluation().episodes,
                             def_.gamma, rng);
      last_eval = eval;
    }
    curve.log(ctx, iteration, static_cast<double>(iteration) * static_cast<double>(S * A),
              entries * (iteration + 1), residual, q_start, eval,
              converged ? iteration : def_.max_iterations, last_eval.return_mean);
    if (!converged && ctx.checkpoint_due(iteration)) {
      ctx.save_checkpoint(iteration, [&](StateWriter& w) {
        StateArchive a(w);
        state_of_run(a);
      });
    }
  }

  // values.csv and policy.txt from the final Q.
  state_values(m, q_, v);
  std::vector<int> policy(S, -1);
  for (std::size_t s = 0; s < S; ++s) {
    if (!m.terminal[s]) policy[s] = greedy_action({q_.data() + s * A, A});
  }
  const std::string picture = write_tabular_results(ctx, model_, policy, v);

  ctx.set_metric("converged", converged);
  ctx.set_metric("iterations", static_cast<std::int64_t>(iteration));
  ctx.set_metric("bellman_residual", residual);
  ctx.set_metric("eta", def_.eta);
  ctx.set_metric("q_start", q_start);
  set_evaluation_metrics(ctx, last_eval);
  ctx.set_metric("num_states", static_cast<std::int64_t>(S));
  ctx.set_metric("num_actions", static_cast<std::int64_t>(A));
  ctx.set_metric("backups",
                 static_cast<std::int64_t>(iteration) * static_cast<std::int64_t>(S * A));
  ctx.set_metric("model_calls", static_cast<std::int64_t>(entries) * (iteration + 1));

  std::ostringstream report;
  if (converged) {
    report << "value_iteration: converged after " << iteration << " iterations (residual "
           << residual << " < eta " << def_.eta << ")";
  } else {
    report << "value_iteration: NOT converged after " << iteration << " iterations (residual "
           << residual << " >= eta " << def_.eta << ")";
  }
  report << "\nvalue of the start state " << q_start << "; greedy policy return "
         << last_eval.return_mean << " +- " << last_eval.return_std << " (std) over "
         << last_eval.episodes << " episodes\n"
         << picture;
  ctx.print(report.str());
}

namespace {

const Fields<ValueIterationDef>& value_iteration_fields() {
  static const Fields<ValueIterationDef> fields = [] {
    Fields<ValueIterationDef> f;
    f.add("gamma", &ValueIterationDef::gamma, "discount factor").in_range(0, 1);
    f.add("eta", &ValueIterationDef::eta, "stop when max |Q_{l+1} - Q_l| < eta").greater_than(0);
    f.add("max_iterations", &ValueIterationDef::max_iterations,
          "sweep cap; stopping here is reported as not converged")
        .in_range(1, 1e9);
    return f;
  }();
  return fields;
}

constexpr double kMaxValueIterationPairs = 5e7;

std::unique_ptr<Algorithm> build_value_iteration(const ValueIterationDef& def, const Params& p,
                                                 const AlgorithmContext& context) {
  const Environment& env = context.env;
  const TabularModel* model = env.tabular_model();
  if (!model) {
    throw InputError(p.section_where(), p.section() + ".type",
                     "value_iteration needs an environment with an explicit tabular model");
  }
  // The compiled model holds every (s, a) row and its outcomes, and two Q arrays go with it:
  // estimated first, so that a model that cannot fit is refused in a second, not by bad_alloc
  // (4-agent Rendezvous on 4x4 has 41 million rows of up to 81 outcomes).
  const CompiledModelSize size = estimate_compiled_size(*model);
  const std::string remedy = env.factored_model()
                                 ? "use factored_value_iteration, which stores no transition rows"
                                 : "use tbvi, which samples the model along trajectories";
  const SourceLocation& where = p.section_where();
  std::ostringstream what;
  what << "value iteration's compiled model (" << static_cast<long long>(size.rows)
       << " state-action pairs, about " << static_cast<long long>(size.outcomes) << " outcomes)";
  // The documented limit: beyond it a sweep takes minutes and the model gigabytes even where
  // the memory allows (a 4500 x 4500 grid: 8.2 GB), which sampled planning does better.
  if (size.rows > kMaxValueIterationPairs) {
    throw InputError(
        where, p.section() + ".type",
        what.str() + " is more than the 50 million pairs value iteration takes; " + remedy);
  }
  if (size.outcomes > 0.95 * INT_MAX) {
    throw InputError(where, p.section() + ".type",
                     what.str() + " has more outcomes than its 32-bit index holds; " + remedy);
  }
  MemoryBudget::current().require(size.bytes(2), what.str(), where, p.section() + ".type", remedy);
  return std::make_unique<ValueIteration>(*model, def, context.threads);
}

[[maybe_unused]] const bool registered = AlgorithmRegistry::global().add(
    AlgorithmRegistry::component("value_iteration",
                                 "tabular Q-value iteration over the explicit model (Algorithm 1)",
                                 value_iteration_fields(), &build_value_iteration)
        .needing({traits::kTabularModel}));

}  // namespace
}  // namespace marl::rl
