// DQN against value iteration's optimum, determinism, and its curve.
#include "rl/dqn.hpp"

#include <gtest/gtest.h>

#include <cmath>
#include <map>
#include <sstream>

#include "envs/gridworld.hpp"
#include "envs/pst.hpp"
#include "envs/rendezvous.hpp"
#include "nn/serialization.hpp"
#include "nn/topology.hpp"
#include "test_support.hpp"

namespace marl::rl {
namespace {

using namespace marl::envs;  // the domains the learners are tested on

DqnDef small_dqn() {
  DqnDef def;
  def.gamma = 0.95;
  def.total_steps = 30000;
  def.learning_starts = 500;
  def.epsilon.decay_steps = 5000;
  def.batch_size = 64;
  def.double_dqn = true;
  def.target.tau = 0.01;
  def.optimizer.learning_rate = 5e-4;
  def.optimizer.decay_steps = 30000;
  def.optimizer.final_learning_rate = 2e-5;
  def.network = nn::parse_network_def(
      "{layers: [{dense: 32, activation: relu}, {dense: 32, activation: relu}]}");
  def.reference.kind = ReferenceDef::Kind::Optimum;
  return def;
}

// DQN with `def` on the textbook grid world from `seed`, its run folder in `dir`: the exact value
// of its greedy policy and V*.
std::pair<double, double> gridworld_run(const DqnDef& def, std::uint64_t seed,
                                        const std::filesystem::path& dir, int threads = 1) {
  auto model = testing::textbook_world();
  GridWorld env(model);
  Dqn dqn(env, def);
  const RngStreams rngs(seed);
  RunContext ctx(env, rngs, EvaluationSettings{100, 1000}, dir, nullptr);
  ctx.set_threads(threads);
  ctx.set_environment_factory([&] { return std::make_unique<decltype(env)>(model); });
  dqn.run(ctx);
  ctx.finish();
  return testing::policy_and_optimum(dqn.network(), *model, 0.95, [&](int s, auto out) {
    out[0] = static_cast<float>(model->row_of(s));
    out[1] = static_cast<float>(model->col_of(s));
  });
}

TEST(Dqn, ReachesTheOptimumOnGridWorld) {
  int reached = 0;
  for (std::uint64_t seed : {0, 1, 2}) {
    testing::TempDir dir;
    const auto [value, optimum] = gridworld_run(small_dqn(), seed, dir.path());
    reached += std::abs(value - optimum) <= 0.02 * std::abs(optimum);
    EXPECT_NEAR(value, optimum, 0.02 * std::abs(optimum)) << "seed " << seed;
  }
  EXPECT_EQ(reached, 3);
}

// Four copies of the grid world collected together: the same optimum, and the same run (curve
// and network, bit for bit) on one thread and on two; pipelined (acting one round behind the
// updates), the optimum too, another run, and again the same on one thread and on two.
TEST(Dqn, CopiesOfTheEnvironmentReachTheOptimumTheSameOnAnyThreadCount) {
  std::string first[2];
  for (bool pipeline : {false, true}) {
    for (int threads : {1, 2}) {
      DqnDef def = small_dqn();
      def.collection = {4, threads, pipeline};
      testing::TempDir dir;
      const auto [value, optimum] = gridworld_run(def, 0, dir.path(), threads);
      EXPECT_NEAR(value, optimum, 0.02 * std::abs(optimum)) << threads << " threads";
      const std::string curve = testing::read_text(dir.path() / "curves.csv");
      ASSERT_NE(curve.find("\n30000,"), std::string::npos) << "a curve to the last step";
      const std::string bytes = curve + testing::read_text(dir.path() / "model.bin");
      if (threads == 1) {
        first[pipeline] = bytes;
      } else {
        EXPECT_EQ(bytes, first[pipeline]) << "pipeline " << pipeline;
      }
    }
  }
  EXPECT_NE(first[0], first[1]);
}

// The short Rendezvous setting of configs/dqn_rendezvous.yaml: a network of 12% of the tabular
// parameter count reaches the optimum within 0.02 and stays there, on both seeds.
TEST(Dqn, ReachesTheOptimumOnTwoAgentRendezvous) {
  auto model = std::make_shared<const RendezvousModel>(
      load_grid_map(testing::source_dir() / "configs/maps/rendezvous5x5.txt",
                    GridMapOptions{.several_starts = true}),
      RendezvousDef{});
  for (std::uint64_t seed : {0, 1}) {
    Rendezvous env(model);
    DqnDef def;
    def.gamma = 0.95;
    def.total_steps = 40000;
    def.learning_starts = 1000;
    def.double_dqn = true;
    def.target.tau = 0.01;
    def.optimizer.learning_rate = 1e-3;
    def.optimizer.decay_steps = 40000;
    def.optimizer.final_learning_rate = 2e-5;
    def.network = nn::parse_network_def(
        "{layers: [{dense: 32, activation: relu}, {dense: 24, activation: relu}]}");
    def.reference.kind = ReferenceDef::Kind::Optimum;
    def.reference.tolerance = 0.02;
    Dqn dqn(env, def);
    EXPECT_LE(dqn.network().num_params(), 0.15 * model->num_states() * model->num_actions());
    testing::TempDir dir;
    const RngStreams rngs(seed);
    RunContext ctx(env, rngs, EvaluationSettings{50, 1000}, dir.path(), nullptr);
    ctx.set_environment_factory([&] { return std::make_unique<decltype(env)>(model); });
    dqn.run(ctx);
    ctx.finish();
    const std::string summary = ctx.metrics().dump();
    EXPECT_EQ(summary.find("not converged"), std::string::npos) << summary;
    Rendezvous probe(model);
    const auto [value, optimum] =
        testing::policy_and_optimum(dqn.network(), *model, 0.95, [&](int s, std::span<float> out) {
          probe.set_tabular_state(s);
          probe.state(out);
        });
    EXPECT_NEAR(optimum, 0.3277, 1e-4);
    EXPECT_NEAR(value, optimum, 0.02) << "seed " << seed;
  }
}

// The curve has every column the issue names; epsilon follows its linear or exponential
// schedule, there is no loss before learning_starts, beta anneals to 1 and stays there (and is
// NaN without prioritized replay).
TEST(Dqn, CurveColumnsAndSchedules) {
  auto model = testing::textbook_world();
  for (const bool exponential : {false, true}) {
    GridWorld env(model);
    DqnDef def = small_dqn();
    def.total_steps = 3000;
    def.learning_starts = 1200;
    def.epsilon.start = 1.0;
    def.epsilon.end = 0.05;
    def.epsilon.decay_steps = 2000;
    def.epsilon.exponential = exponential;
    def.replay.prioritized = exponential;  // one run of each replay
    def.replay.beta0 = 0.4;
    def.replay.beta_steps = 1000;  // updates: from step 1200 on, beta reaches 1 at step 2200
    def.optimizer.decay_steps = 0;
    def.optimizer.final_learning_rate = 0;
    Dqn dqn(env, def);
    testing::TempDir dir;
    const RngStreams rngs(0);
    RunContext ctx(env, rngs, EvaluationSettings{5, 500}, dir.path(), nullptr);
    ctx.set_environment_factory([&] { return std::make_unique<decltype(env)>(model); });
    dqn.run(ctx);
    ctx.finish();
    const auto rows = testing::read_curve(dir.path() / "curves.csv");
    ASSERT_EQ(rows.size(), 6u);
    for (const char* column :
         {"step", "episode", "eval_return_mean", "eval_return_std", "train_return", "loss",
          "epsilon", "td_error_abs_mean", "q_mean", "beta", "policy_value"}) {
      EXPECT_EQ(rows[0].count(column), 1u) << column;
    }
    for (const auto& r : rows) {
      const double step = r.at("step"), progress = std::min(1.0, step / 2000);
      const double eps = exponential ? std::pow(0.05, progress) : 1.0 - 0.95 * progress;
      EXPECT_NEAR(r.at("epsilon"), eps, 1e-12) << "step " << step;
      EXPECT_EQ(std::isnan(r.at("loss")), step < 1200) << "step " << step;
      if (exponential) {
        const double updates = std::max(0.0, step - 1200 + 1);
        EXPECT_NEAR(r.at("beta"), std::min(1.0, 0.4 + 0.6 * updates / 1000), 1e-12) << step;
      } else {
        EXPECT_TRUE(std::isnan(r.at("beta")));
      }
      EXPECT_TRUE(std::isfinite(r.at("policy_value")));
    }
  }
}

// Every update makes `epochs` gradient passes over its minibatch, one every train_frequency
// steps from learning_starts on: the saved optimizer counts (3000 - 1000) / 2 + 1 updates x 3.
TEST(Dqn, EpochsAndTrainFrequencyCountGradientSteps) {
  auto model = testing::textbook_world();
  GridWorld env(model);
  DqnDef def = small_dqn();
  def.total_steps = 3000;
  def.learning_starts = 1000;
  def.train_frequency = 2;
  def.epochs = 3;
  Dqn dqn(env, def);
  testing::TempDir dir;
  const RngStreams rngs(0);
  RunContext ctx(env, rngs, EvaluationSettings{2, 1000}, dir.path(), nullptr);
  ctx.set_environment_factory([&] { return std::make_unique<decltype(env)>(model); });
  dqn.run(ctx);
  ctx.finish();
  nn::Network<float> net(def.network, nn::Shape{2, 1, 1}, 5);
  nn::Optimizer<float> opt(def.optimizer, net.num_params());
  nn::load_network(dir.path() / "model.bin", net, &opt);
  EXPECT_EQ(opt.steps(), 3 * ((3000 - 1000) / 2 + 1));
}

// Evaluations run on their own environment: training (its episodes, updates and the model it
// saves) is the same whether it is evaluated every 7 steps or only at the end, and the training
// episode goes on across an evaluation.
TEST(Dqn, EvaluationsDoNotDisturbTraining) {
  auto model = testing::textbook_world();
  std::vector<std::string> models, last_rows;
  for (int every : {7, 2000}) {
    GridWorld env(model);
    DqnDef def = small_dqn();
    def.total_steps = 2000;
    Dqn dqn(env, def);
    testing::TempDir dir;
    const RngStreams rngs(3);
    RunContext ctx(env, rngs, EvaluationSettings{3, every}, dir.path(), nullptr);
    ctx.set_environment_factory([&] { return std::make_unique<GridWorld>(model); });
    dqn.run(ctx);
    ctx.finish();
    models.push_back(testing::read_text(dir.path() / "model.bin"));
    const std::string curve = testing::read_text(dir.path() / "curves.csv");
    std::istringstream last_row(curve.substr(curve.rfind('\n', curve.size() - 2) + 1));
    std::vector<std::string> cells;
    for (std::string cell; std::getline(last_row, cell, ',');) cells.push_back(cell);
    ASSERT_GE(cells.size(), 5u);
    // step, episode and train_return of the final row
    last_rows.push_back(cells[0] + " " + cells[1] + " " + cells[4]);
    if (every == 7) {
      EXPECT_GT(std::stoll(cells[1]), 20) << "episodes were cut short";
    }
  }
  EXPECT_EQ(last_rows[0], last_rows[1]);
  EXPECT_TRUE(models[0] == models[1]) << "evaluating changed what was trained";
}

// The other target and loss variants learn too: hard target copies without double DQN and
// squared error, and Polyak targets with double DQN, Huber loss, gradient clipping and one
// update every second step. Both end within 2% of the optimum.
TEST(Dqn, TargetAndLossVariantsReachTheOptimum) {
  auto model = testing::textbook_world();
  for (int variant = 0; variant < 2; ++variant) {
    GridWorld env(model);
    DqnDef def = small_dqn();
    if (variant == 0) {
      def.double_dqn = false;
      def.target.tau = 0;
      def.target.hard_every = 250;
    } else {
      def.loss.kind = nn::LossKind::Huber;
      def.optimizer.clip_norm = 10;
      def.train_frequency = 2;
      def.total_steps = 40000;
      def.optimizer.decay_steps = 20000;
    }
    Dqn dqn(env, def);
    testing::TempDir dir;
    const RngStreams rngs(0);
    RunContext ctx(env, rngs, EvaluationSettings{10, 1000}, dir.path(), nullptr);
    ctx.set_environment_factory([&] { return std::make_unique<decltype(env)>(model); });
    dqn.run(ctx);
    ctx.finish();
    const auto [value, optimum] =
        testing::policy_and_optimum(dqn.network(), *model, 0.95, [&](int s, std::span<float> out) {
          out[0] = static_cast<float>(model->row_of(s));
          out[1] = static_cast<float>(model->col_of(s));
        });
    EXPECT_NEAR(value, optimum, 0.02 * optimum) << "variant " << variant;
  }
}

// PopArt (value_normalization): the networks learn standardised values, the targets' mean and
// sd tracked and both output layers rescaled as they change; the greedy policy still reaches
// the optimum.
TEST(Dqn, ValueNormalisationReachesTheOptimum) {
  DqnDef def = small_dqn();
  def.value_normalization = true;
  testing::TempDir dir;
  const auto [value, optimum] = gridworld_run(def, 0, dir.path());
  EXPECT_NEAR(value, optimum, 0.02 * std::abs(optimum));
}

// Three-step returns (rl/n_step.hpp) from two copies of the grid world, each copy with its own
// window: the optimum, as with one-step targets.
TEST(Dqn, ThreeStepReturnsReachTheOptimum) {
  DqnDef def = small_dqn();
  def.n_step = 3;
  def.collection.copies = 2;
  testing::TempDir dir;
  const auto [value, optimum] = gridworld_run(def, 0, dir.path());
  EXPECT_NEAR(value, optimum, 0.02 * std::abs(optimum));
}

}  // namespace
}  // namespace marl::rl

namespace marl::rl {
namespace {

// PST forbids masked actions: an untrained network's argmax often lands on one, the masked
// greedy never does, and exploration draws uniformly among the valid joint actions.
// Acting for every copy of a round in one forward chooses what one forward per copy chooses,
// masks included (a column's outputs do not depend on the batch).
TEST(QNetwork, GreedyActionsOfABatchAreThoseOfOneAtATime) {
  envs::PstDef def;
  def.agents = 2;
  const auto model = std::make_shared<const envs::PstModel>(def);
  envs::Pst probe(model);
  QNetwork q(probe, nn::parse_network_def("{layers: [{dense: 16, activation: tanh}]}"),
             QInput::State);
  Rng init(4);
  q.net().initialize(init);
  std::vector<std::unique_ptr<envs::Pst>> copies;
  std::vector<const Environment*> envs;
  for (int s = 0; s < model->num_states(); s += 37) {
    if (model->is_terminal(s)) continue;
    copies.push_back(std::make_unique<envs::Pst>(model));
    copies.back()->set_tabular_state(s);
    envs.push_back(copies.back().get());
  }
  std::vector<int> together(envs.size());
  q.greedy_all(envs, together);
  for (std::size_t k = 0; k < envs.size(); ++k) {
    EXPECT_EQ(together[k], q.greedy(*envs[k])) << "copy " << k;
  }
}

TEST(QNetwork, GreedyAndExplorationKeepToTheMasks) {
  envs::PstDef def;
  def.agents = 2;
  const auto model = std::make_shared<const envs::PstModel>(def);
  envs::Pst env(model);
  QNetwork q(env, nn::parse_network_def("{layers: [{dense: 16, activation: tanh}]}"),
             QInput::State);
  Rng init(3);
  q.net().initialize(init);
  int unmasked_invalid = 0;
  std::vector<float> x(static_cast<std::size_t>(q.input_size()));
  nn::Matrix<float> column(q.input_size(), 1);
  for (int s = 0; s < model->num_states(); s += 97) {
    env.set_tabular_state(s);
    if (model->is_terminal(s)) continue;
    ASSERT_TRUE(model->action_valid(s, q.greedy(env))) << s;
    q.encode(env, x);
    std::copy(x.begin(), x.end(), column.data());
    Eigen::Index best = 0;
    q.net().forward(column).col(0).maxCoeff(&best);
    unmasked_invalid += model->action_valid(s, static_cast<int>(best)) ? 0 : 1;
  }
  EXPECT_GT(unmasked_invalid, 10);  // the masks matter here
  // At base with full fuel each UAV may loiter or advance: 4 valid joint actions of 9.
  env.set_tabular_state(model->initial_distribution().front().first);
  Rng rng(5);
  std::map<int, int> counts;
  for (int i = 0; i < 4000; ++i) ++counts[q.random_valid(env, rng)];
  ASSERT_EQ(counts.size(), 4u);
  for (const auto& [a, n] : counts) {
    EXPECT_TRUE(model->action_valid(env.tabular_state(), a));
    EXPECT_NEAR(n, 1000, 4 * std::sqrt(1000 * 0.75));
  }
}

// A short DQN run on two-UAV PST takes no forbidden action (PST::step would refuse it) and its
// greedy policy beats staying at base (worth 0) by far.
TEST(Dqn, KeepsToTheMasksOnPst) {
  envs::PstDef pst;
  pst.agents = 2;
  const auto model = std::make_shared<const envs::PstModel>(pst);
  envs::Pst env(model);
  DqnDef def;
  def.gamma = 0.9;
  def.total_steps = 20000;
  def.epsilon.decay_steps = 10000;
  def.double_dqn = true;
  def.target.tau = 0.01;
  def.optimizer.learning_rate = 5e-4;
  def.network = nn::parse_network_def(
      "{layers: [{dense: 64, activation: relu}, {dense: 64, activation: relu}]}");
  def.reference.kind = ReferenceDef::Kind::Optimum;
  Dqn dqn(env, def);
  testing::TempDir dir;
  const RngStreams rngs(0);
  RunContext ctx(env, rngs, EvaluationSettings{5, 10000}, dir.path(), nullptr);
  ctx.set_environment_factory([&] { return std::make_unique<envs::Pst>(model); });
  ASSERT_NO_THROW(dqn.run(ctx));
  ctx.finish();
  EXPECT_NEAR(testing::metric(ctx, "optimal_value"), 61.2288, 1e-4);
  EXPECT_GT(testing::metric(ctx, "policy_value"), 20.0);
}

}  // namespace
}  // namespace marl::rl
