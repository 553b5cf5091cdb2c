#include "envs/cartpole.hpp"

#include <gtest/gtest.h>

#include <cmath>

namespace marl::envs {
namespace {

// Gymnasium CartPole-v1 from the upright rest state, pushed right once: x_dot = 0.19512,
// theta_dot = -0.29268 (Euler step of the published equations), position unchanged.
TEST(CartPole, FollowsGymnasiumDynamicsBoundsAndCap) {
  CartPole env(500);
  env.set_physics({});
  Rng rng(1);
  env.reset(rng);
  env.set_physics({});
  double r[1];
  const int right[] = {1};
  const StepStatus st = env.step(right, r, rng);
  EXPECT_EQ(r[0], 1.0);
  EXPECT_FALSE(st.terminated);
  EXPECT_NEAR(env.physics().x, 0.0, 1e-12);
  EXPECT_NEAR(env.physics().x_dot, 0.195121951, 1e-8);
  EXPECT_NEAR(env.physics().theta, 0.0, 1e-12);
  EXPECT_NEAR(env.physics().theta_dot, -0.292682927, 1e-8);
  // Beyond 12 degrees the episode terminates, with reward 1 for that step too.
  env.set_physics({0, 0, 12 * 2 * M_PI / 360 - 1e-9, 1.0});
  const StepStatus fell = env.step(right, r, rng);
  EXPECT_TRUE(fell.terminated);
  EXPECT_EQ(r[0], 1.0);
  // An upright pole that is kept balanced is truncated at 500 steps.
  CartPole capped(500);
  capped.reset(rng);
  int steps = 0;
  StepStatus s;
  do {
    const int a[] = {capped.physics().theta + 0.5 * capped.physics().theta_dot > 0 ? 1 : 0};
    s = capped.step(a, r, rng);
    ++steps;
  } while (!s.terminated && !s.truncated);
  EXPECT_TRUE(s.truncated);
  EXPECT_EQ(steps, 500);
}

}  // namespace
}  // namespace marl::envs
