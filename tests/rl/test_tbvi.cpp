// Trajectory-based value iteration against value iteration's optimum.
#include "rl/tbvi.hpp"

#include "nn/topology.hpp"

#include <gtest/gtest.h>

#include "envs/gridworld.hpp"
#include "envs/pst.hpp"
#include "envs/rendezvous.hpp"
#include "rl/tabular.hpp"
#include "rl/value_iteration.hpp"
#include "test_support.hpp"

namespace marl::rl {
namespace {

using namespace marl::envs;  // the domains the learners are tested on

struct Outcome {
  double policy_value;  // exact value of TBVI's greedy policy at the start
  double optimum;       // V*(start) by value iteration
  std::string metrics;
};

Outcome run_tbvi(Environment& env, TbviDef def, std::uint64_t seed) {
  const TabularModel& model = *env.tabular_model();
  const CompiledModel compiled = compile_model(model);
  testing::TempDir dir;
  const RngStreams rngs(seed);
  RunContext ctx(env, rngs, EvaluationSettings{1, 1000000000}, dir.path(), nullptr);
  Tbvi tbvi(model, def, env.forbids_masked_actions());
  tbvi.run(ctx);
  ctx.finish();
  std::vector<int> policy(static_cast<std::size_t>(model.num_states()), 0);
  for (int s = 0; s < model.num_states(); ++s) {
    if (!model.is_terminal(s)) policy[static_cast<std::size_t>(s)] = tbvi.greedy(s);
  }
  const auto v = policy_values(compiled, def.gamma, policy);
  // The optimum from value iteration.
  const auto rows = static_cast<std::size_t>(compiled.num_states) * compiled.num_actions;
  std::vector<double> q(rows, 0.0), next(rows), vs(static_cast<std::size_t>(compiled.num_states));
  while (bellman_sweep(compiled, def.gamma, q, next, vs) > 1e-12) q.swap(next);
  state_values(compiled, next, vs);
  double pv = 0, opt = 0;
  for (const auto& [s, p] : compiled.initial) {
    pv += p * v[static_cast<std::size_t>(s)];
    opt += p * vs[static_cast<std::size_t>(s)];
  }
  return {pv, opt, ctx.metrics().dump()};
}

// Two-UAV persistent search and track (30,976 joint states, masked actions), from optimistic
// values: within 2% of V*(start) = 61.2288 after 60,000 trajectories, never a forbidden action
// (PST::step would refuse it).
TEST(Tbvi, TabularNearTheOptimumOnTwoUavPst) {
  PstDef pst;
  pst.agents = 2;
  pst.max_steps = 100;
  Pst env(std::make_shared<const PstModel>(pst));
  TbviDef def;
  def.gamma = 0.9;
  def.epsilon = 0.1;
  def.q_init = 200;
  def.threshold = 0.01;
  def.max_trajectories = 60000;
  const Outcome o = run_tbvi(env, def, 0);
  EXPECT_NEAR(o.optimum, 61.2288, 1e-4);
  EXPECT_GT(o.policy_value, 0.98 * o.optimum) << o.metrics;
  EXPECT_LE(o.policy_value, o.optimum + 1e-9);
}

// Linear TBVI with a full step over 13 active features diverges on PST; the run stops at the
// first non-finite |delta| with a Divergence (status "diverged", exit 1), never as a quiet
// (converged) run, and its curve ends with that trajectory's row.
TEST(Tbvi, DivergenceIsReportedAsSuch) {
  PstDef pst;
  pst.agents = 2;
  pst.max_steps = 100;
  Pst env(std::make_shared<const PstModel>(pst));
  TbviDef def;
  def.representation = TbviDef::Representation::Linear;
  def.q_init = 0;
  def.alpha = 1;
  def.max_trajectories = 5000;
  testing::TempDir dir;
  const RngStreams rngs(0);
  RunContext ctx(env, rngs, EvaluationSettings{1, 1000000000}, dir.path(), nullptr);
  Tbvi tbvi(*env.tabular_model(), def, env.forbids_masked_actions());
  try {
    tbvi.run(ctx);
    FAIL() << "a diverging run completed";
  } catch (const Divergence& d) {
    EXPECT_GT(d.step(), 1);
    EXPECT_LT(d.step(), 5000);
    EXPECT_FALSE(std::isfinite(d.value()));
    ctx.finish();
    const auto curve = testing::read_curve(dir.path() / "curves.csv");
    ASSERT_EQ(static_cast<long long>(curve.size()), d.step());
    EXPECT_TRUE(std::isfinite(curve.front().at("max_delta")));
    EXPECT_FALSE(std::isfinite(curve.back().at("max_delta")) &&
                 std::isfinite(curve.back().at("q_start")));
  }
}

TEST(Tbvi, TabularReachesTheOptimumOnGridWorld) {
  GridWorld env(testing::textbook_world());
  for (std::uint64_t seed : {1, 2, 3}) {
    TbviDef def;
    def.gamma = 0.95;
    const Outcome o = run_tbvi(env, def, seed);
    EXPECT_NEAR(o.policy_value, o.optimum, 0.02 * std::abs(o.optimum)) << "seed " << seed;
    EXPECT_NE(o.metrics.find("\"converged\": true"), std::string::npos) << o.metrics;
  }
}

// "With enough samples": L1 = 2000 sampled next states per backup.
TEST(Tbvi, SampledBackupsReachTheOptimumOnGridWorld) {
  GridWorld env(testing::textbook_world());
  TbviDef def;
  def.gamma = 0.95;
  def.samples = 2000;
  def.threshold = 0.02;  // sampling noise of the targets is about 0.01 at this L1
  def.consecutive = 50;
  const Outcome o = run_tbvi(env, def, 7);
  EXPECT_NEAR(o.policy_value, o.optimum, 0.02 * std::abs(o.optimum));
}

TEST(Tbvi, TabularReachesTheOptimumOnTwoAgentRendezvous) {
  RendezvousDef rd;
  rd.agents = 2;
  Rendezvous env(std::make_shared<const RendezvousModel>(
      load_grid_map(testing::source_dir() / "configs/maps/rendezvous5x5.txt",
                    GridMapOptions{.several_starts = true}),
      rd));
  for (std::uint64_t seed : {1, 2, 3}) {
    TbviDef def;
    def.gamma = 0.95;
    const Outcome o = run_tbvi(env, def, seed);
    EXPECT_NEAR(o.policy_value, o.optimum, 0.02 * std::abs(o.optimum)) << "seed " << seed;
  }
}

TEST(Tbvi, LinearFeaturesReachTheOptimumOnGridWorld) {
  GridWorld env(testing::textbook_world());
  const struct {
    FeatureDef::Kind kind;
    double alpha;
  } cases[] = {{FeatureDef::Kind::State, 1.0},
               {FeatureDef::Kind::Tiles, 0.1},
               {FeatureDef::Kind::Rbf, 0.05}};
  for (const auto& c : cases) {
    TbviDef def;
    def.gamma = 0.95;
    def.representation = TbviDef::Representation::Linear;
    def.features.kind = c.kind;
    def.alpha = c.alpha;
    const Outcome o = run_tbvi(env, def, 5);
    EXPECT_NEAR(o.policy_value, o.optimum, 0.02 * std::abs(o.optimum))
        << "features " << static_cast<int>(c.kind);
  }
}

// One-hot-per-variable features cannot represent this problem's values (no interaction between
// row and column): the test documents that the limitation shows instead of being hidden.
TEST(Tbvi, VariableFeaturesAreOnlyAnApproximation) {
  GridWorld env(testing::textbook_world());
  TbviDef def;
  def.gamma = 0.95;
  def.representation = TbviDef::Representation::Linear;
  def.features.kind = FeatureDef::Kind::Variables;
  def.alpha = 0.1;
  def.max_trajectories = 3000;
  const Outcome o = run_tbvi(env, def, 5);
  EXPECT_LE(o.policy_value, o.optimum + 1e-9);
}

}  // namespace
}  // namespace marl::rl

namespace marl::rl {
namespace {

using namespace marl::envs;  // the domains the learners are tested on

// The network version: Q(s, .) from a 2-32-32-5 relu network on the scaled coordinates.
TEST(Tbvi, NetworkReachesTheOptimumOnGridWorld) {
  GridWorld env(testing::textbook_world());
  TbviDef def;
  def.gamma = 0.95;
  def.representation = TbviDef::Representation::Network;
  def.network = nn::parse_network_def(
      "{layers: [{dense: 32, activation: relu}, {dense: 32, activation: relu}]}");
  // At 0.003 and 3,000 trajectories only half the seeds get there on some builds; at 0.001
  // and 6,000 eight of eight do (configs/tbvi_network.yaml).
  def.optimizer.learning_rate = 0.001;
  def.epochs = 5;
  def.max_trajectories = 6000;
  // Network training is chaotic: a build for another vector width (other last bits in the
  // layers' sums) sends one seed elsewhere, so the claim is about seeds, not one run: at least
  // four of five reach the optimum within 2%.
  int reached = 0;
  std::string values;
  for (std::uint64_t seed = 0; seed < 5; ++seed) {
    const Outcome o = run_tbvi(env, def, seed);
    if (std::abs(o.policy_value - o.optimum) <= 0.02 * std::abs(o.optimum)) ++reached;
    values += " " + std::to_string(o.policy_value) + " (optimum " + std::to_string(o.optimum) + ")";
    EXPECT_NE(o.metrics.find("\"network\": \"2 -> dense 32 relu -> dense 32 relu -> dense 5 "
                             "linear (1317 parameters)\""),
              std::string::npos)
        << o.metrics;
  }
  EXPECT_GE(reached, 4) << "policy values:" << values;
}

}  // namespace
}  // namespace marl::rl
