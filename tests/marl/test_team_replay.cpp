// The team transition store keeps every part of a step per agent, FIFO.
#include "marl/team_replay.hpp"

#include <gtest/gtest.h>

namespace marl::team {
namespace {

TEST(TeamReplay, StoresEveryAgentsPartOfAStep) {
  TeamLayout layout{2, 3, 4, 2, {}, {}};
  rl::ReplayDef def;
  def.capacity = 2;
  TeamReplay replay(def, layout);
  for (int t = 0; t < 3; ++t) {
    const float f = static_cast<float>(t);
    const std::vector<float> obs{f, 1, 2, f + 10, 11, 12}, next{f + 1, 1, 2, f + 11, 11, 12};
    const std::vector<float> s{f, f, f, f}, s2{f + 1, 0, 0, 0};
    const std::vector<int> actions{t % 2, 1};
    const std::vector<double> rewards{0.25 * t, -1};
    const std::vector<std::uint8_t> masks{1, 1, 1, 0}, next_masks{0, 1, 1, 1};
    replay.add({obs, next, s, s2, actions, rewards, masks, next_masks, StepStatus{t == 2, t == 1}});
  }
  ASSERT_EQ(replay.size(), 2u);
  // Slot 0 now holds step 2 (FIFO), slot 1 step 1.
  EXPECT_EQ(replay.observation(0, 1)[0], 12.0f);
  EXPECT_EQ(replay.next_observation(0, 0)[0], 3.0f);
  EXPECT_EQ(replay.state(1)[0], 1.0f);
  EXPECT_EQ(replay.next_state(0)[0], 3.0f);
  EXPECT_EQ(replay.action(0, 0), 0);
  EXPECT_EQ(replay.action(1, 0), 1);
  EXPECT_FLOAT_EQ(replay.reward(0, 0), 0.5f);
  EXPECT_FLOAT_EQ(replay.team_reward(0), -0.5f);
  EXPECT_EQ(replay.mask(0, 1)[1], 0);
  EXPECT_EQ(replay.next_mask(0, 0)[0], 0);
  EXPECT_TRUE(replay.terminated(0));
  EXPECT_FALSE(replay.truncated(0));
  EXPECT_TRUE(replay.truncated(1));
  const std::vector<float> short_obs(5);
  EXPECT_THROW(replay.add({short_obs, short_obs, {}, {}, {}, {}, {}, {}, {}}),
               std::invalid_argument);
}

TEST(TeamReplay, PrioritizedSamplingFavoursLargeErrors) {
  rl::ReplayDef def;
  def.capacity = 4;
  def.prioritized = true;
  def.alpha = 1;
  TeamReplay replay(def, TeamLayout{1, 1, 1, 1, {}, {}});
  const std::vector<float> o{0};
  const std::vector<int> a{0};
  const std::vector<double> r{0};
  const std::vector<std::uint8_t> m{1};
  for (int t = 0; t < 4; ++t) replay.add({o, o, o, o, a, r, m, m, {}});
  const std::size_t all[] = {0, 1, 2, 3};
  const double td[] = {1, 1, 1, 7};
  replay.update_priorities(all, td);
  Rng rng(3);
  rl::ReplaySample sample;
  int hits = 0;
  for (int k = 0; k < 1000; ++k) {
    replay.sample(1, rng, sample);
    hits += sample.indices[0] == 3;
  }
  EXPECT_NEAR(hits / 1000.0, 0.7, 0.05);  // 7 / (1 + 1 + 1 + 7)
}

}  // namespace
}  // namespace marl::team
