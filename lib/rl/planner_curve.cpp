#include "rl/planner_curve.hpp"

namespace marl::rl {

std::vector<CurveWriter::Column> PlannerCurve::columns() const {
  using Col = CurveWriter::Column;
  using K = CurveWriter::ColumnKind;
  return {Col{unit, K::Int},
          Col{"backups", K::Int},
          Col{"model_calls", K::Int},
          Col{change},
          Col{"q_start"},
          Col{"eval_return_mean"},
          Col{"eval_return_std"},
          Col{"eval_discounted_return_mean"},
          Col{"eval_steps_mean"}};
}

void PlannerCurve::log(RunContext& ctx, long long at, double backups, double model_calls,
                       double change_value, double q_start, const ReturnStats& eval,
                       long long total, double latest_eval_mean) const {
  const double row[] = {static_cast<double>(at),
                        backups,
                        model_calls,
                        change_value,
                        q_start,
                        eval.return_mean,
                        eval.return_std,
                        eval.discounted_return_mean,
                        eval.steps_mean};
  ctx.log(row);
  // The curve keeps this last row; the run stops here as diverged (rewards near the largest
  // double overflow the values).
  require_finite(change_value, unit, at, change_what);
  require_finite(q_start, unit, at, "the value of the start state");
  ctx.progress(at, total, latest_eval_mean);
}

}  // namespace marl::rl
