// The T-maze's rules: the cue is seen only at the start, the junction pays +1 for the cued arm
// and -1 for the other, bumps cost 0.1, the cap truncates.
#include <gtest/gtest.h>

#include <vector>

#include "envs/tmaze.hpp"

namespace marl::envs {
namespace {

std::vector<float> observation(const TMaze& m) {
  std::vector<float> o(4);
  m.observe(0, o);
  return o;
}

TEST(TMaze, TheCueIsSeenOnlyAtTheStartAndTheCuedArmPays) {
  TMaze maze(3, 12);
  Rng rng(1);
  int seen[3] = {0, 0, 0};
  for (int episode = 0; episode < 200; ++episode) {
    maze.reset(rng);
    const int cue = maze.cue();
    ++seen[cue];
    EXPECT_EQ(observation(maze),
              (std::vector<float>{cue == 1 ? 1.f : 0.f, cue == 2 ? 1.f : 0.f, 0, 0}));
    double reward = 0;
    StepStatus s;
    for (int k = 0; k < 3; ++k) {
      const int forward = 0;
      s = maze.step({&forward, 1}, {&reward, 1}, rng);
      EXPECT_EQ(reward, 0.0);
      EXPECT_FALSE(s.terminated || s.truncated);
      EXPECT_EQ(observation(maze),
                (std::vector<float>{0, 0, k < 2 ? 1.f : 0.f, k < 2 ? 0.f : 1.f}));
    }
    const int turn = episode % 2 ? 1 : 2;
    s = maze.step({&turn, 1}, {&reward, 1}, rng);
    EXPECT_TRUE(s.terminated);
    EXPECT_EQ(reward, turn == cue ? 1.0 : -1.0);
  }
  EXPECT_GT(seen[1], 70);  // both cues drawn, about evenly
  EXPECT_GT(seen[2], 70);
}

TEST(TMaze, BumpsCostAndTheCapTruncates) {
  TMaze maze(2, 4);
  Rng rng(2);
  maze.reset(rng);
  double reward = 0;
  const int up = 1, forward = 0;
  StepStatus s = maze.step({&up, 1}, {&reward, 1}, rng);  // a turn in the corridor: a bump
  EXPECT_DOUBLE_EQ(reward, -0.1);
  EXPECT_EQ(maze.position(), 0);
  maze.step({&forward, 1}, {&reward, 1}, rng);
  maze.step({&forward, 1}, {&reward, 1}, rng);
  s = maze.step({&forward, 1}, {&reward, 1}, rng);  // forward at the junction: a bump, and the cap
  EXPECT_DOUBLE_EQ(reward, -0.1);
  EXPECT_EQ(maze.position(), 2);
  EXPECT_TRUE(s.truncated);
  EXPECT_FALSE(s.terminated);
}

}  // namespace
}  // namespace marl::envs
