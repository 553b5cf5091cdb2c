// observation.history: the last k observations newest first, each after a presence flag, and
// no tabular model once the observation depends on the past.
#include "envs/observation_history.hpp"

#include <gtest/gtest.h>

#include "envs/gridworld.hpp"
#include "envs/matrix_game.hpp"
#include "test_support.hpp"

namespace marl::envs {
namespace {

TEST(ObservationHistory, StacksFramesNewestFirstWithPresenceFlags) {
  // Three plays of the two-step game: the one-hot (repetition, stage) changes every step.
  auto model = std::make_shared<const MatrixGameModel>(
      load_matrix_game(testing::source_dir() / "configs/games/two_step.yaml"), 3);
  ObservationHistory env(std::make_unique<MatrixGameEnv>(model), 3);
  ASSERT_EQ(env.observation_shape(0), (std::vector<int>{3 * (1 + 9)}));
  Rng rng(0);
  env.reset(rng);
  std::vector<float> obs(30), frame(9);
  env.observe(1, obs);
  // Frame 0: present, state 0. Frames 1 and 2: absent (before the start), all zeros.
  EXPECT_EQ(obs[0], 1.0f);
  EXPECT_EQ(obs[1], 1.0f);
  for (std::size_t k = 10; k < 30; ++k) EXPECT_EQ(obs[k], 0.0f) << k;
  std::vector<double> r(2);
  const int to_2b[] = {1, 0};
  env.step(to_2b, r, rng);  // state 2
  env.step(to_2b, r, rng);  // state 3 (second play, stage 0)
  env.observe(0, obs);
  const int expected_state[] = {3, 2, 0};
  for (int j = 0; j < 3; ++j) {
    const float* f = obs.data() + j * 10;
    EXPECT_EQ(f[0], 1.0f) << "frame " << j;
    for (int s = 0; s < 9; ++s) EXPECT_EQ(f[1 + s], s == expected_state[j] ? 1.0f : 0.0f);
  }
  env.step(to_2b, r, rng);  // state 5: the oldest frame (state 0) leaves
  env.observe(0, obs);
  EXPECT_EQ(obs[1 + 5], 1.0f);
  EXPECT_EQ(obs[20 + 1 + 2], 1.0f);
  // A reset forgets the previous episode.
  env.reset(rng);
  env.observe(0, obs);
  EXPECT_EQ(obs[10], 0.0f);
  EXPECT_EQ(env.tabular_model(), nullptr);
  ObservationHistory one(std::make_unique<MatrixGameEnv>(model), 1);
  EXPECT_NE(one.tabular_model(), nullptr);
}

// observation.time: the observation ends with the fraction of the step limit still to go (1 at
// the start, 1 - t / limit after t steps), the frames before it as without; a reset starts it
// again, and the tabular model is hidden (the observation is no longer the state's alone). An
// environment without a step limit is refused.
TEST(ObservationHistory, TimeCountsDownTheStepLimit) {
  GridWorldDef def;
  def.max_steps = 4;
  ObservationHistory env(std::make_unique<GridWorld>(testing::textbook_world(def)), 1, true);
  ASSERT_EQ(env.observation_shape(0), (std::vector<int>{1 + 2 + 1}));
  EXPECT_EQ(env.step_limit(), 4);
  Rng rng(0);
  env.reset(rng);
  std::vector<float> obs(4);
  env.observe(0, obs);
  EXPECT_EQ(obs[0], 1.0f);  // present
  EXPECT_EQ(obs[3], 1.0f);
  std::vector<double> r(1);
  const int up[] = {0};
  StepStatus status;
  for (int t = 1; t <= 4 && !status.terminated && !status.truncated; ++t) {
    status = env.step(up, r, rng);
    env.observe(0, obs);
    EXPECT_FLOAT_EQ(obs[3], 1.0f - t / 4.0f) << "after " << t << " steps";
  }
  env.reset(rng);
  env.observe(0, obs);
  EXPECT_EQ(obs[3], 1.0f);
  EXPECT_EQ(env.tabular_model(), nullptr);
  // A domain that ends by itself counts down its proven bound: the two-step game's two steps.
  auto game = std::make_shared<const MatrixGameModel>(
      load_matrix_game(testing::source_dir() / "configs/games/two_step.yaml"), 1);
  ObservationHistory timed(std::make_unique<MatrixGameEnv>(game), 1, true);
  EXPECT_EQ(timed.step_limit(), 2);
  timed.reset(rng);
  std::vector<float> game_obs(static_cast<std::size_t>(timed.observation_shape(0)[0]));
  timed.observe(0, game_obs);
  EXPECT_EQ(game_obs.back(), 1.0f);  // the time left comes last
  const std::vector<int> first(static_cast<std::size_t>(timed.num_agents()), 0);
  std::vector<double> game_rewards(static_cast<std::size_t>(timed.num_agents()));
  timed.step(first, game_rewards, rng);
  timed.observe(0, game_obs);
  EXPECT_FLOAT_EQ(game_obs.back(), 0.5f);
}

}  // namespace
}  // namespace marl::envs
