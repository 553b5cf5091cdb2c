// End-to-end tests of the marl-run binary: what a user types and what lands on disk.
#include <gtest/gtest.h>

#include <sys/wait.h>
#include <algorithm>
#include <cstdlib>
#include <filesystem>
#include <fstream>
#include <set>
#include <span>
#include <sstream>
#include <string>
#include <tuple>
#include <vector>

#include "core/foreign_names.hpp"
#include "core/registry.hpp"
#include "core/text.hpp"
#include "sim/vehicle.hpp"
#include "test_support.hpp"

namespace marl {
namespace {

namespace fs = std::filesystem;
using testing::kSanitized;
using testing::MarlRun;
using testing::read_text;
using testing::run_marl;
using testing::source_dir;
using testing::summary_number;
using testing::summary_value;
using testing::TempDir;

fs::path quickstart() {
  return source_dir() / "configs/quickstart.yaml";
}

TEST(Cli, QuickstartWritesEveryResultFile) {
  TempDir cwd;
  const MarlRun r = run_marl(cwd.path(), quickstart().string());
  ASSERT_EQ(r.exit_code, 0) << r.err;
  EXPECT_EQ(r.err, "");
  const fs::path parent = cwd.path() / "results/quickstart";
  ASSERT_TRUE(fs::is_directory(parent));
  const fs::path run_dir = fs::directory_iterator(parent)->path();
  EXPECT_NE(r.out.find("results in results/quickstart/" + run_dir.filename().string()),
            std::string::npos)
      << r.out;
  for (const char* name : {"config.resolved.yaml", "curves.csv", "curves_wall.csv", "summary.json",
                           "values.csv", "policy.txt"}) {
    EXPECT_TRUE(fs::is_regular_file(run_dir / name)) << name;
  }
  for (const auto& entry : fs::directory_iterator(run_dir)) {
    const std::string name = entry.path().filename().string();
    EXPECT_FALSE(name.ends_with(".tmp") || name.ends_with(".partial")) << name;
  }
  const std::string summary = read_text(run_dir / "summary.json");
  EXPECT_NE(summary.find("\"status\": \"completed\""), std::string::npos);
  EXPECT_NE(summary.find("\"converged\": true"), std::string::npos);
  EXPECT_NE(summary.find("\"seed\": 0"), std::string::npos);
  EXPECT_NE(summary.find("\"wall_time_s\""), std::string::npos);
  EXPECT_NE(summary.find("\"commit\""), std::string::npos);
  const std::string curves = read_text(run_dir / "curves.csv");
  EXPECT_EQ(
      curves.substr(0, curves.find('\n')),
      "iteration,backups,model_calls,bellman_residual,q_start,eval_return_mean,eval_return_std,"
      "eval_discounted_return_mean,eval_steps_mean");
  EXPECT_EQ(read_text(run_dir / "values.csv").substr(0, 32), "row,col,value,greedy_action\n0,0,");
}

// Same config and seed: byte-identical curves and values; the resolved config reproduces the
// run; another seed changes the evaluation columns.
TEST(Cli, RunsAreDeterministicAndReproducibleFromTheResolvedConfig) {
  TempDir cwd;
  const std::string config = quickstart().string();
  ASSERT_EQ(run_marl(cwd.path(), config + " --quiet --out a").exit_code, 0);
  ASSERT_EQ(run_marl(cwd.path(), config + " --quiet --out b").exit_code, 0);
  ASSERT_EQ(run_marl(cwd.path(), "a/config.resolved.yaml --quiet --out c").exit_code, 0);
  ASSERT_EQ(run_marl(cwd.path(), config + " --quiet --seed 1 --out d").exit_code, 0);
  const fs::path d = cwd.path();
  const std::string curves = read_text(d / "a/curves.csv");
  ASSERT_GT(curves.size(), 100u);
  EXPECT_EQ(curves, read_text(d / "b/curves.csv"));
  EXPECT_EQ(curves, read_text(d / "c/curves.csv"));
  EXPECT_EQ(read_text(d / "a/values.csv"), read_text(d / "b/values.csv"));
  EXPECT_EQ(read_text(d / "a/config.resolved.yaml"), read_text(d / "c/config.resolved.yaml"));
  EXPECT_NE(curves, read_text(d / "d/curves.csv"));
  // The model-based columns do not depend on the seed, only the evaluation columns do.
  EXPECT_EQ(read_text(d / "a/values.csv"), read_text(d / "d/values.csv"));
}

// A network-based planner too: byte-identical curves and model file for one seed, and the
// resolved config (with its network and optimizer sections) reproduces them.
TEST(Cli, NetworkRunsAreDeterministic) {
  TempDir cwd;
  const std::string config = (source_dir() / "configs/tbvi_network.yaml").string();
  const std::string fast = " --quiet algorithm.max_trajectories=200 evaluation.every=50";
  ASSERT_EQ(run_marl(cwd.path(), config + fast + " --out a").exit_code, 0);
  ASSERT_EQ(run_marl(cwd.path(), config + fast + " --out b").exit_code, 0);
  ASSERT_EQ(run_marl(cwd.path(), "a/config.resolved.yaml --quiet --out c").exit_code, 0);
  const fs::path d = cwd.path();
  EXPECT_EQ(read_text(d / "a/curves.csv"), read_text(d / "b/curves.csv"));
  EXPECT_EQ(read_text(d / "a/curves.csv"), read_text(d / "c/curves.csv"));
  EXPECT_EQ(read_text(d / "a/model.bin"), read_text(d / "b/model.bin"));
  EXPECT_EQ(read_text(d / "a/model.bin"), read_text(d / "c/model.bin"));
  const std::string resolved = read_text(d / "a/config.resolved.yaml");
  EXPECT_NE(resolved.find("network:\n  layers:\n    - {dense: 32, activation: relu"),
            std::string::npos)
      << resolved;
  EXPECT_NE(resolved.find("optimizer:\n  type: adam"), std::string::npos) << resolved;
  const std::string summary = read_text(d / "a/summary.json");
  EXPECT_NE(summary.find("\"network_input\": \"2\""), std::string::npos) << summary;
  EXPECT_NE(summary.find("\"parameters\": 1317"), std::string::npos) << summary;
}

// DQN: the same seed gives the same curves and model; eval of the saved model repeats the run's
// last evaluation exactly; eval refuses folders without a run or a model.
TEST(Cli, DqnIsDeterministicAndEvalReproducesTheLastEvaluation) {
  TempDir cwd;
  const std::string config = (source_dir() / "configs/dqn_gridworld.yaml").string();
  const std::string fast = " --quiet algorithm.total_steps=3000 evaluation.every=1000";
  ASSERT_EQ(run_marl(cwd.path(), config + fast + " --out a").exit_code, 0);
  ASSERT_EQ(run_marl(cwd.path(), config + fast + " --out b").exit_code, 0);
  const fs::path d = cwd.path();
  EXPECT_EQ(read_text(d / "a/curves.csv"), read_text(d / "b/curves.csv"));
  EXPECT_EQ(read_text(d / "a/model.bin"), read_text(d / "b/model.bin"));
  const std::string last = summary_value(d / "a", "metrics.eval_return_mean");
  ASSERT_NE(last, "");
  const MarlRun eval = run_marl(cwd.path(), "eval a");
  ASSERT_EQ(eval.exit_code, 0) << eval.err;
  EXPECT_EQ(eval.out.rfind("eval: greedy return " + last + " +- ", 0), 0u)
      << eval.out << " vs " << last;
  // eval.json holds the same evaluation as the run's last, under summary.json's names.
  for (const char* key :
       {"return_mean", "return_std", "discounted_return_mean", "episodes", "terminated_fraction"}) {
    EXPECT_EQ(testing::json_value(d / "a/eval.json", key),
              summary_value(d / "a", std::string("metrics.eval_") + key))
        << key << "\n"
        << read_text(d / "a/eval.json");
  }
  const MarlRun other = run_marl(cwd.path(), "eval a --episodes 3");
  EXPECT_NE(other.out.find("over 3 episodes"), std::string::npos) << other.out;
  const MarlRun no_run = run_marl(cwd.path(), "eval nowhere");
  EXPECT_EQ(no_run.exit_code, 2);
  EXPECT_EQ(no_run.err, "nowhere: error: not a run folder (it has no config.resolved.yaml)\n");
  // A tabular run replays the greedy policy of its values.csv, and repeats its evaluation too.
  ASSERT_EQ(run_marl(cwd.path(), quickstart().string() + " --quiet --out vi").exit_code, 0);
  const std::string vi_summary = read_text(d / "vi/summary.json");
  const auto vi_at = vi_summary.find("\"eval_return_mean\": ");
  const std::string vi_last =
      vi_summary.substr(vi_at + 20, vi_summary.find(',', vi_at) - vi_at - 20);
  const MarlRun vi = run_marl(cwd.path(), "eval vi");
  ASSERT_EQ(vi.exit_code, 0) << vi.err;
  EXPECT_EQ(vi.out.rfind("eval: greedy return " + vi_last + " +- ", 0), 0u) << vi.out;
  fs::remove(d / "vi/values.csv");
  const MarlRun no_model = run_marl(cwd.path(), "eval vi");
  EXPECT_EQ(no_model.exit_code, 2);
  EXPECT_EQ(no_model.err, "vi/values.csv: error: the run wrote this file, and it is gone\n");
}

// Every team learner through the command line: same seed, same bytes; eval of the saved
// decentralized policy repeats the run's last evaluation; the video is made after the run.
TEST(Cli, TeamLearnersAreDeterministicAndReplayTheirSavedPolicy) {
  TempDir cwd;
  const fs::path d = cwd.path();
  const std::string team = (source_dir() / "configs/team_rendezvous.yaml").string();
  const std::string pg = (source_dir() / "configs/pg_rendezvous.yaml").string();
  const std::vector<std::pair<std::string, std::string>> runs = {
      {"iql", team + " algorithm.type=iql"},
      {"vdn", team + " observation.history=2"},
      {"vdn-state-value", team + " algorithm.state_value=16"},
      {"qmix", team + " algorithm.type=qmix replay.prioritized=true"},
      {"cw_qmix", team + " algorithm.type=cw_qmix algorithm.central_hidden=32"},
      {"pg", pg},
      {"pgc", pg + " algorithm.execution=centralized"}};
  // Under the sanitizers, half as long: every learner still updates 500 times after its
  // learning_starts of 1000 steps (team) and the actor-critic runs several rollouts.
  const std::string fast = kSanitized ? " --quiet algorithm.total_steps=1500 evaluation.every=500 "
                                        "evaluation.episodes=20"
                                      : " --quiet algorithm.total_steps=3000 evaluation.every=1000 "
                                        "evaluation.episodes=20";
  for (const auto& [name, args] : runs) {
    ASSERT_EQ(run_marl(d, args + fast + " evaluation.video=true --out " + name).exit_code, 0)
        << name;
    ASSERT_EQ(run_marl(d, args + fast + " --out " + name + "2").exit_code, 0) << name;
    EXPECT_EQ(read_text(d / name / "curves.csv"), read_text(d / (name + "2") / "curves.csv"))
        << name;
    EXPECT_EQ(read_text(d / name / "model.bin"), read_text(d / (name + "2") / "model.bin")) << name;
    EXPECT_EQ(read_text(d / name / "evaluation.avi").substr(0, 4), "RIFF") << name;
    const std::string summary = read_text(d / name / "summary.json");
    EXPECT_NE(summary.find("\"eval_return_mean_agent1\": "), std::string::npos) << name;
    const auto at = summary.find("\"eval_return_mean\": ");
    const std::string last = summary.substr(at + 20, summary.find(',', at) - at - 20);
    const MarlRun eval = run_marl(d, "eval " + name);
    ASSERT_EQ(eval.exit_code, 0) << eval.err;
    EXPECT_EQ(eval.out.rfind("eval: greedy return " + last + " +- ", 0), 0u)
        << name << ": " << eval.out << " vs " << last;
  }
}

// VDN with a state value V(s) beside the utilities (trained on the global state, saved as the
// mixer's network; acting is still each agent's own utility): the value iteration optimum on
// two-agent Rendezvous, as without it.
TEST(Cli, VdnWithAStateValueReachesTheOptimum) {
  TempDir cwd;
  const fs::path d = cwd.path();
  const std::string team = (source_dir() / "configs/team_rendezvous.yaml").string();
  ASSERT_EQ(run_marl(d, team + " algorithm.state_value=16 --quiet --out v").exit_code, 0);
  const std::string summary = read_text(d / "v" / "summary.json");
  EXPECT_NE(summary.find("\"converged\": true"), std::string::npos) << summary;
  EXPECT_NE(summary.find("\"mixer_parameters\": 97"), std::string::npos) << summary;
  EXPECT_TRUE(fs::exists(d / "v" / "mixer0.bin"));
}

// Lambda-returns (td_lambda) of feed-forward utilities: chunks of episodes replayed for their
// returns, with no recurrent state; the greedy team still acts on its observations alone, so
// its exact value is judged against value iteration's optimum on two-agent Rendezvous. VDN's
// rewards are a thousandfold (-40 a step, 1000 a meeting; V* = -431.9), with PopArt on the
// chunks' targets (value_normalization): within 5% of V* with it (3.3% on this seed), 13%
// short without.
TEST(Cli, LambdaReturnsOfFeedForwardUtilitiesReachTheOptimum) {
  TempDir cwd;
  const fs::path d = cwd.path();
  const std::string team = (source_dir() / "configs/team_rendezvous.yaml").string();
  for (const char* type : {"iql", "vdn", "qmix"}) {
    const bool scaled = std::string(type) == "vdn";
    ASSERT_EQ(run_marl(d, team + " algorithm.type=" + type +
                              " algorithm.td_lambda=0.5 algorithm.sequence_length=8 "
                              "algorithm.batch_size=4 --quiet --out " +
                              type +
                              (scaled ? " environment.step_reward=-40 "
                                        "environment.meeting_reward=1000 "
                                        "algorithm.value_normalization=true"
                                      : ""))
                  .exit_code,
              0);
    const fs::path run = d / type;
    const double v_star = summary_number(run, "metrics.optimal_value");
    if (!scaled) {
      EXPECT_EQ(summary_value(run, "metrics.converged"), "true") << type;
    }
    EXPECT_LT(std::abs(summary_number(run, "metrics.policy_value") - v_star),
              0.05 * std::abs(v_star))
        << type;
  }
}

// Weighted QMIX is its weighting: with weight 1 (every transition weighing fully) each learner
// is QMIX bootstrapping from its unrestricted Q*^, and settles for 0 on the non-monotonic game
// where it finds 8 with the default 0.1 (tests/marl/test_team_q_learner.cpp).
TEST(Cli, WeightedQmixWithoutItsWeightingMissesTheNonmonotonicOptimum) {
  TempDir cwd;
  const fs::path d = cwd.path();
  const std::string game = (source_dir() / "configs/nonmonotonic.yaml").string();
  for (const char* type : {"cw_qmix", "ow_qmix"}) {
    for (const char* weight : {"1", "0.1"}) {
      const std::string out = std::string(type) + "-" + weight;
      // Q*^ of 32 units: the default 256 gives the same outcome and takes ten times as long
      // under the sanitizers.
      ASSERT_EQ(run_marl(d, game +
                                " algorithm.total_steps=2000 algorithm.central_hidden=32 "
                                "algorithm.type=" +
                                type + " algorithm.weight=" + weight + " --quiet --out " + out)
                    .exit_code,
                0);
      const std::string summary = read_text(d / out / "summary.json");
      const bool weighted = std::string(weight) != "1";
      EXPECT_NE(summary.find(weighted ? "\"eval_return_mean\": 8," : "\"eval_return_mean\": 0,"),
                std::string::npos)
          << out << ": " << summary;
    }
  }
}

// Of `seeds` runs of `args` with seeds 0, 1, ... (in folders prefix0, prefix1, ...), how many
// ended with a greedy return of exactly 1 (the T-maze's optimum).
int runs_at_one(const fs::path& d, const std::string& args, int seeds, const std::string& prefix) {
  int at_one = 0;
  for (int seed = 0; seed < seeds; ++seed) {
    const std::string out = prefix + std::to_string(seed);
    EXPECT_EQ(
        run_marl(d, args + " experiment.seed=" + std::to_string(seed) + " --quiet --out " + out)
            .exit_code,
        0)
        << out;
    at_one +=
        read_text(d / out / "summary.json").find("\"eval_return_mean\": 1,") != std::string::npos;
  }
  return at_one;
}

// The last evaluation's return as summary.json writes it.
std::string last_eval_return(const fs::path& run) {
  const std::string value = summary_value(run, "metrics.eval_return_mean");
  return value.empty() ? "(none)" : value;
}

// Each of `refused` (arguments, the message expected) exits 2 with one line naming the key.
void expect_refused(const fs::path& d,
                    std::span<const std::pair<std::string, std::string>> refused) {
  for (const auto& [args, message] : refused) {
    const MarlRun r = run_marl(d, args + " --quiet --out refused");
    EXPECT_EQ(r.exit_code, 2) << args;
    EXPECT_NE(r.err.find(message), std::string::npos) << r.err;
    EXPECT_EQ(std::count(r.err.begin(), r.err.end(), '\n'), 1) << r.err;
  }
}

// `marl-run eval RUN` of a saved model repeats the run's last evaluation.
void expect_eval_repeats(const fs::path& d, const std::string& run) {
  const MarlRun eval = run_marl(d, "eval " + run);
  ASSERT_EQ(eval.exit_code, 0) << eval.err;
  EXPECT_EQ(eval.out.rfind("eval: greedy return " + last_eval_return(d / run) + " +- ", 0), 0u)
      << eval.out;
}

// The T-maze (configs/tmaze_drqn.yaml): drqn's gru carries the cue to the junction and its
// greedy policy earns the optimum, 1, on at least 4 of 5 seeds (5 of 5 on this build); dqn on a
// stack of the last 8 observations cannot see the cue there and guesses on every seed (its
// return over the 50 evaluation episodes is 1 only if it guessed all 50 right).
TEST(Cli, DrqnRemembersTheTMazeCueWhereAStackOfEightFramesGuesses) {
  TempDir cwd;
  // 8,000 steps, two thirds of the config's: the same outcome in less of the suite's time.
  EXPECT_GE(runs_at_one(
                cwd.path(),
                (source_dir() / "configs/tmaze_drqn.yaml").string() + " algorithm.total_steps=8000",
                5, "drqn"),
            4);
  EXPECT_EQ(
      runs_at_one(cwd.path(), (source_dir() / "configs/tmaze_stack.yaml").string(), 3, "stack"), 0);
}

// The team learners with recurrent agents (configs/tmaze_vdn.yaml): VDN's gru utilities earn
// the optimum on at least 4 of 5 seeds (5 of 5 on this build), iql's too on seed 0; without the
// gru VDN guesses.
TEST(Cli, RecurrentTeamLearnersRememberTheTMazeCue) {
  TempDir cwd;
  const fs::path d = cwd.path();
  // 8,000 steps, two thirds of the config's: the same outcome in less of the suite's time.
  const std::string config =
      (source_dir() / "configs/tmaze_vdn.yaml").string() + " algorithm.total_steps=8000";
  EXPECT_GE(runs_at_one(d, config, 5, "vdn"), 4);
  EXPECT_EQ(runs_at_one(d, config + " algorithm.type=iql", 1, "iql"), 1);
  EXPECT_EQ(runs_at_one(d,
                        config + " 'network.layers=[{dense: 32, activation: relu}, {dense: 32, "
                                 "activation: relu}]' algorithm.sequence_length=0",
                        3, "dense"),
            0);
}

// A short run of QMIX with recurrent agents, chunks with burn-in and two copies (every line of
// the recurrent team learner, for the sanitizers): its `eval` repeats its last evaluation; what
// recurrent agents cannot train is refused in one line.
TEST(Cli, RecurrentTeamLearnersEvalAndTheirLimitsAreRefused) {
  TempDir cwd;
  const fs::path d = cwd.path();
  const std::string config = (source_dir() / "configs/tmaze_vdn.yaml").string();
  ASSERT_EQ(run_marl(d, config + " algorithm.type=qmix algorithm.total_steps=1500 "
                                 "algorithm.learning_starts=200 algorithm.sequence_length=6 "
                                 "algorithm.burn_in=4 algorithm.envs=2 algorithm.batch_size=4 "
                                 "evaluation.every=500 evaluation.episodes=5 --quiet --out a")
                .exit_code,
            0);
  expect_eval_repeats(d, "a");
  // Feed-forward utilities on lambda-returns: the same learner with no recurrent state.
  ASSERT_EQ(run_marl(d, config + " 'network.layers=[{dense: 8}]' algorithm.td_lambda=0.8 "
                                 "algorithm.total_steps=1500 algorithm.learning_starts=200 "
                                 "algorithm.sequence_length=6 algorithm.batch_size=4 "
                                 "evaluation.every=500 evaluation.episodes=5 --quiet --out b")
                .exit_code,
            0);
  expect_eval_repeats(d, "b");
  const std::pair<std::string, std::string> refused[] = {
      {config + " algorithm.type=ow_qmix", "Weighted QMIX's unrestricted Q*^ takes single"},
      {config + " algorithm.share_parameters=false",
       "algorithm.share_parameters: recurrent agents train one shared utility network"},
      {config + " 'network.layers=[{dense: 8}]'",
       "algorithm.sequence_length: applies to training on chunks of episodes only"},
      {config + " 'network.layers=[{dense: 8}]' algorithm.td_lambda=0.8 algorithm.burn_in=2",
       "algorithm.burn_in: a feed-forward network has no recurrent state"},
      {config + " 'network.layers=[{dense: 8}]' algorithm.td_lambda=0.8 algorithm.type=ow_qmix",
       "no td_lambda for ow_qmix"},
      {config + " algorithm.td_lambda=0.5 algorithm.n_step=3",
       "algorithm.td_lambda: lambda-returns and n_step returns are two targets"},
  };
  expect_refused(d, refused);
}

// drqn's saved model evaluated by `eval` repeats the run's last evaluation (the gru's state
// reset at each episode's start, as in training); what it cannot train is refused in one line.
TEST(Cli, DrqnEvalReproducesItsLastEvaluationAndItsLimitsAreRefused) {
  TempDir cwd;
  const fs::path d = cwd.path();
  const std::string config = (source_dir() / "configs/tmaze_drqn.yaml").string();
  ASSERT_EQ(run_marl(d, config + " algorithm.total_steps=3000 --quiet --out a").exit_code, 0);
  expect_eval_repeats(d, "a");
  const std::pair<std::string, std::string> refused[] = {
      {(source_dir() / "configs/tmaze_stack.yaml").string() + " 'network.layers=[{gru: 8}]'",
       "network.layers: dqn trains on single steps, so a gru would remember nothing"},
      {config + " 'network.layers=[{dense: 8}]'", "network.layers: drqn's network needs a gru"},
      {config + " algorithm.reference=optimum", "algorithm.reference: a recurrent policy"},
      {config + " replay.prioritized=true", "replay.prioritized: drqn samples its sequences"},
  };
  expect_refused(d, refused);
}

// dqn's lambda-returns (td_lambda: chunks of episodes, Drqn's update without a gru): its greedy
// policy, a function of the state, is judged exactly and reaches value iteration's V* = 0.5011
// on the 3 x 4 grid world within 1% (converged at 23,000 steps here, 22,000 for 1-step dqn; on
// seeds 1 and 2 at 3,000 and 2,000); the saved model evaluates as the run's last evaluation.
// What chunks do not have is refused.
TEST(Cli, DqnLambdaReturnsReachTheOptimumAndTheirLimitsAreRefused) {
  TempDir cwd;
  const fs::path d = cwd.path();
  const std::string config = (source_dir() / "configs/dqn_gridworld.yaml").string() +
                             " algorithm.td_lambda=0.8 algorithm.sequence_length=8 "
                             "algorithm.batch_size=8";
  ASSERT_EQ(run_marl(d, config + " --quiet --out a").exit_code, 0);
  EXPECT_EQ(summary_value(d / "a", "metrics.converged"), "true");
  const double v_star = summary_number(d / "a", "metrics.optimal_value");
  EXPECT_NEAR(v_star, 0.501078, 1e-6);
  EXPECT_LT(std::abs(summary_number(d / "a", "metrics.policy_value") - v_star), 0.01 * v_star);
  expect_eval_repeats(d, "a");
  const std::pair<std::string, std::string> refused[] = {
      {config + " algorithm.epochs=2", "algorithm.epochs: lambda-returns (td_lambda > 0) train"},
      {config + " algorithm.value_normalization=true",
       "algorithm.value_normalization: is for dqn on single transitions"},
      {config + " algorithm.burn_in=2", "algorithm.burn_in: a feed-forward network has no"},
      {config + " algorithm.n_step=3", "algorithm.td_lambda: lambda-returns and n_step returns"},
      {config + " replay.prioritized=true", "replay.prioritized: dqn with td_lambda samples"},
      {(source_dir() / "configs/dqn_gridworld.yaml").string() + " algorithm.sequence_length=8",
       "algorithm.sequence_length: applies to lambda-returns only (td_lambda > 0)"},
  };
  expect_refused(d, refused);
}

// The actor-critic with a gru actor on the T-maze (configs/tmaze_pg.yaml): the greedy policy
// earns the optimum, 1, on at least 4 of 5 seeds (5 of 5 on this build); the same actor without
// the gru guesses on every seed.
TEST(Cli, RecurrentActorCriticRemembersTheTMazeCueAndWithoutItsGruGuesses) {
  TempDir cwd;
  const std::string config = (source_dir() / "configs/tmaze_pg.yaml").string();
  EXPECT_GE(runs_at_one(cwd.path(), config, 5, "gru"), 4);
  EXPECT_EQ(runs_at_one(cwd.path(),
                        config + " 'network.layers=[{dense: 32, activation: relu}, {dense: 32, "
                                 "activation: relu}]'",
                        3, "dense"),
            0);
}

// The update replays what the gru actor did: from each chunk's stored state, restarting at each
// episode's start, the log-probabilities of the actions taken are those of acting, so with a
// learning rate too small to move the parameters no probability ratio leaves [1 - 1e-4,
// 1 + 1e-4] over two epochs of four chunked minibatches (a wrong start state or a missed restart
// moves them by far more); the run's eval repeats its last evaluation with the state reset per
// episode.
TEST(Cli, RecurrentActorCriticReplaysItsRolloutsAsTheyWereActed) {
  TempDir cwd;
  const fs::path d = cwd.path();
  const std::string config = (source_dir() / "configs/tmaze_pg.yaml").string();
  ASSERT_EQ(
      run_marl(d, config + " algorithm.epochs=2 algorithm.minibatches=4 algorithm.clip=0.0001 "
                           "algorithm.envs=3 algorithm.total_steps=6000 evaluation.every=600 "
                           "evaluation.episodes=5 optimizer.learning_rate=1e-12 --quiet --out a")
          .exit_code,
      0);
  const auto rows = testing::read_curve(d / "a/curves.csv");
  ASSERT_EQ(rows.size(), 10u);
  for (const auto& row : rows) EXPECT_EQ(row.at("clip_fraction"), 0.0) << row.at("step");
  ASSERT_EQ(run_marl(d, config + " algorithm.total_steps=8000 --quiet --out b").exit_code, 0);
  expect_eval_repeats(d, "b");
  const MarlRun refused = run_marl(d, config + " algorithm.pipeline=true --quiet --out c");
  EXPECT_EQ(refused.exit_code, 2);
  EXPECT_NE(refused.err.find("algorithm.pipeline: a recurrent actor"), std::string::npos)
      << refused.err;
}

// Reward scaling (rl::RewardScaler) on QMIX, and with PopArt (rl::ValueNormalizer) on the
// actor-critic: the optimum still (8 on the two-step game, V* on two-agent Rendezvous), with the
// scale reached in the summary (1 / sd of the discounted team return: about 0.31 for returns up
// to 8, above 1 for Rendezvous' returns below 1).
TEST(Cli, RewardScalingAndValueNormalisationKeepTheOptimum) {
  TempDir cwd;
  const fs::path d = cwd.path();
  const std::string two_step = (source_dir() / "configs/two_step.yaml").string();
  const std::string pg = (source_dir() / "configs/pg_rendezvous.yaml").string();
  for (const auto& [out, args, scaled_up] : std::vector<std::tuple<std::string, std::string, bool>>{
           {"qmix", two_step + " algorithm.reward_scaling=true", false},
           {"pg", pg + " algorithm.reward_scaling=true algorithm.value_normalization=true",
            true}}) {
    ASSERT_EQ(run_marl(d, args + " --quiet --out " + out).exit_code, 0) << out;
    const std::string summary = read_text(d / out / "summary.json");
    EXPECT_NE(summary.find("\"converged\": true"), std::string::npos) << summary;
    const auto at = summary.find("\"reward_scale\": ");
    ASSERT_NE(at, std::string::npos) << summary;
    const double scale = std::stod(summary.substr(at + 16));
    EXPECT_TRUE(scaled_up ? scale > 1.0 : scale < 0.5) << out << ": " << scale;
  }
}

// `reference: none` asks for no exact solution: DQN on PST with three UAVs used to solve the
// factored optimum first (36 s and 192 MiB here) for a run of a fraction of a second.
TEST(Cli, NoReferenceSolvesNoOptimum) {
  TempDir cwd;
  const std::string args = (source_dir() / "configs/pst3_dqn.yaml").string() +
                           " algorithm.total_steps=200 algorithm.learning_starts=100 "
                           "evaluation.every=200 evaluation.episodes=2 --quiet --out run";
  ASSERT_EQ(run_marl(cwd.path(), args + " algorithm.reference=none").exit_code, 0);
  const std::string summary = read_text(cwd.path() / "run/summary.json");
  EXPECT_EQ(summary.find("optimal_value"), std::string::npos) << summary;
  EXPECT_EQ(summary.find("policy_value"), std::string::npos) << summary;
  EXPECT_LT(summary_number(cwd.path() / "run", "memory.planned_bytes"), 100e6)
      << "the exact solution was planned (or no plan in summary.json)";
  // Nothing to judge: neither converged nor not (they used to read false and "not converged").
  EXPECT_EQ(summary_value(cwd.path() / "run", "metrics.converged"), "") << summary;
  EXPECT_EQ(summary_value(cwd.path() / "run", "metrics.steps_to_convergence"), "") << summary;
  // Judged and short of the optimum: converged false, and no steps_to_convergence (a number
  // where there is one, never a string).
  const std::string short_run = (source_dir() / "configs/dqn_gridworld.yaml").string() +
                                " algorithm.total_steps=200 algorithm.learning_starts=100 "
                                "evaluation.every=200 evaluation.episodes=2 --quiet --out judged";
  ASSERT_EQ(run_marl(cwd.path(), short_run).exit_code, 0);
  EXPECT_EQ(summary_value(cwd.path() / "judged", "metrics.converged"), "false");
  EXPECT_EQ(summary_value(cwd.path() / "judged", "metrics.steps_to_convergence"), "");
  EXPECT_NE(summary_value(cwd.path() / "judged", "metrics.optimal_value"), "");
}

// The actor-critic's entropy bonus annealed from 0.5 to 0 on PST: the policy's entropy, held up
// while the bonus is large (about 0.8 of ln 3 = 1.1 with a constant 0.5), falls once it is gone.
TEST(Cli, PolicyGradientFollowsItsEntropySchedule) {
  TempDir cwd;
  const fs::path d = cwd.path();
  const std::string pst = (source_dir() / "configs/pst_pg.yaml").string();
  ASSERT_EQ(run_marl(d, pst + " algorithm.total_steps=80000 algorithm.entropy_coef=0.5 "
                              "algorithm.entropy_coef_end=0 algorithm.entropy_decay_steps=40000 "
                              "evaluation.every=10000 evaluation.episodes=1 --quiet --out s")
                .exit_code,
            0);
  std::istringstream curve(read_text(d / "s" / "curves.csv"));
  const auto cells = [](const std::string& line) {
    std::vector<std::string> out;
    std::istringstream row(line);
    for (std::string cell; std::getline(row, cell, ',');) out.push_back(cell);
    return out;
  };
  std::string line;
  std::getline(curve, line);
  const std::vector<std::string> header = cells(line);
  const auto column = std::find(header.begin(), header.end(), "entropy") - header.begin();
  ASSERT_LT(column, static_cast<std::ptrdiff_t>(header.size())) << line;
  std::vector<double> entropy;
  while (std::getline(curve, line)) {
    entropy.push_back(std::stod(cells(line)[static_cast<std::size_t>(column)]));
  }
  ASSERT_EQ(entropy.size(), 8u);
  EXPECT_GT(entropy.front(), 0.7);
  EXPECT_LT(entropy.back(), 0.4);
}

// train.csv: a row every experiment.train_log_every environment steps and at the last, each
// counting what happened since the row before, held to what the config and the curve say
// independently: the updates from learning_starts, the learning rate and epsilon from their
// schedules' formulas, each training episode's length from the steps at which episodes end,
// and its return from the curve's train_return (the last episode's, kept by other code).
TEST(Cli, TrainingStatisticsAreOnAStepTimerAndAgreeWithTheConfigAndTheCurve) {
  TempDir cwd;
  const fs::path d = cwd.path();
  const std::string dqn = (source_dir() / "configs/dqn_gridworld.yaml").string() +
                          " algorithm.total_steps=3000 --quiet";
  ASSERT_EQ(run_marl(d, dqn + " experiment.train_log_every=7 --out every7").exit_code, 0);
  const auto rows = testing::read_curve(d / "every7/train.csv");
  const auto wall = testing::read_curve(d / "every7/train_wall.csv");
  ASSERT_EQ(rows.size(), 3000u / 7 + 1);
  ASSERT_EQ(wall.size(), rows.size());
  long long previous = 0, updates = 0;
  for (std::size_t k = 0; k < rows.size(); ++k) {
    const auto& row = rows[k];
    const long long step = k + 1 < rows.size() ? 7 * static_cast<long long>(k + 1) : 3000;
    ASSERT_EQ(row.at("step"), step);
    // One update a step from learning_starts (500) on.
    const long long due = std::max(0LL, step - std::max(previous, 499LL));
    EXPECT_EQ(row.at("updates"), due) << step;
    updates += due;
    previous = step;
    // Adam's rate from 5e-4 to 2e-5 over 30,000 updates; epsilon from 1 to 0.05 over a sixth
    // of the 3,000 steps.
    const double progress = std::min(1.0, static_cast<double>(std::max(updates, 1LL)) / 30000);
    EXPECT_NEAR(row.at("learning_rate"), 5e-4 + (2e-5 - 5e-4) * progress, 1e-15) << step;
    EXPECT_NEAR(row.at("epsilon"), 1 + (0.05 - 1) * std::min(1.0, step / 500.0), 1e-12) << step;
    if (due > 0) {
      EXPECT_GT(row.at("grad_norm"), 0) << step;
      EXPECT_GE(row.at("loss"), 0) << step;
      EXPECT_GE(row.at("td_error_abs_mean"), 0) << step;
    } else {
      EXPECT_TRUE(std::isnan(row.at("grad_norm")) && std::isnan(row.at("loss"))) << step;
    }
    EXPECT_EQ(wall[k].at("row"), static_cast<double>(k));
    EXPECT_GT(wall[k].at("steps_per_second"), 0) << k;
  }
  EXPECT_EQ(rows.back().at("episodes"), testing::summary_number(d / "every7", "metrics.episodes"));

  // One row a step: an episode's length is the steps since the episode before ended.
  ASSERT_EQ(run_marl(d, dqn + " experiment.train_log_every=1 --out every1").exit_code, 0);
  const auto steps = testing::read_curve(d / "every1/train.csv");
  ASSERT_EQ(steps.size(), 3000u);
  double ended = 0, last_return = std::nan(""), episodes = 0;
  std::map<long long, double> last_return_at;
  for (const auto& row : steps) {
    const double finished = row.at("episodes") - episodes;
    ASSERT_TRUE(finished == 0 || finished == 1) << row.at("step");
    if (finished == 1) {
      EXPECT_EQ(row.at("episode_length_mean"), row.at("step") - ended) << row.at("step");
      ended = row.at("step");
      last_return = row.at("episode_return_mean");
    } else {
      EXPECT_TRUE(std::isnan(row.at("episode_return_mean"))) << row.at("step");
    }
    episodes = row.at("episodes");
    last_return_at[static_cast<long long>(row.at("step"))] = last_return;
  }
  EXPECT_GT(episodes, 20);
  for (const auto& point : testing::read_curve(d / "every1/curves.csv")) {
    const auto step = static_cast<long long>(point.at("step"));
    EXPECT_EQ(point.at("train_return"), last_return_at.at(step)) << step;
  }
  // The training statistics do not touch the run: its curve and model are those of a run
  // without them.
  ASSERT_EQ(run_marl(d, dqn + " experiment.train_log_every=0 --out none").exit_code, 0);
  EXPECT_FALSE(fs::exists(d / "none/train.csv"));
  EXPECT_FALSE(fs::exists(d / "none/train_wall.csv"));
  EXPECT_EQ(read_text(d / "none/curves.csv"), read_text(d / "every7/curves.csv"));
  EXPECT_EQ(read_text(d / "none/model.bin"), read_text(d / "every7/model.bin"));

  // The actor-critic's: an update per rollout, the entropy of its heads between 0 and ln 5, the
  // clipped share a fraction, its entropy schedule.
  const std::string pg = (source_dir() / "configs/pg_rendezvous.yaml").string() +
                         " algorithm.total_steps=5120 algorithm.rollout_steps=256 "
                         "algorithm.entropy_coef_end=0 algorithm.entropy_decay_steps=5120 "
                         "experiment.train_log_every=512 evaluation.every=2560 --quiet --out pg";
  ASSERT_EQ(run_marl(d, pg).exit_code, 0);
  const auto pg_rows = testing::read_curve(d / "pg/train.csv");
  ASSERT_EQ(pg_rows.size(), 10u);
  double pg_updates = 0;
  for (const auto& row : pg_rows) {
    EXPECT_EQ(row.at("updates"), 2) << row.at("step");
    pg_updates += row.at("updates");
    EXPECT_GT(row.at("entropy"), 0);
    EXPECT_LE(row.at("entropy"), std::log(5.0) + 1e-9);
    EXPECT_GE(row.at("clip_fraction"), 0);
    EXPECT_LE(row.at("clip_fraction"), 1);
    EXPECT_GT(row.at("grad_norm"), 0);
    EXPECT_EQ(row.at("learning_rate"), 5e-4);
    EXPECT_NEAR(row.at("entropy_coef"), 0.05 * (1 - row.at("step") / 5120), 1e-12);
  }
  EXPECT_EQ(pg_updates, testing::summary_number(d / "pg", "metrics.updates"));

  // A planner counts no environment steps: a length for its train.csv is refused.
  const MarlRun planner =
      run_marl(d, quickstart().string() + " experiment.train_log_every=50 --quiet --out vi");
  EXPECT_EQ(planner.exit_code, 2);
  EXPECT_NE(planner.err.find("experiment.train_log_every: value_iteration counts no environment "
                             "steps and writes no train.csv"),
            std::string::npos)
      << planner.err;
}

// The actor-critic with credit: true values the sum of the vehicles' credits instead of the
// team reward (another run, the same for the same seed), and reports the team reward still.
TEST(Cli, PolicyGradientTrainsOnCreditAndReportsTheTeamReward) {
  TempDir cwd;
  const fs::path d = cwd.path();
  const std::string pg = (source_dir() / "configs/scale_uav_pg.yaml").string() +
                         " algorithm.total_steps=1200 algorithm.rollout_steps=64 "
                         "evaluation.every=600 evaluation.episodes=2 --quiet";
  ASSERT_EQ(run_marl(d, pg + " --out team").exit_code, 0);
  ASSERT_EQ(run_marl(d, pg + " algorithm.credit=true --out credit").exit_code, 0);
  ASSERT_EQ(run_marl(d, pg + " algorithm.credit=true --out again").exit_code, 0);
  const auto team = testing::read_curve(d / "team" / "curves.csv");
  const auto credit = testing::read_curve(d / "credit" / "curves.csv");
  EXPECT_EQ(read_text(d / "credit" / "curves.csv"), read_text(d / "again" / "curves.csv"));
  ASSERT_EQ(team.size(), credit.size());
  EXPECT_NE(read_text(d / "team" / "model.bin"), read_text(d / "credit" / "model.bin"));
  // The credits of a decision are mostly positive (ages reset); the team reward is negative.
  for (const auto& row : credit) {
    EXPECT_LT(row.at("eval_return_mean"), 0) << "evaluated on the team reward";
    EXPECT_LT(row.at("train_return"), 0) << "the training return is the team reward's too";
  }
}

// evaluation.video replays the saved policy into an MJPG file and a PNG after the run; eval
// --video does the same for a saved run, and the same run gives the same bytes.
// A budget cut short keeps the config's long epsilon schedule, and a step learner's evaluation
// every few steps outweighs its training (a planner's config run by dqn): both run, each with
// one warning line naming the file, line and key, on stderr and in summary.json, and so does the
// learning rate's decay the cut leaves unfinished; a budget the schedules fit warns of nothing.
TEST(Cli, ShortenedSchedulesAndHeavyEvaluationsAreWarnedOf) {
  TempDir cwd;
  const fs::path d = cwd.path();
  const std::string config = (source_dir() / "configs/dqn_gridworld.yaml").string();
  // The config's epsilon is a fraction of the budget; in steps it is warned of.
  const MarlRun cut = run_marl(d, config +
                                      " algorithm.total_steps=1000 evaluation.every=5 "
                                      "evaluation.episodes=10 algorithm.epsilon_decay_fraction=0 "
                                      "algorithm.epsilon_decay_steps=5000 --quiet --out cut");
  ASSERT_EQ(cut.exit_code, 0) << cut.err;
  const std::string schedule =
      "command line override 'algorithm.epsilon_decay_steps=5000': warning: "
      "algorithm.epsilon_decay_steps: 5000 is longer than the run "
      "(algorithm.total_steps 1000): epsilon ends at 0.81, not at epsilon_end 0.05";
  // 1,000 steps from learning_starts 500: 500 updates of the 30,000 the rate decays over.
  const std::string rate =
      config +
      ":19:12: warning: optimizer.decay_steps: 30000 updates is more than the run makes (about "
      "500): the learning rate ends at 0.000492, not at final_learning_rate 2e-05";
  const std::string evaluations =
      "command line override 'evaluation.every=5': warning: evaluation.every: 5 environment "
      "steps (what it counts for dqn) between evaluations of 10 episodes each: the evaluations "
      "take more environment steps than the training; raise it (the step learners' shipped "
      "configs use thousands)";
  EXPECT_EQ(cut.err, schedule + "\n" + rate + "\n" + evaluations + "\n");
  EXPECT_EQ(summary_value(d / "cut", "warnings"), schedule + "\\n" + rate + "\\n" + evaluations);
  // A budget the schedules fit warns of nothing: 4,500 updates of a 4,800-update decay are
  // within the tenth let pass (the shipped configs decay over total_steps, not over
  // total_steps - learning_starts).
  const MarlRun shipped = run_marl(
      d, config + " algorithm.total_steps=5000 optimizer.decay_steps=4800 --quiet --out full");
  ASSERT_EQ(shipped.exit_code, 0) << shipped.err;
  EXPECT_EQ(shipped.err, "");
  EXPECT_EQ(summary_value(d / "full", "warnings"), "");
}

// Schedules given as fractions shorten with the budget: configs/dqn_gridworld.yaml's epsilon
// over 0.16667 of the steps is 167 steps of a 1,000-step run (config.resolved.yaml says so, and
// epsilon is at its end by the last evaluation), a learning rate over all the updates warns of
// nothing; a length in steps given against a fraction is refused, naming the key.
TEST(Cli, SchedulesGivenAsFractionsFollowTheBudget) {
  TempDir cwd;
  const fs::path d = cwd.path();
  const std::string config = (source_dir() / "configs/dqn_gridworld.yaml").string();
  const MarlRun cut = run_marl(d, config +
                                      " algorithm.total_steps=1000 optimizer.decay_steps=0 "
                                      "optimizer.decay_fraction=1 --quiet --out cut");
  ASSERT_EQ(cut.exit_code, 0) << cut.err;
  EXPECT_EQ(cut.err, "");
  const std::string resolved = read_text(d / "cut/config.resolved.yaml");
  EXPECT_NE(resolved.find("  epsilon_decay_steps: 167\n"), std::string::npos) << resolved;
  EXPECT_NE(resolved.find("  epsilon_decay_fraction: 0.16667\n"), std::string::npos);
  const std::string curves = read_text(d / "cut/curves.csv");
  const std::string last = curves.substr(curves.rfind('\n', curves.size() - 2) + 1);
  EXPECT_EQ(last.substr(0, last.find(',')), "1000");
  EXPECT_EQ(summary_value(d / "cut", "warnings"), "");
  // The resolved config, both forms agreeing, runs again to the same curves.
  ASSERT_EQ(run_marl(d, "cut/config.resolved.yaml --quiet --out again").exit_code, 0);
  EXPECT_EQ(curves, read_text(d / "again/curves.csv"));

  const MarlRun both =
      run_marl(d, config + " algorithm.epsilon_decay_steps=100 --quiet --out both");
  EXPECT_EQ(both.exit_code, 2);
  EXPECT_EQ(both.err,
            "command line override 'algorithm.epsilon_decay_steps=100': error: "
            "algorithm.epsilon_decay_steps: 100 contradicts epsilon_decay_fraction 0.16667 (5000 "
            "steps of this run); keep one\n");
  const MarlRun rate = run_marl(d, config + " optimizer.decay_fraction=0.5 --quiet --out rate");
  EXPECT_EQ(rate.exit_code, 2);
  EXPECT_EQ(rate.err,
            "command line override 'optimizer.decay_fraction=0.5': error: "
            "optimizer.decay_fraction: gives the decay's length, as decay_steps 30000 already "
            "does; keep one\n");
}

// eval --episodes N --trajectory records all N episodes (it used to record the config's
// trajectory_episodes, 1, whatever N was); without --episodes, the config's number.
TEST(Cli, EvalEpisodesAreTheEpisodesItRecords) {
  TempDir cwd;
  const fs::path d = cwd.path();
  ASSERT_EQ(run_marl(d, (source_dir() / "configs/uav_team4_patrol.yaml").string() +
                            " environment.max_decisions=3 evaluation.episodes=1 --quiet --out run")
                .exit_code,
            0);
  const auto recorded_episodes = [&] {
    std::istringstream lines(read_text(d / "run/eval.trajectory.jsonl"));
    std::set<int> episodes;
    for (std::string line; std::getline(lines, line);) {
      if (line.starts_with("[\"frame\", ")) episodes.insert(std::stoi(line.substr(10)));
    }
    return episodes;
  };
  const MarlRun two = run_marl(d, "eval run --episodes 2 --trajectory");
  ASSERT_EQ(two.exit_code, 0) << two.err;
  EXPECT_EQ(recorded_episodes(), (std::set<int>{0, 1}));
  EXPECT_EQ(testing::json_value(d / "run/eval.json", "episodes"), "2");
  const MarlRun configured = run_marl(d, "eval run --trajectory");
  ASSERT_EQ(configured.exit_code, 0) << configured.err;
  EXPECT_EQ(recorded_episodes(), (std::set<int>{0}));
  // The mission's own measures beside the return (UavTeam.EpisodeMetricsAreWhatTheEpisodeShows),
  // in summary.json, in the curve and, for the same episode, in eval.json.
  for (const char* key :
       {"mean_age", "max_age", "coverage", "crashes", "energy_agent3", "linked_agent0"}) {
    const std::string logged = summary_value(d / "run", std::string("metrics.eval_") + key);
    EXPECT_NE(logged, "") << key;
    EXPECT_EQ(testing::json_value(d / "run/eval.json", key), logged) << key;
    EXPECT_NE(read_text(d / "run/curves.csv").find(std::string("eval_") + key), std::string::npos)
        << key;
  }
}

TEST(Cli, VideoOfTheEvaluationAndOfASavedRun) {
  TempDir cwd;
  const std::string config = (source_dir() / "configs/uav_team_patrol.yaml").string();
  const std::string fast = " --quiet evaluation.episodes=2 environment.max_decisions=5";
  ASSERT_EQ(run_marl(cwd.path(), config + fast + " evaluation.video=true --out a").exit_code, 0);
  ASSERT_EQ(run_marl(cwd.path(), config + fast + " evaluation.video=true --out b").exit_code, 0);
  const fs::path d = cwd.path();
  const std::string avi = read_text(d / "a/evaluation.avi");
  EXPECT_EQ(avi.substr(0, 4), "RIFF");
  EXPECT_EQ(avi.substr(8, 4), "AVI ");
  EXPECT_EQ(avi, read_text(d / "b/evaluation.avi"));
  EXPECT_EQ(read_text(d / "a/evaluation.png").substr(1, 3), "PNG");
  const MarlRun eval = run_marl(cwd.path(), "eval a --video --episodes 1");
  ASSERT_EQ(eval.exit_code, 0) << eval.err;
  EXPECT_NE(eval.out.find("eval: video " + (fs::path("a") / "eval.avi").string()),
            std::string::npos)
      << eval.out;
  EXPECT_EQ(read_text(d / "a/eval.avi"), avi) << "one episode, as recorded after the run";
}

// A pixel observation feeds a convolutional DQN (the resolved config keeps the section).
TEST(Cli, PixelObservationsFeedAConvolutionalNetwork) {
  TempDir cwd;
  const std::string config = (source_dir() / "configs/dqn_gridworld_pixels.yaml").string();
  const MarlRun r = run_marl(cwd.path(), config +
                                             " --quiet algorithm.total_steps=600 "
                                             "evaluation.every=300 evaluation.episodes=2 --out p");
  ASSERT_EQ(r.exit_code, 0) << r.err;
  const std::string summary = read_text(cwd.path() / "p/summary.json");
  EXPECT_NE(summary.find("\"network_input\": \"1x16x16\""), std::string::npos) << summary;
  EXPECT_NE(summary.find("conv 8 relu -> maxpool 2"), std::string::npos) << summary;
  EXPECT_NE(read_text(cwd.path() / "p/config.resolved.yaml").find("pixels:"), std::string::npos);
}

// The UAV mission's egocentric maps go through the conv layers of every learner with a
// network: the joint-action DQN on the stacked maps of the state, the team learners and the
// decentralized actor-critic on each vehicle's own map (with its id as planes).
TEST(Cli, MapObservationsFeedEveryLearnersConvolutionalNetwork) {
  TempDir cwd;
  const std::string config = (source_dir() / "configs/uav_team6x6_cnn.yaml").string();
  const std::string small =
      " --quiet environment.team=multirotor,helicopter environment.max_decisions=5 "
      "evaluation.episodes=1";
  const std::string value =
      " algorithm.total_steps=60 algorithm.learning_starts=40 algorithm.batch_size=8 "
      "evaluation.every=60 replay.capacity=100";
  const std::pair<std::string, std::string> runs[] = {
      {"algorithm.type=dqn" + value, "10x12x12"},
      {"algorithm.type=vdn" + value, ""},
      {"algorithm.type=qmix" + value, ""},
  };
  int k = 0;
  for (const auto& [overrides, input] : runs) {
    const std::string out = " --out r" + std::to_string(k++);
    const MarlRun r = run_marl(cwd.path(), config + small + " " + overrides + out);
    ASSERT_EQ(r.exit_code, 0) << overrides << ": " << r.err;
    const std::string summary =
        read_text(cwd.path() / ("r" + std::to_string(k - 1)) / "summary.json");
    EXPECT_NE(summary.find("conv 16 relu -> maxpool 2 -> conv 16 relu"), std::string::npos)
        << summary;
    if (!input.empty()) {
      EXPECT_NE(summary.find("\"network_input\": \"" + input + "\""), std::string::npos) << summary;
    }
  }
  // The actor-critic's section has no replay keys: the same mission with its own sections.
  std::string text = read_text(config);
  text = text.substr(0, text.find("algorithm:"));
  text +=
      "algorithm: {type: policy_gradient, gamma: 0.95, total_steps: 128, rollout_steps: 64}\n"
      "network:\n  layers:\n    - {conv: 8, kernel: 3, activation: relu}\n"
      "    - {dense: 32, activation: relu}\n"
      "evaluation: {episodes: 1, every: 128}\n";
  const std::size_t at = text.find("vehicles: vehicles.yaml");
  text.replace(at, 23, "vehicles: " + (source_dir() / "configs/vehicles.yaml").string());
  { std::ofstream(cwd.path() / "pg.yaml") << text; }
  const MarlRun r = run_marl(cwd.path(), "pg.yaml" + small + " --out pg");
  ASSERT_EQ(r.exit_code, 0) << r.err;
}

// The mission's keys that only make sense together are refused together, in one line.
TEST(Cli, InconsistentMissionKeysFailCleanly) {
  TempDir cwd;
  const std::string config = (source_dir() / "configs/uav_team6x6.yaml").string() + " --quiet ";
  const std::pair<std::string, std::string> cases[] = {
      {"environment.comm_range=100",
       "environment.comm_range: applies only with communication: range"},
      {"environment.comm_period=3",
       "environment.comm_period: decision_seconds must be a whole number of comm periods"},
      {"environment.map_channels=ages,walls",
       "environment.map_channels: unknown channel 'walls'; expected ages, teammates, base, "
       "outside, energy or health"},
      {"environment.map_channels=ages,ages",
       "environment.map_channels: channel 'ages' listed twice"},
  };
  for (const auto& [override_, message] : cases) {
    const MarlRun r = run_marl(cwd.path(), config + override_ + " --out bad");
    EXPECT_EQ(r.exit_code, 2) << override_;
    EXPECT_NE(r.err.find(message), std::string::npos) << r.err;
    EXPECT_EQ(std::count(r.err.begin(), r.err.end(), '\n'), 1) << r.err;
    EXPECT_FALSE(fs::exists(cwd.path() / "bad"));
  }
}

TEST(Cli, OverridesAndSeedReachTheResolvedConfig) {
  TempDir cwd;
  const MarlRun r = run_marl(cwd.path(), quickstart().string() +
                                             " algorithm.gamma=0.8 environment.slip=0.1 "
                                             "--seed=5 --out run --quiet");
  ASSERT_EQ(r.exit_code, 0) << r.err;
  EXPECT_EQ(r.out, "");
  const std::string resolved = read_text(cwd.path() / "run/config.resolved.yaml");
  EXPECT_NE(resolved.find("gamma: 0.8\n"), std::string::npos) << resolved;
  EXPECT_NE(resolved.find("slip: 0.1\n"), std::string::npos) << resolved;
  EXPECT_NE(resolved.find("seed: 5\n"), std::string::npos) << resolved;
}

struct BadConfig {
  std::string file;
  std::string message;  // the whole stderr line, after the config's folder
};

// The components of a registry that marl-run offers, as its messages list them: the registry of
// this test program less its how-to examples (tests/examples, named example_*), so that a new
// component changes no expected message.
template <class RegistryT>
std::string offered(const RegistryT& registry) {
  std::vector<std::string> names;
  for (const std::string& name : registry.names()) {
    if (!name.starts_with("example_")) names.push_back(name);
  }
  return join_alternatives(names);
}

// One clear message (one line on stderr) naming file, line, column and key; exit code 2; no
// results folder created.
TEST(Cli, BadConfigsFailCleanly) {
  const std::vector<BadConfig> cases = {
      {"01_unknown_key.yaml",
       "01_unknown_key.yaml:8:3: error: algorithm.gama: unknown key 'gama'; did you mean "
       "'gamma'?"},
      {"02_unknown_section.yaml",
       "02_unknown_section.yaml:6:1: error: algoritm: unknown section 'algoritm'; did you mean "
       "'algorithm'?"},
      {"03_wrong_type.yaml",
       "03_wrong_type.yaml:8:10: error: algorithm.gamma: expected a real number in [0, 1], found "
       "'high'"},
      {"04_out_of_range.yaml",
       "04_out_of_range.yaml:8:10: error: algorithm.gamma: 1.5 is out of range; expected a real "
       "number in [0, 1]"},
      {"05_not_integer.yaml",
       "05_not_integer.yaml:8:19: error: algorithm.max_iterations: expected an integer in [1, "
       "1000000000], found '2.5'"},
      {"06_negative_seed.yaml",
       "06_negative_seed.yaml:3:9: error: experiment.seed: -1 is out of range; expected an "
       "integer >= 0"},
      {"07_missing_map.yaml",
       "07_missing_map.yaml:5:8: error: environment.map: file 'maps/nope.txt' does not exist "
       "(looked for " +
           (source_dir() / "tests/data/bad_configs/maps/nope.txt").string() + ")"},
      {"08_malformed.yaml",
       "08_malformed.yaml:7:1: error: malformed YAML: end of sequence flow not found"},
      {"09_unknown_type.yaml",
       "09_unknown_type.yaml:4:9: error: environment.type: unknown environment 'gridwold'; did "
       "you mean 'gridworld'?"},
      {"10_missing_section.yaml",
       "10_missing_section.yaml: error: algorithm: missing required section (expected a mapping "
       "with 'type: <one of " +
           offered(AlgorithmRegistry::global()) + ">')"},
      {"11_missing_type.yaml",
       "11_missing_type.yaml:4:3: error: environment.type: missing required key (expected one "
       "of " +
           offered(EnvironmentRegistry::global()) + ")"},
      {"12_missing_required.yaml",
       "12_missing_required.yaml:4:3: error: environment.map: missing required key (expected "
       "the path of an existing file)"},
      {"13_bad_choice.yaml",
       "13_bad_choice.yaml:6:10: error: environment.start: expected one of map or random, found "
       "'randm'; did you mean 'random'?"},
      {"14_duplicate_key.yaml",
       "14_duplicate_key.yaml:9:3: error: algorithm.gamma: duplicate key (each key may appear "
       "once)"},
      {"15_list_for_scalar.yaml",
       "15_list_for_scalar.yaml:6:9: error: environment.slip: expected a real number in [0, 1], "
       "found a list"},
      {"16_bad_map_cell.yaml",
       (source_dir() / "tests/data/maps/bad_cell.txt").string() +
           ":3:3: error: environment.map: invalid map cell 'x'; expected 0 (empty), 1 "
           "(blocked), 2 (start), 3 (goal) or 4 (pit), a goal or pit optionally with its reward "
           "as 3=1.5 (map named at 16_bad_map_cell.yaml:5:8)"},
      {"17_ragged_map.yaml",
       (source_dir() / "tests/data/maps/ragged.txt").string() +
           ":2:1: error: environment.map: row has 2 cells, but the first row (line 1) has 3 (map "
           "named at 17_ragged_map.yaml:5:8)"},
      {"18_no_start.yaml",
       "18_no_start.yaml:5:8: error: environment.map: the map has no start cell (2); add one or "
       "use start: random"},
      {"19_empty.yaml", "19_empty.yaml: error: the config is empty"},
      {"20_top_level_list.yaml",
       "20_top_level_list.yaml:1:1: error: the top level of a config must be a mapping of "
       "sections, found a list"},
      {"21_nan.yaml",
       "21_nan.yaml:8:8: error: algorithm.eta: expected a real number > 0, found the non-finite "
       "value '.nan'"},
      {"22_zero_eta.yaml",
       "22_zero_eta.yaml:8:8: error: algorithm.eta: 0 is out of range; expected a real number > "
       "0"},
      {"23_bad_name.yaml",
       "23_bad_name.yaml:2:9: error: experiment.name: 'a/b' cannot name a folder; use letters, "
       "digits, '-', '_' or '.'"},
      {"24_two_documents.yaml",
       "24_two_documents.yaml: error: expected one YAML document, found 2"},
      {"25_section_not_mapping.yaml",
       "25_section_not_mapping.yaml:6:12: error: algorithm: expected a mapping, found "
       "'value_iteration'"},
      {"27_unused_section.yaml",
       "27_unused_section.yaml:9:3: error: network: algorithm 'value_iteration' with these "
       "settings does not use this section; remove it"},
      {"28_bad_layer_key.yaml",
       "28_bad_layer_key.yaml:10:53: error: network.layers[1].activaton: unknown key "
       "'activaton'; did you mean 'activation'?"},
      {"29_rate_without_decay.yaml",
       "29_rate_without_decay.yaml:10:24: error: optimizer.final_learning_rate: has no effect "
       "without decay_steps or decay_fraction > 0"},
      {"30_pixels_larger_than_render.yaml",
       "30_pixels_larger_than_render.yaml:8:16: error: pixels.render_size: must be at least the "
       "width and height"},
      {"31_bad_vehicle_file.yaml",
       (source_dir() / "tests/data/bad_vehicles.yaml").string() +
           ":3:3: error: multirotor.max_sped: unknown key 'max_sped'; did you mean 'max_speed'? "
           "(vehicles named at 31_bad_vehicle_file.yaml:5:13)"},
      {"32_unknown_vehicle_type.yaml",
       "32_unknown_vehicle_type.yaml:6:9: error: environment.team: unknown vehicle type 'blimp'; "
       "expected " +
           offered(sim::VehicleKindRegistry::global())},
      {"33_pixels_unused.yaml",
       "33_pixels_unused.yaml:7:3: error: pixels: algorithm 'value_iteration' with these "
       "settings does not learn from the global state, so this section would be ignored; "
       "remove it"},
      {"34_bad_game_file.yaml",
       (source_dir() / "tests/data/bad_game.yaml").string() +
           ":4:24: error: stages[0].next[1][1]: expected an integer in [-1, 1000000] (the game "
           "file of environment.game at 34_bad_game_file.yaml:5:9)"},
      {"35_joint_actions_over_the_limit.yaml",
       "35_joint_actions_over_the_limit.yaml:7:12: error: algorithm.max_joint_actions: the 6 "
       "agents have 15625 joint actions, more than max_joint_actions (4096); dqn learns one "
       "output per joint action. The team learners iql, vdn, qmix and policy_gradient learn "
       "one output per agent action instead"},
      {"36_history_unused.yaml",
       "36_history_unused.yaml:5:14: error: observation: algorithm 'dqn' with these settings "
       "does not learn from the agents' own observations, so this section would be ignored; "
       "remove it"},
      {"26_map_is_directory.yaml",
       "26_map_is_directory.yaml:5:8: error: environment.map: '../maps' is not a regular file"},
      {"37_factored_without_model.yaml",
       "37_factored_without_model.yaml:4:12: error: algorithm.type: factored_value_iteration "
       "needs an environment with a factored model (per-agent transitions), such as pst"},
      {"38_factored_gamma_one.yaml",
       "38_factored_gamma_one.yaml:4:52: error: algorithm.gamma: must be strictly between 0 and "
       "1"},
      {"39_nfq_on_forbidden_masks.yaml",
       "39_nfq_on_forbidden_masks.yaml:4:12: error: algorithm.type: nfq's targets maximise over "
       "every action, and this environment forbids masked ones; use dqn, which keeps the masks "
       "of s'"},
      {"40_pst_too_many_targets.yaml",
       "40_pst_too_many_targets.yaml:3:46: error: environment.targets: 17 is out of range; "
       "expected an integer in [0, 16]"},
      {"41_one_block.yaml",
       "41_one_block.yaml:1:42: error: environment.blocks: 1 is out of range; expected an "
       "integer in [2, 8]"},
      {"42_credit_without_credit.yaml",
       "42_credit_without_credit.yaml:6:49: error: algorithm.credit: needs an environment that "
       "works out each agent's credit (uav_team)"},
      {"43_cyclic_game.yaml",
       (source_dir() / "tests/data/cyclic_game.yaml").string() +
           ":8:27: error: stages[1].next[1][1]: the stages 0 -> 1 -> 0 form a cycle, so a play "
           "could never end; every stage must lead on to a later one or to -1 (a matrix game is "
           "finite) (the game file of environment.game at 43_cyclic_game.yaml:3:40)"},
      {"44_entropy_schedule_without_its_length.yaml",
       "44_entropy_schedule_without_its_length.yaml:4:90: error: algorithm.entropy_coef_end: an "
       "entropy schedule needs both entropy_coef_end and entropy_decay_steps"},
      {"45_layer_type_of_4000_characters.yaml",
       "45_layer_type_of_4000_characters.yaml:7:7: error: network.layers[0]: unknown layer type '" +
           std::string(200, 'x') +
           "... (4000 bytes in all)'; layer types are conv, dense, flatten, gru or maxpool"},
      {"46_value_iteration_past_50_million_pairs.yaml",
       "46_value_iteration_past_50_million_pairs.yaml:5:12: error: algorithm.type: value "
       "iteration's compiled model (147197952 state-action pairs, about 506819511 outcomes) is "
       "more than the 50 million pairs value iteration takes; use factored_value_iteration, which "
       "stores no transition rows"},
  };
  const fs::path dir = source_dir() / "tests/data/bad_configs";
  std::size_t files = 0;
  for (const auto& entry : fs::directory_iterator(dir))
    files += entry.path().extension() == ".yaml";
  EXPECT_EQ(files, cases.size()) << "every bad config in " << dir << " has a case here";
  for (const auto& c : cases) {
    TempDir cwd;
    // Run from the config's folder so messages name it relative, as a user would see it.
    const MarlRun r = run_marl(dir, c.file + " --out " + (cwd.path() / "out").string());
    EXPECT_EQ(r.exit_code, 2) << c.file;
    EXPECT_EQ(r.err, c.message + "\n") << c.file;
    EXPECT_EQ(r.out, "") << c.file;
    EXPECT_FALSE(fs::exists(cwd.path() / "out")) << c.file << " left an output folder";
    EXPECT_FALSE(fs::exists(dir / "results")) << c.file << " left a results folder";
  }
}

TEST(Cli, BadCommandLinesFailCleanly) {
  TempDir cwd;
  const std::string config = quickstart().string();
  fs::create_directories(cwd.path() / "full");
  { std::ofstream(cwd.path() / "full/keep.txt") << "earlier results"; }
  const std::vector<std::pair<std::string, std::string>> cases = {
      {config + " algorithm.gamma=abc",
       "command line override 'algorithm.gamma=abc': error: algorithm.gamma: expected a real "
       "number in [0, 1], found 'abc'"},
      {config + " environment.map=configs/maps/missing.txt",
       "command line override 'environment.map=configs/maps/missing.txt': error: "
       "environment.map: file 'configs/maps/missing.txt' does not exist (looked for " +
           (cwd.path() / "configs/maps/missing.txt").string() + ")"},
      {config + " --sed 3",
       "command line: error: unknown option '--sed'; did you mean '--seed'? (see marl-run "
       "--help)"},
      {config + " --seed -3",
       "command line: error: --seed expects a non-negative integer, got '-3' (see marl-run "
       "--help)"},
      {config + " --seed",
       "command line: error: option --seed needs a value (see marl-run --help)"},
      {config + " --progress-interval soon",
       "command line: error: --progress-interval expects seconds (a number >= 0), got 'soon' (see "
       "marl-run --help)"},
      {"", "command line: error: no config file given (see marl-run --help)"},
      {"nope.yaml", "nope.yaml: error: cannot read config file: No such file or directory"},
      {config + " extra.yaml",
       "command line: error: unexpected argument 'extra.yaml'; give one config file, and "
       "overrides as key.path=value (see marl-run --help)"},
      {(source_dir() / "configs/rendezvous3.yaml").string() + " environment.agents=4",
       (source_dir() / "configs/rendezvous3.yaml").string() +
           ":9:12: error: algorithm.type: value iteration's compiled model (174900625 "
           "state-action pairs, about 6578928001 outcomes) is more than the 50 million pairs "
           "value iteration takes; use factored_value_iteration, which stores no transition "
           "rows"},
      {config + " --out full",
       "command line: error: --out: 'full' is not empty; refusing to mix or overwrite results"},
  };
  for (const auto& [args, message] : cases) {
    const MarlRun r = run_marl(cwd.path(), args);
    EXPECT_EQ(r.exit_code, 2) << args;
    EXPECT_EQ(r.err, message + "\n") << args;
    EXPECT_FALSE(fs::exists(cwd.path() / "results")) << args;
  }
  EXPECT_EQ(read_text(cwd.path() / "full/keep.txt"), "earlier results");
}

// Off a terminal: plain "progress:" lines (here at every iteration), no control characters; on a
// terminal (emulated with script(1)): one line redrawn in place; --quiet: nothing.
TEST(Cli, ProgressFollowsTheOutput) {
  TempDir cwd;
  const std::string config = (source_dir() / "configs/figure9.yaml").string();
  const MarlRun plain = run_marl(cwd.path(), config + " --out a --progress-interval 0");
  ASSERT_EQ(plain.exit_code, 0) << plain.err;
  EXPECT_NE(plain.out.find("progress: tbvi 1/100000 (0.0%)"), std::string::npos) << plain.out;
  EXPECT_NE(plain.out.find(" eval "), std::string::npos);
  EXPECT_EQ(plain.out.find('\r'), std::string::npos);
  EXPECT_EQ(plain.err, "");
  const MarlRun quiet = run_marl(cwd.path(), config + " --out b --quiet --progress-interval 0");
  EXPECT_EQ(quiet.out, "");
  const std::string tty = cwd.path().string() + "/tty.txt";
  const std::string command = "script -qfc \"'" + std::string(MARL_RUN_BINARY) + "' " + config +
                              " --out " + cwd.path().string() + "/c --progress-interval 0\" " +
                              tty + " > /dev/null 2>&1";
  ASSERT_EQ(std::system(command.c_str()), 0);
  const std::string screen = read_text(tty);
  EXPECT_NE(screen.find("\r\033[Ktbvi "), std::string::npos) << screen.substr(0, 300);
  EXPECT_EQ(screen.find("progress: "), std::string::npos);
}

// A step learner's progress comes on the timer, not only at its evaluations (it used to print
// only there): with one evaluation at the end, --progress-interval 0 gives a line per step in a
// pipe, with no "eval" before there is one; on a terminal (script(1)) the line is redrawn every
// 0.1 s while the run goes on.
TEST(Cli, StepLearnersShowProgressBetweenEvaluations) {
  TempDir cwd;
  const std::string config = (source_dir() / "configs/dqn_gridworld.yaml").string() +
                             " algorithm.learning_starts=100 evaluation.episodes=2";
  const MarlRun plain =
      run_marl(cwd.path(), config + " algorithm.total_steps=2000 evaluation.every=2000 --out a " +
                               "--progress-interval 0");
  ASSERT_EQ(plain.exit_code, 0) << plain.err;
  std::istringstream lines(plain.out);
  int progress_lines = 0;
  for (std::string line; std::getline(lines, line);) {
    if (!line.starts_with("progress: dqn ")) continue;
    ++progress_lines;
    if (line.starts_with("progress: dqn 1999/2000 ")) {
      EXPECT_EQ(line.find(" eval "), std::string::npos) << line;
    }
  }
  EXPECT_GE(progress_lines, 2000) << plain.out.substr(0, 500);
  EXPECT_NE(plain.out.find("progress: dqn 2000/2000 (100.0%)"), std::string::npos);

  // Long enough for several redraws (a tenth of a second apart) in Release, and more under the
  // sanitizers, which run it slower.
  const std::string steps = kSanitized ? "5000" : "50000";
  const std::string tty = cwd.path().string() + "/tty.txt";
  const std::string command = "script -qfc \"'" + std::string(MARL_RUN_BINARY) + "' " + config +
                              " algorithm.total_steps=" + steps + " evaluation.every=" + steps +
                              " --out " + cwd.path().string() + "/b --progress-interval 0\" " +
                              tty + " > /dev/null 2>&1";
  ASSERT_EQ(std::system(command.c_str()), 0);
  const std::string screen = read_text(tty);
  int redraws_before_the_end = 0;
  for (auto at = screen.find("\r\033[Kdqn "); at != std::string::npos;
       at = screen.find("\r\033[Kdqn ", at + 1)) {
    const std::string line = screen.substr(at, screen.find('\r', at + 1) - at);
    if (line.find("/" + steps + " (100.0%)") == std::string::npos) ++redraws_before_the_end;
  }
  EXPECT_GE(redraws_before_the_end, 2) << screen.substr(0, 400);
}

TEST(Cli, ListShowsEveryComponentWithDefaults) {
  TempDir cwd;
  const MarlRun r = run_marl(cwd.path(), "--list");
  ASSERT_EQ(r.exit_code, 0);
  for (const char* expected :
       {"environment (choose with environment.type):", "  gridworld: ", "slip", "default 0.2",
        "real number in [0, 1]", "map", "required",
        "algorithm (choose with algorithm.type):", "  value_iteration: ", "gamma", "default 0.9",
        "max_iterations", "default 1000", "evaluation:", "episodes", "experiment:", "seed",
        // Where each algorithm runs (tests/core/test_registry.cpp holds it to the builds).
        "  pst: persistent search and track",
        "    has a tabular model (while its joint states fit a 32-bit index), a factored model, "
        "forbidden actions\n",
        "  value_iteration: tabular Q-value iteration over the explicit model (Algorithm 1)\n"
        "    runs on blocksworld, gridworld, matrix_game, pst (while its joint states fit a "
        "32-bit index), rendezvous (while its joint states fit a 32-bit index): it needs a "
        "tabular model\n",
        "    runs on blocksworld, cartpole, gridworld, matrix_game, rendezvous, tmaze, uav_team: "
        "it refuses forbidden actions\n",
        "  vdn: value decomposition: Q_tot = sum of per-agent utilities (Sunehag et al. 2018), "
        "with state_value plus a state value V(s)\n    runs on every environment\n"}) {
    EXPECT_NE(r.out.find(expected), std::string::npos) << expected << "\n" << r.out;
  }
  const MarlRun help = run_marl(cwd.path(), "--help");
  EXPECT_EQ(help.exit_code, 0);
  EXPECT_NE(help.out.find("usage: marl-run CONFIG.yaml"), std::string::npos);
}

// Every key another framework's name points to is a key of this project, under its section.
TEST(Cli, NamesFromOtherFrameworksPointToListedKeys) {
  TempDir cwd;
  const MarlRun r = run_marl(cwd.path(), "--list");
  ASSERT_EQ(r.exit_code, 0);
  const std::string list = "\n" + r.out;
  for (const std::string& target : foreign_key_targets()) {
    const std::string section = target.substr(0, target.find('.'));
    const std::string key = target.substr(target.find('.') + 1);
    const auto start = list.find("\n" + section + " ");
    const auto start_colon = list.find("\n" + section + ":");
    const auto at = std::min(start, start_colon);
    ASSERT_NE(at, std::string::npos) << target;
    // The section runs to the next line that starts in the first column.
    auto end = at + 1;
    do {
      end = list.find('\n', end + 1);
    } while (end != std::string::npos && end + 1 < list.size() && list[end + 1] == ' ');
    const std::string listing = list.substr(at, end == std::string::npos ? end : end - at);
    EXPECT_TRUE(
        listing.find("\n    " + key + " ") != std::string::npos ||
        (key == "type" && listing.find("choose with " + section + ".type") != std::string::npos))
        << target << " is not a key of the --list section";
  }
}

}  // namespace
}  // namespace marl
