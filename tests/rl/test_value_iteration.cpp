#include "rl/value_iteration.hpp"

#include <gtest/gtest.h>

#include <cmath>
#include <cstring>

#include "core/evaluation.hpp"
#include "envs/blocksworld.hpp"
#include "envs/gridworld.hpp"
#include "rl/tabular.hpp"
#include "test_support.hpp"

namespace marl::rl {
namespace {

using namespace marl::envs;  // the domains the learners are tested on

struct Solved {
  std::shared_ptr<const GridWorldModel> model;
  std::vector<double> v;  // max_a Q per state
  std::vector<int> greedy;
  std::string curves;
};

Solved solve(GridMap map, GridWorldDef def, ValueIterationDef vi, int episodes = 10) {
  Solved out;
  out.model = std::make_shared<const GridWorldModel>(std::move(map), def);
  GridWorld env(out.model);
  testing::TempDir dir;
  const RngStreams rngs(0);
  RunContext ctx(env, rngs, EvaluationSettings{episodes, 1}, dir.path(), nullptr);
  ValueIteration algorithm(*out.model, vi);
  algorithm.run(ctx);
  ctx.finish();
  const auto A = static_cast<std::size_t>(out.model->num_actions());
  for (int s = 0; s < out.model->num_states(); ++s) {
    const double* row = algorithm.q().data() + static_cast<std::size_t>(s) * A;
    out.v.push_back(out.model->is_terminal(s) ? 0.0 : *std::max_element(row, row + A));
    out.greedy.push_back(greedy_action({row, A}));
  }
  out.curves = testing::read_text(dir.path() / "curves.csv");
  return out;
}

GridMap textbook_map() {
  return load_grid_map(testing::source_dir() / "configs/maps/4x3.txt");
}

// Russell & Norvig, AIMA 3rd ed., Figure 17.3: utilities of the 4x3 world with R(s) = -0.04,
// gamma = 1 and the 0.8/0.1/0.1 motion model. Our convention (every step costs -0.04, entering a
// terminal adds +1 or -1) gives the same numbers for the non-terminal states.
TEST(ValueIteration, ReproducesTheTextbookUtilityTable) {
  ValueIterationDef vi;
  vi.gamma = 1.0;
  vi.eta = 1e-12;
  vi.max_iterations = 10000;
  const Solved s = solve(textbook_map(), GridWorldDef{}, vi);
  const struct {
    int row, col;
    double utility;
  } table[] = {{0, 0, 0.812}, {0, 1, 0.868}, {0, 2, 0.918}, {1, 0, 0.762}, {1, 2, 0.660},
               {2, 0, 0.705}, {2, 1, 0.655}, {2, 2, 0.611}, {2, 3, 0.388}};
  for (const auto& cell : table) {
    EXPECT_NEAR(s.v[static_cast<std::size_t>(s.model->state_of(cell.row, cell.col))], cell.utility,
                1e-3)
        << "cell (" << cell.row << ", " << cell.col << ")";
  }
  // The textbook's optimal policy (Figure 17.2): up the left column, then right along the top;
  // from (2,3) the long way round, left, rather than risk the pit.
  auto action_at = [&](int r, int c) {
    return s.greedy[static_cast<std::size_t>(s.model->state_of(r, c))];
  };
  EXPECT_EQ(action_at(2, 0), GridWorldModel::kUp);
  EXPECT_EQ(action_at(1, 0), GridWorldModel::kUp);
  EXPECT_EQ(action_at(0, 0), GridWorldModel::kRight);
  EXPECT_EQ(action_at(0, 1), GridWorldModel::kRight);
  EXPECT_EQ(action_at(0, 2), GridWorldModel::kRight);
  EXPECT_EQ(action_at(1, 2), GridWorldModel::kUp);
  EXPECT_EQ(action_at(2, 3), GridWorldModel::kLeft);
}

// A corridor "start, empty, goal" in one row with slip 0.2 (the perpendicular moves bump the
// walls), solved by hand: V(m) = 0.76 / (1 - 0.2 gamma), V(s) = (-0.04 + 0.8 gamma V(m)) /
// (1 - 0.2 gamma).
TEST(ValueIteration, MatchesTheClosedFormOfACorridor) {
  for (double gamma : {0.5, 0.9, 0.99}) {
    ValueIterationDef vi;
    vi.gamma = gamma;
    vi.eta = 1e-13;
    const Solved s = solve(parse_grid_map("2 0 3\n", "corridor"), GridWorldDef{}, vi);
    const double vm = 0.76 / (1 - 0.2 * gamma);
    const double vs = (-0.04 + 0.8 * gamma * vm) / (1 - 0.2 * gamma);
    EXPECT_NEAR(s.v[static_cast<std::size_t>(s.model->state_of(0, 1))], vm, 1e-11);
    EXPECT_NEAR(s.v[static_cast<std::size_t>(s.model->state_of(0, 0))], vs, 1e-11);
  }
}

// The Bellman operator is a gamma-contraction in the max norm, so successive residuals shrink
// at least by gamma.
TEST(ValueIteration, ResidualContractsByGamma) {
  ValueIterationDef vi;
  vi.gamma = 0.8;
  vi.eta = 1e-9;
  const Solved s = solve(textbook_map(), GridWorldDef{}, vi, 1);
  std::istringstream lines(s.curves);
  std::string line;
  std::getline(lines, line);
  ASSERT_EQ(line.rfind("iteration,backups,model_calls,bellman_residual,", 0), 0u);
  double previous = -1;
  int rows = 0;
  while (std::getline(lines, line)) {
    std::size_t start = 0;
    for (int column = 0; column < 3; ++column) start = line.find(',', start) + 1;
    const double residual = std::stod(line.substr(start, line.find(',', start) - start));
    if (previous >= 0) {
      EXPECT_LE(residual, 0.8 * previous * (1 + 1e-12));
    }
    previous = residual;
    ++rows;
  }
  EXPECT_GT(rows, 10);
  EXPECT_LT(previous, 1e-9);
}

// Monte Carlo check of the whole chain (model, environment, greedy policy): the mean discounted
// return of the greedy policy from the start must agree with V*(start) within 4 standard errors.
TEST(ValueIteration, GreedyPolicyEarnsTheOptimalValue) {
  ValueIterationDef vi;
  vi.gamma = 0.8;
  vi.eta = 1e-12;
  const Solved s = solve(textbook_map(), GridWorldDef{}, vi, 1);
  GridWorld env(s.model);
  Rng rng(99);
  const int n = 20000;
  double sum = 0, sum_sq = 0;
  double r[1];
  for (int e = 0; e < n; ++e) {
    env.reset(rng);
    double g = 0, discount = 1;
    StepStatus st;
    do {
      const int action[] = {s.greedy[static_cast<std::size_t>(env.position())]};
      st = env.step(action, r, rng);
      g += discount * r[0];
      discount *= vi.gamma;
    } while (!st.terminated && !st.truncated);
    sum += g;
    sum_sq += g * g;
  }
  const double mean = sum / n;
  const double se = std::sqrt((sum_sq / n - mean * mean) / n);
  const double v_start = s.v[static_cast<std::size_t>(s.model->start_states()[0])];
  EXPECT_NEAR(mean, v_start, 4 * se) << "standard error " << se;
}

TEST(ValueIteration, ReportsNotConvergedAtTheIterationCap) {
  const auto model = std::make_shared<const GridWorldModel>(textbook_map(), GridWorldDef{});
  GridWorld env(model);
  testing::TempDir dir;
  const RngStreams rngs(0);
  RunContext ctx(env, rngs, EvaluationSettings{5, 1}, dir.path(), nullptr);
  ValueIterationDef vi;
  vi.gamma = 0.99;
  vi.max_iterations = 3;
  ValueIteration algorithm(*model, vi);
  algorithm.run(ctx);
  ctx.finish();
  const std::string metrics = ctx.metrics().dump();
  EXPECT_NE(metrics.find("\"converged\": false"), std::string::npos) << metrics;
  EXPECT_NE(metrics.find("\"iterations\": 3"), std::string::npos) << metrics;
}

// The sweeps split the rows between threads: the values, and so the residual, are the same bits
// for any thread count (five blocks: 468,720 rows, enough for several threads).
TEST(ValueIteration, TheModelCompilesToTheSameBytesOnAnyNumberOfThreads) {
  for (const auto variant : {BlocksWorldDef::Variant::Report, BlocksWorldDef::Variant::Rlpy}) {
    BlocksWorldDef def;
    def.variant = variant;
    def.blocks = variant == BlocksWorldDef::Variant::Report ? 5 : 6;  // 468,720 and 145,836 rows
    const BlocksWorldModel model(def);
    const CompiledModel one = compile_model(model, 1);
    ASSERT_GE(one.row_begin.size(), 65536u) << "small enough to compile on one thread anyway";
    for (const int threads : {2, 3, 7}) {
      const CompiledModel m = compile_model(model, threads);
      EXPECT_EQ(m.row_begin, one.row_begin) << threads;
      EXPECT_EQ(m.next_state, one.next_state) << threads;
      EXPECT_EQ(m.probability, one.probability) << threads;
      EXPECT_EQ(m.expected_reward, one.expected_reward) << threads;
      EXPECT_EQ(m.terminal, one.terminal) << threads;
      EXPECT_EQ(m.valid, one.valid) << threads;
      EXPECT_EQ(m.initial, one.initial) << threads;
    }
  }
}

// A model whose row is not a distribution is refused whichever thread compiles it.
TEST(ValueIteration, ABrokenRowIsReportedFromAnyThread) {
  struct Broken final : TabularModel {
    int num_states() const override { return 40000; }
    int num_actions() const override { return 2; }
    bool is_terminal(int) const override { return false; }
    void transitions(int s, int, std::vector<Transition>& out) const override {
      out.assign(1, {s, s == 31000 ? 0.5 : 1.0, 0.0});
    }
    std::vector<std::pair<int, double>> initial_distribution() const override { return {{0, 1}}; }
    std::vector<std::string> state_columns() const override { return {"s"}; }
    std::vector<std::int64_t> state_coordinates(int s) const override { return {s}; }
    std::string action_name(int a) const override { return std::to_string(a); }
    std::string render_policy(std::span<const int>, std::span<const double>) const override {
      return {};
    }
  };
  for (const int threads : {1, 2, 3}) {
    try {
      compile_model(Broken{}, threads);
      ADD_FAILURE() << "accepted on " << threads << " threads";
    } catch (const std::logic_error& e) {
      EXPECT_NE(std::string(e.what()).find("state 31000, action 0 sum to 0.5"), std::string::npos)
          << e.what();
    }
  }
}

TEST(ValueIteration, SweepsGiveTheSameBitsOnAnyNumberOfThreads) {
  BlocksWorldDef def;
  def.blocks = 5;
  const BlocksWorldModel model(def);
  const CompiledModel m = compile_model(model);
  const auto rows = static_cast<std::size_t>(m.num_states) * m.num_actions;
  std::vector<std::vector<double>> results;
  std::vector<double> residuals;
  for (const int threads : {1, 2, 3, 7}) {
    std::vector<double> q(rows, 0.0), next(rows), v(static_cast<std::size_t>(m.num_states));
    double residual = 0;
    for (int sweep = 0; sweep < 30; ++sweep) {
      residual = bellman_sweep(m, 0.95, q, next, v, threads);
      q.swap(next);
    }
    results.push_back(q);
    residuals.push_back(residual);
  }
  for (std::size_t k = 1; k < results.size(); ++k) {
    EXPECT_EQ(std::memcmp(results[k].data(), results[0].data(), rows * sizeof(double)), 0) << k;
    EXPECT_EQ(residuals[k], residuals[0]) << k;
  }
  EXPECT_GT(residuals[0], 0.0);
}

}  // namespace
}  // namespace marl::rl
