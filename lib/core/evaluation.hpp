#pragma once

#include <functional>
#include <span>
#include <vector>

#include "core/checkpoint.hpp"
#include "core/environment.hpp"
#include "core/rng.hpp"

namespace marl {

/// Fills one action per agent for the environment's current state.
using JointPolicy = std::function<void(const Environment&, std::span<int>)>;

/// Statistics of an evaluation over several episodes.
struct ReturnStats {
  int episodes = 0;                   ///< episodes run
  double return_mean = 0;             ///< undiscounted team return per episode
  double return_std = 0;              ///< sample standard deviation (n - 1); 0 for a single episode
  double discounted_return_mean = 0;  ///< mean discounted team return
  double steps_mean = 0;              ///< mean episode length
  std::vector<double> agent_return_means;  ///< each agent's own undiscounted return, averaged

  /// Into a checkpoint.
  void save(StateWriter& w) const;
  /// Back from a checkpoint.
  void load(StateReader& r);
};

/// Runs `episodes` episodes of `policy` from reset() to termination or the environment's step
/// cap. Returns are team returns (the sum over agents).
ReturnStats evaluate_policy(Environment& env, const JointPolicy& policy, int episodes, double gamma,
                            Rng& rng);

}  // namespace marl
