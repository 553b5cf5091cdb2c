#include "rl/exact_policy_value.hpp"

#include <gtest/gtest.h>

#include <cmath>

#include "envs/gridworld.hpp"
#include "rl/tabular.hpp"
#include "test_support.hpp"

namespace marl::rl {
namespace {

using namespace marl::envs;  // the domains the learners are tested on

// The exact policy value against an independent Monte-Carlo estimate, and the optimum against
// the optimal policy's own value.
TEST(ExactPolicyValue, MatchesMonteCarloAndTheOptimum) {
  const auto map = load_grid_map(testing::source_dir() / "configs/maps/4x3.txt");
  GridWorldDef long_episodes;
  long_episodes.max_steps = 1000;  // so truncation does not bias the Monte-Carlo estimate
  auto model = std::make_shared<const GridWorldModel>(map, long_episodes);
  const double gamma = 0.9;
  const ExactPolicyValue exact(*model, gamma);
  const CompiledModel m = compile_model(*model);
  const auto rows = static_cast<std::size_t>(m.num_states) * m.num_actions;
  std::vector<double> q(rows, 0.0), next(rows), v(static_cast<std::size_t>(m.num_states));
  while (bellman_sweep(m, gamma, q, next, v) > 1e-12) q.swap(next);
  std::vector<int> optimal(static_cast<std::size_t>(m.num_states));
  for (int s = 0; s < m.num_states; ++s) {
    optimal[static_cast<std::size_t>(s)] =
        greedy_action({next.data() + m.row(s, 0), static_cast<std::size_t>(m.num_actions)});
  }
  EXPECT_NEAR(exact.value(optimal), exact.optimal_value(), 1e-9);
  // "Always up" is worse than optimal; its exact value agrees with the mean discounted return
  // of 20,000 simulated episodes to four standard errors (the return's spread is below 1).
  const std::vector<int> up(static_cast<std::size_t>(m.num_states), 0);
  const double value = exact.value(up);
  EXPECT_LT(value, exact.optimal_value() - 0.05);
  GridWorld env(model);
  Rng rng(7);
  const JointPolicy policy = [](const Environment&, std::span<int> a) { a[0] = 0; };
  const ReturnStats mc = evaluate_policy(env, policy, 20000, gamma, rng);
  EXPECT_NEAR(mc.discounted_return_mean, value, 4.0 / std::sqrt(20000.0));
}

}  // namespace
}  // namespace marl::rl
