#include "rl/nfq.hpp"

#include <gtest/gtest.h>

#include <cmath>

#include "envs/gridworld.hpp"
#include "nn/topology.hpp"
#include "test_support.hpp"

namespace marl::rl {
namespace {

using namespace marl::envs;  // the domains the learners are tested on

TEST(Nfq, ReachesTheOptimumOnGridWorld) {
  auto model = testing::textbook_world();
  for (std::uint64_t seed : {0, 1}) {
    GridWorld env(model);
    NfqDef def;
    def.gamma = 0.95;
    def.network = nn::parse_network_def(
        "{layers: [{dense: 32, activation: relu}, {dense: 32, activation: relu}]}");
    Nfq nfq(env, def);
    testing::TempDir dir;
    const RngStreams rngs(seed);
    RunContext ctx(env, rngs, EvaluationSettings{20, 1}, dir.path(), nullptr);
    ctx.set_environment_factory([&] { return std::make_unique<decltype(env)>(model); });
    nfq.run(ctx);
    ctx.finish();
    const auto [value, optimum] =
        testing::policy_and_optimum(nfq.network(), *model, 0.95, [&](int s, std::span<float> out) {
          out[0] = static_cast<float>(model->row_of(s));
          out[1] = static_cast<float>(model->col_of(s));
        });
    EXPECT_NEAR(value, optimum, 0.02 * optimum) << "seed " << seed;
  }
}

}  // namespace
}  // namespace marl::rl
