// Evaluation episodes on several workers: each episode its own stream, so the statistics are the
// same bits whichever worker ran which episode.
#include "core/evaluation.hpp"

#include <gtest/gtest.h>

#include <memory>
#include <vector>

#include "envs/gridworld.hpp"
#include "test_support.hpp"

namespace marl {
namespace {

using envs::GridWorld;

// A fixed policy of the state (up in some cells, right in the others): deterministic, so the
// returns vary only through the slips, which the episodes' streams decide.
void up_then_right(const Environment& env, std::span<int> action) {
  const int s = env.tabular_state();
  action[0] = s % 3 == 0 ? 0 : 3;
}

TEST(Evaluation, TheSameNumbersOnAnyNumberOfWorkers) {
  std::vector<std::unique_ptr<GridWorld>> envs;
  for (int i = 0; i < 5; ++i)
    envs.push_back(std::make_unique<GridWorld>(testing::textbook_world()));
  std::vector<ReturnStats> results;
  for (const std::size_t workers : {1u, 2u, 3u, 5u}) {
    std::vector<EvaluationWorker> w;
    for (std::size_t i = 0; i < workers; ++i) w.push_back({envs[i].get(), &up_then_right});
    Rng rng(42);
    results.push_back(evaluate_policy(w, 101, 0.9, rng));
    Rng expected(42);
    expected.next_u64();
    EXPECT_EQ(rng, expected) << "an evaluation draws one seed from the caller's stream";
  }
  for (std::size_t k = 1; k < results.size(); ++k) {
    EXPECT_EQ(results[k].return_mean, results[0].return_mean) << k;
    EXPECT_EQ(results[k].return_std, results[0].return_std) << k;
    EXPECT_EQ(results[k].discounted_return_mean, results[0].discounted_return_mean) << k;
    EXPECT_EQ(results[k].steps_mean, results[0].steps_mean) << k;
    EXPECT_EQ(results[k].agent_return_means, results[0].agent_return_means) << k;
  }
  EXPECT_EQ(results[0].episodes, 101);
  EXPECT_GT(results[0].return_std, 0.0) << "the episodes drew different slips";
  // Fewer episodes than workers, and none.
  std::vector<EvaluationWorker> w;
  for (auto& e : envs) w.push_back({e.get(), &up_then_right});
  Rng a(7), b(7);
  const ReturnStats few = evaluate_policy(w, 3, 0.9, a);
  const ReturnStats one = evaluate_policy(*envs[0], &up_then_right, 3, 0.9, b);
  EXPECT_EQ(few.return_mean, one.return_mean);
  EXPECT_EQ(few.steps_mean, one.steps_mean);
  Rng c(7);
  EXPECT_EQ(evaluate_policy(w, 0, 0.9, c).episodes, 0);
}

}  // namespace
}  // namespace marl
