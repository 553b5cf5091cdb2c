// Decentralized execution: each agent gets its own observation and mask, and nothing else.
#include "marl/decentralized_policy.hpp"

#include <gtest/gtest.h>

#include "envs/rendezvous.hpp"
#include "test_support.hpp"

namespace marl::team {
namespace {

TEST(DecentralizedPolicy, MaskedChoicesNeverPickAnInvalidAction) {
  const std::vector<float> q{5, 1, 9, 3};
  const std::vector<std::uint8_t> mask{1, 1, 0, 1};
  EXPECT_EQ(masked_argmax(q, mask), 0);  // 9 is masked out
  Rng rng(0);
  std::vector<int> counts(4, 0);
  for (int k = 0; k < 3000; ++k) ++counts[static_cast<std::size_t>(random_valid_action(mask, rng))];
  EXPECT_EQ(counts[2], 0);
  for (int a : {0, 1, 3}) EXPECT_NEAR(counts[static_cast<std::size_t>(a)] / 3000.0, 1 / 3.0, 0.04);
  const std::vector<std::uint8_t> none{0, 0, 0, 0};
  EXPECT_THROW((void)masked_argmax(q, none), std::logic_error);
}

// A policy that records what it was given.
struct Spy final : DecentralizedPolicy {
  std::vector<std::vector<float>> seen;
  int act(int agent, std::span<const float> observation, std::span<const std::uint8_t> mask,
          Rng&) override {
    seen.emplace_back(observation.begin(), observation.end());
    EXPECT_EQ(mask.size(), 5u);
    return agent == 0 ? 4 : 1;
  }
};

TEST(DecentralizedPolicy, EachAgentSeesOnlyItsOwnObservation) {
  auto model = std::make_shared<const envs::RendezvousModel>(
      envs::load_grid_map(testing::source_dir() / "configs/maps/rendezvous5x5.txt",
                          envs::GridMapOptions{.several_starts = true}),
      envs::RendezvousDef{.agents = 3, .random_start = true, .view_radius = 1});
  envs::Rendezvous env(model);
  Rng rng(0);
  env.reset(rng);
  Spy spy;
  Rng policy_rng(1);
  const JointPolicy joint = as_joint_policy(spy, policy_rng);
  std::vector<int> actions(3);
  joint(env, actions);
  EXPECT_EQ(actions, (std::vector<int>{4, 1, 1}));
  ASSERT_EQ(spy.seen.size(), 3u);
  for (int i = 0; i < 3; ++i) {
    std::vector<float> own(static_cast<std::size_t>(env.observation_shape(i)[0]));
    env.observe(i, own);
    EXPECT_EQ(spy.seen[static_cast<std::size_t>(i)], own) << "agent " << i;
  }
}

}  // namespace
}  // namespace marl::team
