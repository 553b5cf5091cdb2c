#include "rl/nfq.hpp"

#include <gtest/gtest.h>

#include <cmath>
#include <iostream>

#include "envs/gridworld.hpp"
#include "nn/topology.hpp"
#include "test_support.hpp"

namespace marl::rl {
namespace {

using namespace marl::envs;  // the domains the learners are tested on

// One run of configs/nfq_gridworld.yaml's learner on the textbook world with `copies` copies
// (on `threads` threads) in `dir`: the exact value of its greedy policy and the optimum.
std::pair<double, double> gridworld_run(std::uint64_t seed, int copies, int threads,
                                        const std::filesystem::path& dir) {
  auto model = testing::textbook_world();
  GridWorld env(model);
  NfqDef def;
  def.gamma = 0.95;
  def.collection = {copies, threads};
  def.network = nn::parse_network_def(
      "{layers: [{dense: 32, activation: relu}, {dense: 32, activation: relu}]}");
  Nfq nfq(env, def);
  const RngStreams rngs(seed);
  RunContext ctx(env, rngs, EvaluationSettings{20, 1}, dir, nullptr);
  ctx.set_environment_factory([&] { return std::make_unique<decltype(env)>(model); });
  nfq.run(ctx);
  ctx.finish();
  return testing::policy_and_optimum(nfq.network(), *model, 0.95, [&](int s, std::span<float> out) {
    out[0] = static_cast<float>(model->row_of(s));
    out[1] = static_cast<float>(model->col_of(s));
  });
}

// Judged over six seeds, as the network TBVI test is: a network learner's trajectory follows
// the last bits of its products, which differ between processor levels (docs/design.md, "Builds
// and determinism"), so one seed's outcome is luck. Here four of six reach it (within 2%); the
// others stop at a policy a step or two longer. A broken learner reaches none.
TEST(Nfq, ReachesTheOptimumOnGridWorld) {
  int near = 0;
  for (std::uint64_t seed = 0; seed < 6; ++seed) {
    testing::TempDir dir;
    const auto [value, optimum] = gridworld_run(seed, 1, 1, dir.path());
    const bool at_optimum = std::abs(value - optimum) <= 0.02 * optimum;
    near += at_optimum ? 1 : 0;
    std::cout << "seed " << seed << ": " << value << " against the optimum " << optimum
              << (at_optimum ? "" : " (more than 2% off)") << "\n";
  }
  EXPECT_GE(near, 4) << "of 6 seeds within 2% of the optimum";
}

// Each round's episodes three at a time on three copies: as often at the optimum, and the same
// run, curve and network bit for bit, on one thread and on two.
TEST(Nfq, CopiesOfTheEnvironmentReachTheOptimumTheSameOnAnyThreadCount) {
  const auto bytes = [](const std::filesystem::path& dir) {
    return testing::read_text(dir / "curves.csv") + testing::read_text(dir / "model.bin");
  };
  testing::TempDir one, two;
  gridworld_run(0, 3, 1, one.path());
  gridworld_run(0, 3, 2, two.path());
  EXPECT_EQ(bytes(two.path()), bytes(one.path()));
  int near = 0;
  for (std::uint64_t seed = 0; seed < 6; ++seed) {
    testing::TempDir dir;
    const auto [value, optimum] = gridworld_run(seed, 3, 2, dir.path());
    near += std::abs(value - optimum) <= 0.02 * optimum ? 1 : 0;
  }
  EXPECT_GE(near, 4) << "of 6 seeds within 2% of the optimum";
}

}  // namespace
}  // namespace marl::rl
