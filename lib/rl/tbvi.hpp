#pragma once

#include <memory>
#include <vector>

#include "core/algorithm.hpp"
#include "rl/features.hpp"

namespace marl {

struct TbviDef {
  enum class Representation { Tabular, Linear };
  double gamma = 0.9;
  double epsilon = 0.2;      // exploration of the trajectories
  double alpha = 1.0;        // step size (1 is exact for the tabular representation)
  int samples = 0;           // L1 next states drawn per visited (s, a); 0: the expectation
  double threshold = 0.005;  // converged when max |delta| of a trajectory stays below this...
  int consecutive = 100;     // ...for this many trajectories in a row (RLPy: 5)
  int max_trajectories = 100000;
  // The initial Q of every non-terminal (s, a). Trajectories only correct the values they visit,
  // so an optimistic start (at least the best return) makes them explore; 0 can stop early on a
  // poor path.
  double q_init = 1.0;
  Representation representation = Representation::Tabular;
  FeatureDef features;  // for Linear
};

// Trajectory-based value iteration (report Algorithm 2): epsilon-greedy trajectories through the
// environment; at each visited (s, a), L1 next states s'_j ~ T(s, a, .) from the explicit model,
// Q+ = mean_j [r_j + gamma max_a' Q(s'_j, a')], delta = Q+ - Q(s, a) and
// theta <- theta + alpha delta phi(s, a). Tabular, or linear over StateFeatures with one weight
// block per action.
class Tbvi final : public Algorithm {
 public:
  Tbvi(const TabularModel& model, TbviDef def);

  void run(RunContext& ctx) override;

  double q(int state, int action) const;
  int greedy(int state) const;

 private:
  double max_q(int state) const;
  void update(int state, int action, double step);

  const TabularModel& model_;
  TbviDef def_;
  int actions_;
  std::unique_ptr<StateFeatures> features_;  // Linear only
  std::vector<double> theta_;                // Tabular: S x A; Linear: A x F
};

}  // namespace marl
