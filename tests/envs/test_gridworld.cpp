#include "envs/gridworld.hpp"

#include <gtest/gtest.h>

#include <cmath>
#include <map>

#include "test_support.hpp"

namespace marl::envs {
namespace {

std::shared_ptr<const GridWorldModel> load_model(const std::string& map_name,
                                                 GridWorldDef def = {}) {
  return std::make_shared<const GridWorldModel>(
      load_grid_map(testing::source_dir() / "configs/maps" / map_name), def);
}

TEST(GridMap, ParsesTheTextbookWorld) {
  const GridMap map = load_grid_map(testing::source_dir() / "configs/maps/4x3.txt");
  ASSERT_EQ(map.rows, 3);
  ASSERT_EQ(map.cols, 4);
  EXPECT_EQ(map.at(0, 3), Cell::Goal);
  EXPECT_EQ(map.at(1, 1), Cell::Blocked);
  EXPECT_EQ(map.at(1, 3), Cell::Pit);
  EXPECT_EQ(map.at(2, 0), Cell::Start);
}

TEST(GridMap, RejectsBadInputWithItsPosition) {
  auto message = [](const std::string& text) {
    try {
      parse_grid_map(text, "m.txt");
    } catch (const InputError& e) {
      return std::string(e.what());
    }
    return std::string("no error");
  };
  EXPECT_EQ(message("0 0\n0 x\n"),
            "m.txt:2:3: error: invalid map cell 'x'; expected 0 (empty), 1 (blocked), 2 (start), "
            "3 (goal) or 4 (pit), a goal or pit optionally with its reward as 3=1.5");
  EXPECT_EQ(message("0 0 0\n0 0\n"),
            "m.txt:2:1: error: row has 2 cells, but the first row (line 1) has 3");
  EXPECT_EQ(message("2 0\n0 2\n"),
            "m.txt:2:3: error: a second start cell; the first is at line 1, column 1");
  EXPECT_EQ(message("# nothing\n\n"), "m.txt: error: the map has no cells");
  EXPECT_EQ(message("0 12\n"),
            "m.txt:1:3: error: invalid map cell '12'; expected 0 (empty), 1 (blocked), 2 "
            "(start), 3 (goal) or 4 (pit), a goal or pit optionally with its reward as 3=1.5");
  EXPECT_EQ(message("2 3=abc\n"), "m.txt:1:3: error: invalid reward 'abc' in map cell '3=abc'");
  EXPECT_EQ(message("2 0=1\n"),
            "m.txt:1:3: error: invalid map cell '0=1'; expected 0 (empty), 1 (blocked), 2 "
            "(start), 3 (goal) or 4 (pit), a goal or pit optionally with its reward as 3=1.5");
  const GridMap rewarded = parse_grid_map("2 3=0.5 4=-2 3\n", "m.txt");
  EXPECT_EQ(rewarded.cell_reward[1], 0.5);
  EXPECT_EQ(rewarded.cell_reward[2], -2.0);
  EXPECT_TRUE(std::isnan(rewarded.cell_reward[3]));
}

// Every row of the explicit model is a probability distribution, for every state and action of
// every shipped map, with and without slip.
TEST(GridWorldModel, EveryTransitionRowSumsToOne) {
  for (const char* map : {"4x3.txt", "4x5.txt"}) {
    for (double slip : {0.0, 0.2, 1.0}) {
      GridWorldDef def;
      def.slip = slip;
      const auto model = load_model(map, def);
      std::vector<Transition> out;
      for (int s = 0; s < model->num_states(); ++s) {
        for (int a = 0; a < model->num_actions(); ++a) {
          model->transitions(s, a, out);
          double total = 0;
          for (const auto& t : out) {
            EXPECT_GT(t.probability, 0.0);
            EXPECT_GE(t.next_state, 0);
            EXPECT_LT(t.next_state, model->num_states());
            total += t.probability;
          }
          EXPECT_NEAR(total, 1.0, 1e-12) << map << " s=" << s << " a=" << a;
        }
      }
    }
  }
}

TEST(GridWorldModel, SlipGoesPerpendicularAndWallsBlock) {
  const auto model = load_model("4x3.txt");
  std::vector<Transition> out;
  // From the start (row 2, col 0) "up": 0.8 to (1,0), 0.1 left bumps the wall (stay), 0.1 right.
  const int start = model->state_of(2, 0);
  model->transitions(start, GridWorldModel::kUp, out);
  std::map<int, double> p;
  for (const auto& t : out) p[t.next_state] += t.probability;
  ASSERT_EQ(p.size(), 3u);
  EXPECT_DOUBLE_EQ(p[model->state_of(1, 0)], 0.8);
  EXPECT_DOUBLE_EQ(p[start], 0.1);
  EXPECT_DOUBLE_EQ(p[model->state_of(2, 1)], 0.1);
  // (0,2) "right" enters the goal with 0.8: reward step + goal.
  model->transitions(model->state_of(0, 2), GridWorldModel::kRight, out);
  for (const auto& t : out) {
    if (t.next_state == model->state_of(0, 3)) {
      EXPECT_DOUBLE_EQ(t.probability, 0.8);
      EXPECT_DOUBLE_EQ(t.reward, -0.04 + 1.0);
    } else {
      EXPECT_DOUBLE_EQ(t.reward, -0.04);
    }
  }
  // "stay" never slips; (2,1) "up" hits the blocked cell with 0.8 and stays.
  model->transitions(model->state_of(2, 1), GridWorldModel::kStay, out);
  ASSERT_EQ(out.size(), 1u);
  EXPECT_EQ(out[0].next_state, model->state_of(2, 1));
  model->transitions(model->state_of(2, 1), GridWorldModel::kUp, out);
  p.clear();
  for (const auto& t : out) p[t.next_state] += t.probability;
  EXPECT_DOUBLE_EQ(p[model->state_of(2, 1)], 0.8);
  // Terminal states are absorbing with reward 0.
  model->transitions(model->state_of(1, 3), GridWorldModel::kLeft, out);
  ASSERT_EQ(out.size(), 1u);
  EXPECT_EQ(out[0].next_state, model->state_of(1, 3));
  EXPECT_EQ(out[0].reward, 0.0);
}

// 0.999 quantile of the chi-square distribution (Wilson-Hilferty approximation).
double chi_square_quantile_999(double dof) {
  const double z = 3.0902;
  const double c = 2.0 / (9.0 * dof);
  return dof * std::pow(1.0 - c + z * std::sqrt(c), 3.0);
}

// The generative step samples the explicit model: from every non-terminal state and every
// action, 3000 steps of the real environment against transitions(), as one pooled Pearson
// chi-square test; the rewards must match the model's exactly.
TEST(GridWorld, StepSamplesTheTabularModel) {
  GridWorldDef def;
  def.random_start = true;  // to place the agent anywhere by rejection
  const auto model = load_model("4x3.txt", def);
  GridWorld env(model);
  Rng rng(11);
  std::vector<Transition> out;
  double rewards[1];
  double chi2 = 0, dof = 0;
  for (int s = 0; s < model->num_states(); ++s) {
    if (model->is_terminal(s)) continue;
    for (int a = 0; a < model->num_actions(); ++a) {
      model->transitions(s, a, out);
      std::map<int, int> counts;
      const int n = 3000;
      for (int i = 0; i < n; ++i) {
        do env.reset(rng);
        while (env.position() != s);
        const int action[] = {a};
        env.step(action, rewards, rng);
        ++counts[env.position()];
        double expected_reward = std::nan("");
        for (const auto& t : out) {
          if (t.next_state == env.position()) expected_reward = t.reward;
        }
        ASSERT_DOUBLE_EQ(rewards[0], expected_reward) << "s=" << s << " a=" << a;
      }
      for (const auto& t : out) {
        const double expected = n * t.probability;
        const double observed = counts[t.next_state];
        chi2 += (observed - expected) * (observed - expected) / expected;
        counts.erase(t.next_state);
      }
      dof += static_cast<double>(out.size()) - 1;
      EXPECT_TRUE(counts.empty()) << "a step from " << s << " reached a state the model lacks";
    }
  }
  ASSERT_GT(dof, 0);
  EXPECT_LT(chi2, chi_square_quantile_999(dof)) << "dof " << dof;
}

TEST(GridWorld, RandomStartIsUniformOverFreeCells) {
  GridWorldDef def;
  def.random_start = true;
  const auto model = load_model("4x3.txt", def);
  ASSERT_EQ(model->start_states().size(), 9u);  // 11 states minus goal and pit
  GridWorld env(model);
  Rng rng(5);
  std::map<int, int> counts;
  const int n = 45000;
  for (int i = 0; i < n; ++i) {
    env.reset(rng);
    ++counts[env.position()];
  }
  double chi2 = 0;
  for (int s : model->start_states()) {
    chi2 += (counts[s] - n / 9.0) * (counts[s] - n / 9.0) / (n / 9.0);
  }
  EXPECT_EQ(counts.size(), 9u);
  EXPECT_LT(chi2, 26.12);  // 8 degrees of freedom, 0.999 quantile
}

TEST(GridWorld, TruncatesAtTheStepCapAndRefusesToStepAfterwards) {
  GridWorldDef def;
  def.max_steps = 5;
  GridWorld env(load_model("4x3.txt", def));
  Rng rng(1);
  env.reset(rng);
  double r[1];
  const int stay[] = {GridWorldModel::kStay};
  for (int i = 0; i < 4; ++i) EXPECT_FALSE(env.step(stay, r, rng).truncated);
  const StepStatus last = env.step(stay, r, rng);
  EXPECT_TRUE(last.truncated);
  EXPECT_FALSE(last.terminated);
  EXPECT_THROW(env.step(stay, r, rng), std::logic_error);
}

// Box2D-style golden hash: 20000 steps of random actions over many episodes, hashing every
// position and reward. Any change to the RNG, the dynamics or the reset logic changes it.
TEST(GridWorld, GoldenTrajectoryHash) {
  GridWorldDef def;
  def.random_start = true;
  GridWorld env(load_model("4x5.txt", def));
  Rng rng(2024);
  std::uint64_t hash = 1469598103934665603ULL;
  auto mix = [&](std::uint64_t x) {
    for (int i = 0; i < 8; ++i) {
      hash ^= (x >> (8 * i)) & 0xff;
      hash *= 1099511628211ULL;
    }
  };
  env.reset(rng);
  double r[1];
  for (int t = 0; t < 20000; ++t) {
    const int action[] = {static_cast<int>(rng.below(5))};
    const StepStatus st = env.step(action, r, rng);
    mix(static_cast<std::uint64_t>(env.position()));
    mix(static_cast<std::uint64_t>(std::llround(r[0] * 1e6)));
    if (st.terminated || st.truncated) env.reset(rng);
  }
  EXPECT_EQ(hash, 9228440521818083428ULL) << "golden hash";
}

}  // namespace
}  // namespace marl::envs
