#pragma once

#include "core/checkpoint.hpp"

#include <string>
#include <type_traits>
#include <utility>
#include <vector>

#include "core/algorithm.hpp"
#include "core/fields.hpp"

namespace marl::rl {

/// The evaluations of one run, and from them steps_to_convergence: the first evaluation step
/// after which every evaluated value stays within `tolerance` of the reference until the end of
/// the run (so a run that reaches the optimum and then forgets it has not converged).
class ConvergenceRecord {
 public:
  void add(long long step, double value) { points_.emplace_back(step, value); }

  /// -1 when the last evaluation is already outside the tolerance.
  long long steps_to_convergence(double reference, double tolerance) const {
    long long at = -1;
    for (std::size_t k = points_.size(); k-- > 0;) {
      const double gap = points_[k].second - reference;
      if (!(gap <= tolerance && gap >= -tolerance)) break;  ///< NaN is never within
      at = points_[k].first;
    }
    return at;
  }

  /// Into and back from a checkpoint.
  void save(StateWriter& w) const {
    std::vector<long long> steps;
    std::vector<double> values;
    for (const auto& [s, v] : points_) {
      steps.push_back(s);
      values.push_back(v);
    }
    w.put_vector(steps);
    w.put_vector(values);
  }
  void load(StateReader& r) {
    std::vector<long long> steps;
    std::vector<double> values;
    r.get_vector(steps);
    r.get_vector(values);
    if (steps.size() != values.size()) r.fail("holds a convergence record of unequal columns");
    points_.clear();
    for (std::size_t k = 0; k < steps.size(); ++k) points_.emplace_back(steps[k], values[k]);
  }

 private:
  std::vector<std::pair<long long, double>> points_;
};

/// What a learner's steps_to_convergence judges (the keys reference, reference_value and
/// tolerance of the value learners).
struct ReferenceDef {
  /// Auto is Optimum where the exact value can be computed, else None (see resolve()).
  enum class Kind { Auto, None, Optimum, Value } kind = Kind::Auto;
  double value = 0;         ///< Value: the return to reach
  double tolerance = 0.01;  ///< converged while |judged - reference| <= tolerance
  /// When > 0, the tolerance is this fraction of |reference| instead ("within 5%": 0.05).
  double relative_tolerance = 0;

  /// The tolerance in the units of the reference.
  double absolute(double reference) const {
    return relative_tolerance > 0 ? relative_tolerance * (reference < 0 ? -reference : reference)
                                  : tolerance;
  }

  /// Auto made definite: Optimum when `exact_available`, else None.
  ReferenceDef resolve(bool exact_available) const;
};

/// Adds the three reference keys, bound to the ReferenceDef member `member` of Def.
template <class Def>
void add_reference_keys(Fields<Def>& f, std::type_identity_t<ReferenceDef Def::*> member) {
  using Kind = ReferenceDef::Kind;
  f.choice("reference", nested(member, &ReferenceDef::kind),
           {{"auto", Kind::Auto},
            {"optimum", Kind::Optimum},
            {"value", Kind::Value},
            {"none", Kind::None}},
           "what steps_to_convergence judges: optimum compares the exact discounted value of "
           "the greedy policy from the start with V*(start) of value iteration; value compares "
           "eval_return_mean with reference_value; auto is optimum where the environment has a "
           "tabular model of at most 5e6 (state, action) pairs or a factored model of at most "
           "1e7 joint states, else none; none also skips the exact solution (no policy_value)");
  f.add("reference_value", nested(member, &ReferenceDef::value),
        "reference: value, the return to reach");
  f.add("tolerance", nested(member, &ReferenceDef::tolerance),
        "converged while |judged value - reference| <= tolerance")
      .at_least(0);
  f.add("relative_tolerance", nested(member, &ReferenceDef::relative_tolerance),
        "when > 0, converged while |judged value - reference| <= relative_tolerance x "
        "|reference| instead (0.05: within 5%)")
      .at_least(0);
}

/// Judges a run's evaluations against its reference and writes the verdict: the metrics
/// (optimal_value or reference_return, steps_to_convergence, converged) and the end of the
/// console report.
class ConvergenceJudge {
 public:
  /// `reference` must be resolved; `optimal_value` is V*(start) (NaN without an exact model,
  /// which Optimum then refuses as a logic error).
  ConvergenceJudge(ReferenceDef reference, double optimal_value);

  /// One evaluation: the exact policy value (NaN if unknown) and the Monte-Carlo return.
  void add(long long step, double policy_value, double eval_return);
  /// The first step from which every evaluation stayed within the tolerance; -1 if none.
  long long converged_at() const;
  void set_metrics(RunContext& ctx) const;
  /// " (reference R; within T from step S)" or "" without a reference.
  std::string report() const;
  /// Into and back from a checkpoint (the evaluations so far).
  void save(StateWriter& w) const { record_.save(w); }
  void load(StateReader& r) { record_.load(r); }

 private:
  ReferenceDef def_;
  double reference_;
  ConvergenceRecord record_;
};

}  // namespace marl::rl
