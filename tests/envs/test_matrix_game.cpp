// The matrix-game domain: game files as published, their exact optima, and bad files refused
// with file, line and column.
#include "envs/matrix_game.hpp"

#include <gtest/gtest.h>

#include <fstream>

#include "core/error.hpp"
#include "rl/exact_policy_value.hpp"
#include "test_support.hpp"

namespace marl::envs {
namespace {

std::shared_ptr<const MatrixGameModel> game(const char* file, int repetitions = 1) {
  return std::make_shared<const MatrixGameModel>(
      load_matrix_game(testing::source_dir() / "configs/games" / file), repetitions);
}

TEST(MatrixGame, ClimbingGameAsPublished) {
  const auto m = game("climbing.yaml");
  ASSERT_EQ(m->num_agents(), 2);
  EXPECT_EQ(m->space().sizes(), (std::vector<int>{3, 3}));
  MatrixGameEnv env(m);
  Rng rng(0);
  // Claus and Boutilier's Table 1, row = agent 0's action, column = agent 1's.
  const double table[3][3] = {{11, -30, 0}, {-30, 7, 6}, {0, 0, 5}};
  std::vector<double> r(2);
  for (int a = 0; a < 3; ++a) {
    for (int b = 0; b < 3; ++b) {
      env.reset(rng);
      const int joint[] = {a, b};
      const StepStatus s = env.step(joint, r, rng);
      EXPECT_TRUE(s.terminated);
      EXPECT_DOUBLE_EQ(r[0] + r[1], table[a][b]);
      EXPECT_DOUBLE_EQ(r[0], r[1]);  // common payoff, split equally
    }
  }
  EXPECT_DOUBLE_EQ(rl::ExactPolicyValue(*m, 0.99).optimal_value(), 11.0);
}

TEST(MatrixGame, TwoStepGameOptimumAndRepetitions) {
  const auto m = game("two_step.yaml");
  // Agent 0 picks 2B (action 1), then (a1, a1) pays 8, discounted once.
  EXPECT_NEAR(rl::ExactPolicyValue(*m, 0.99).optimal_value(), 0.99 * 8, 1e-12);
  MatrixGameEnv env(m);
  Rng rng(0);
  std::vector<double> r(2);
  env.reset(rng);
  const int pick_2b[] = {1, 0};
  EXPECT_FALSE(env.step(pick_2b, r, rng).terminated);
  EXPECT_EQ(env.tabular_state(), 2);
  std::vector<float> obs(3);
  env.observe(1, obs);
  EXPECT_EQ(obs, (std::vector<float>{0, 0, 1}));
  const int coordinate[] = {1, 1};
  EXPECT_TRUE(env.step(coordinate, r, rng).terminated);
  EXPECT_DOUBLE_EQ(r[0] + r[1], 8);
  // Three plays per episode: (repetition, stage) states, optimum 8 (g + g^3 + g^5).
  const auto m3 = game("two_step.yaml", 3);
  EXPECT_EQ(m3->num_states(), 10);
  const double g = 0.9;
  EXPECT_NEAR(rl::ExactPolicyValue(*m3, g).optimal_value(), 8 * (g + g * g * g + std::pow(g, 5)),
              1e-9);
}

void write(const std::filesystem::path& p, const std::string& text) {
  std::ofstream(p) << text;
}

std::string error_of(const std::string& text) {
  testing::TempDir dir;
  const auto file = dir.path() / "g.yaml";
  write(file, text);
  try {
    (void)load_matrix_game(file);
  } catch (const InputError& e) {
    return std::string(e.what()).substr(file.string().size());
  }
  return "no error";
}

TEST(MatrixGame, BadGameFilesNameFileLineAndColumn) {
  EXPECT_EQ(error_of("agents: 2\nstages:\n  - payoff: [[1, 2], [3]]\n"),
            ":3:22: error: stages[0].payoff[1]: expected a list of 2 entries (agent 1's "
            "actions), as in stage 0");
  EXPECT_EQ(error_of("agents: 2\nstages:\n  - payoff: [[1, x], [3, 4]]\n"),
            ":3:18: error: stages[0].payoff[0][1]: expected a finite number, found 'x'");
  EXPECT_EQ(error_of("agents: 2\nstages:\n  - payoff: [[1, 2], [3, 4]]\n    next: 3\n"),
            ":4:11: error: stages[0].next: stage 3 does not exist (the file has 1 stages, "
            "numbered from 0)");
  EXPECT_EQ(error_of("agents: 2\nstage: []\n"),
            ":2:8: error: stage: unknown key; a game file has agents, stages, name and source");
  EXPECT_EQ(error_of("agents: 2\nstages:\n  - payoff: [[[1, 0], [0]], [[0, 1], [1, 0]]]\n"),
            ":3:23: error: stages[0].payoff[0][1]: expected 2 rewards, one per agent, as in "
            "stage 0");
}

// A cycle along `next` is refused at the entry that closes it (it hung every learner and planner:
// a play that never ends), and an acyclic game's episodes are bounded by its longest play.
TEST(MatrixGame, ACycleOfStagesIsRefusedAndTheLongestPlayBoundsAnEpisode) {
  EXPECT_EQ(error_of("agents: 2\nstages:\n  - payoff: [[0, 0], [0, 0]]\n    next: 0\n"),
            ":4:11: error: stages[0].next: the stages 0 -> 0 form a cycle, so a play could never "
            "end; every stage must lead on to a later one or to -1 (a matrix game is finite)");
  EXPECT_EQ(error_of("agents: 2\nstages:\n  - payoff: [[0, 0], [0, 1]]\n    next: 1\n"
                     "  - payoff: [[0, 0], [0, 1]]\n    next: 2\n"
                     "  - payoff: [[1, 0], [0, 0]]\n    next: [[-1, -1], [1, -1]]\n"),
            ":8:23: error: stages[2].next[1][0]: the stages 1 -> 2 -> 1 form a cycle, so a play "
            "could never end; every stage must lead on to a later one or to -1 (a matrix game is "
            "finite)");
  MatrixGame g;
  g.actions = {2, 2};
  g.stages.resize(3);
  for (auto& s : g.stages) {
    s.rewards.assign(8, 0.0);
    s.next.assign(4, -1);
  }
  g.stages[0].next = {1, 2, -1, 2};
  g.stages[1].next = {2, -1, -1, -1};
  EXPECT_TRUE(stage_cycle(g).empty());
  EXPECT_EQ(longest_play(g), 3);  // 0 -> 1 -> 2 -> end
  EXPECT_EQ(MatrixGameModel(g, 4).step_limit(), 12);
  g.stages[2].next[3] = 0;
  EXPECT_EQ(stage_cycle(g), (std::vector<int>{0, 1, 2}));
  EXPECT_THROW(MatrixGameModel(g, 1), std::invalid_argument);
  EXPECT_EQ(game("two_step.yaml", 3)->step_limit(), 6);
  EXPECT_EQ(MatrixGameEnv(game("climbing.yaml")).step_limit(), 1);
}

TEST(MatrixGame, PerAgentRewardsOfAGeneralSumGame) {
  testing::TempDir dir;
  const auto file = dir.path() / "pd.yaml";
  // The prisoner's dilemma: [a_0][a_1] -> [r_0, r_1].
  write(file, "agents: 2\nstages:\n  - payoff: [[[3, 3], [0, 5]], [[5, 0], [1, 1]]]\n");
  MatrixGameEnv env(std::make_shared<const MatrixGameModel>(load_matrix_game(file), 1));
  Rng rng(0);
  std::vector<double> r(2);
  env.reset(rng);
  const int defect_cooperate[] = {1, 0};
  env.step(defect_cooperate, r, rng);
  EXPECT_EQ(r, (std::vector<double>{5, 0}));
}

}  // namespace
}  // namespace marl::envs
