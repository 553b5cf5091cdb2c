#pragma once

#include <utility>
#include <vector>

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

 private:
  std::vector<std::pair<long long, double>> points_;
};

}  // namespace marl::rl
