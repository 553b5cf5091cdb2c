#pragma once

#include <string>
#include <vector>

#include "core/algorithm.hpp"
#include "core/evaluation.hpp"

namespace marl::rl {

/// The curve of the planners that work in units of a sweep or a trajectory (value iteration,
/// TBVI), on the same axes: the unit, its backups and model calls so far, how much the unit
/// changed the values, the start value, then the evaluation's mean, spread, discounted mean and
/// length (NaN where the unit was not evaluated).
struct PlannerCurve {
  const char* unit;    ///< "iteration", "trajectory"
  const char* change;  ///< the column of the unit's change ("bellman_residual", "max_delta")
  /// What the change is in messages ("the Bellman residual").
  const char* change_what;

  /// The columns.
  std::vector<CurveWriter::Column> columns() const;
  /// Logs unit `at`'s row, stops the run as diverged (the row kept) where the change or the
  /// start value is not finite, and reports progress towards `total` units.
  void log(RunContext& ctx, long long at, double backups, double model_calls, double change,
           double q_start, const ReturnStats& eval, long long total, double latest_eval_mean) const;
};

}  // namespace marl::rl
