// marl-run resume, for every learner (and the same learners on one thread and on three): a run
// killed with -9 (after its first checkpoint, after its second, at a checkpoint being written, with
// its newest checkpoint corrupted or cut short) and resumed ends with the same curves.csv, model
// and summary metrics, byte for byte, as the run that was never interrupted.
#include <gtest/gtest.h>

#include <sys/wait.h>

#include <algorithm>
#include <array>
#include <cstdlib>
#include <filesystem>
#include <fstream>
#include <sstream>
#include <string>
#include <vector>

#include "test_support.hpp"

namespace marl {
namespace {

namespace fs = std::filesystem;
using testing::MarlRun;
using testing::read_text;
using testing::run_marl;
using testing::shell;
using testing::source_dir;
using testing::TempDir;

// Starts marl-run with `args --out out` and kills it with -9 as soon as the shell test
// `condition` holds (polling every 2 ms), or when it ends by itself first.
void kill_when(const fs::path& cwd, const std::string& args, const std::string& out,
               const std::string& condition) {
  ASSERT_EQ(shell(cwd, "'" + std::string(MARL_RUN_BINARY) + "' " + args + " --quiet --out " + out +
                           " & pid=$!; while kill -0 $pid 2> /dev/null && ! " + condition +
                           "; do sleep 0.002; done; kill -9 $pid 2> /dev/null; "
                           "wait $pid 2> /dev/null; true"),
            0);
}

std::string exists(const std::string& file) {
  return "[ -e " + file + " ]";
}

// The curve has at least `rows` rows: a moment between two checkpoints.
std::string rows_at_least(const std::string& out, int rows) {
  return "[ \"$(wc -l < " + out + "/curves.csv.partial 2> /dev/null)\" -gt " +
         std::to_string(rows) + " ] 2> /dev/null";
}

// The summary's metrics object (the rest holds the folder's name and the wall time), without the
// metrics that measure the machine rather than the run.
std::string metrics(const fs::path& run_dir) {
  const std::string text = read_text(run_dir / "summary.json");
  const auto begin = text.find("\"metrics\"");
  std::istringstream lines(text.substr(begin, text.find('}', begin) - begin));
  std::string kept, line;
  while (std::getline(lines, line)) {
    if (line.find("\"seconds_per_sweep\"") == std::string::npos &&
        line.find("\"peak_memory_bytes\"") == std::string::npos) {
      kept += line + '\n';
    }
  }
  return kept;
}

// Every file of the uninterrupted run `a` (the curve, the models, values and policy) is in `b`
// with the same bytes, and the summaries have the same metrics; the resolved config too unless
// the runs were configured apart (`same_config` false).
void expect_same_run(const fs::path& a, const fs::path& b, bool same_config = true) {
  ASSERT_TRUE(fs::is_regular_file(b / "summary.json")) << b;
  int compared = 0;
  for (const auto& entry : fs::directory_iterator(a)) {
    const std::string name = entry.path().filename().string();
    // Wall-clock times are not results.
    if (name == "summary.json" || name.ends_with("_wall.csv")) continue;
    if (!same_config && name == "config.resolved.yaml") continue;
    if (entry.is_directory()) {  // inputs/: the copies of the files the run read
      for (const auto& file : fs::directory_iterator(entry.path())) {
        EXPECT_EQ(read_text(file.path()), read_text(b / name / file.path().filename()))
            << b / name / file.path().filename();
      }
      continue;
    }
    EXPECT_EQ(read_text(entry.path()), read_text(b / name)) << b / name;
    ++compared;
  }
  EXPECT_GE(compared, same_config ? 2 : 1) << a;  // the config and the curve at least
  EXPECT_EQ(metrics(a), metrics(b)) << b;
  // Nothing else: no checkpoint, lock or half-written file is left behind.
  for (const auto& entry : fs::directory_iterator(b)) {
    EXPECT_TRUE(fs::exists(a / entry.path().filename())) << b << " kept " << entry.path();
  }
}

struct Learner {
  std::string name, args;
  int rows_between;  // a curve length between the second and third checkpoints
};

// gtest names a case by its learner.
[[maybe_unused]] void PrintTo(const Learner& l, std::ostream* os) {
  *os << l.name;
}

// Every resumable learner, on a run of about a second with several checkpoints.
std::vector<Learner> learners() {
  const std::string configs = (source_dir() / "configs").string() + "/";
  const std::string pst_tbvi = configs +
                               "pst_tbvi.yaml algorithm.max_trajectories=3000 evaluation.every=300 "
                               "experiment.checkpoint_every=500";
  const std::string team = configs +
                           "team_rendezvous.yaml algorithm.total_steps=8000 evaluation.every=500 "
                           "evaluation.episodes=20 experiment.checkpoint_every=1500";
  return {
      {"vi", configs + "blocksworld.yaml evaluation.episodes=10 experiment.checkpoint_every=2", 5},
      {"dqn",
       configs + "dqn_gridworld.yaml algorithm.total_steps=30000 evaluation.every=1000 "
                 "experiment.checkpoint_every=2500",
       6},
      // Copies of the environment stepped on two threads: each copy's episode in the checkpoint,
      // and the episodes and update statistics of a train.csv row part-way.
      {"dqn-copies",
       configs + "dqn_gridworld.yaml algorithm.total_steps=30000 evaluation.every=1000 "
                 "experiment.checkpoint_every=2500 algorithm.envs=3 algorithm.env_threads=2 "
                 "experiment.train_log_every=700",
       6},
      {"per",
       configs + "cartpole_dqn.yaml algorithm.total_steps=9000 evaluation.every=1000 "
                 "evaluation.episodes=5 experiment.checkpoint_every=1000",
       3},
      {"tbvi", configs + "figure9.yaml experiment.checkpoint_every=20", 50},
      {"tbvi-tabular-pst", pst_tbvi, 1250},
      {"tbvi-linear", pst_tbvi + " algorithm.representation=linear algorithm.alpha=0.05", 1250},
      // 20,000 trajectories, about half a second: 800 took 70 ms, and a quiet machine finished
      // the run between the second checkpoint and the poller's kill.
      {"tbvi-network",
       configs +
           "tbvi_network.yaml algorithm.max_trajectories=20000 experiment.checkpoint_every=1000",
       2500},
      {"nfq", configs + "nfq_gridworld.yaml algorithm.iterations=8 experiment.checkpoint_every=2",
       5},
      {"nfq-copies",
       configs + "nfq_gridworld.yaml algorithm.iterations=8 experiment.checkpoint_every=2 "
                 "algorithm.envs=3 algorithm.env_threads=2",
       5},
      {"factored-vi", configs + "pst3.yaml environment.agents=2 experiment.checkpoint_every=20",
       50},
      {"vdn", team, 8},
      {"iql", team + " algorithm.type=iql", 8},
      {"vdn-copies", team + " algorithm.envs=3 algorithm.env_threads=2", 8},
      // Recurrent agents: each copy's agents' states, its ring of team steps and their episode
      // indices in the checkpoint; chunks with burn-in, QMIX's mixer on every step; PopArt's
      // statistics.
      {"qmix-gru-popart",
       team + " algorithm.type=qmix 'network.layers=[{dense: 32, activation: relu}, {gru: 16}]' "
              "algorithm.sequence_length=10 algorithm.burn_in=5 algorithm.envs=2 "
              "algorithm.batch_size=8 algorithm.value_normalization=true",
       8},
      // Lambda-returns of feed-forward utilities: the chunks' ring of team steps with no
      // recurrent state (0-row states) in the checkpoint.
      {"vdn-td-lambda",
       team + " algorithm.td_lambda=0.5 algorithm.sequence_length=8 algorithm.batch_size=4 "
              "algorithm.envs=2",
       8},
      // VDN's state value V(s): the mixer's network and its optimizer in the checkpoint.
      {"vdn-state-value", team + " algorithm.state_value=16", 8},
      // The reward scaler's statistics and each copy's return so far, and PopArt's statistics
      // (the utilities rescaled with them), in the checkpoint.
      {"vdn-reward-scaling-popart",
       team + " algorithm.envs=2 algorithm.reward_scaling=true algorithm.value_normalization=true",
       8},
      // Each copy's steps still waiting for their n-step returns are in the checkpoint.
      {"vdn-n-step", team + " algorithm.envs=2 algorithm.n_step=4", 8},
      // PopArt's statistics in the checkpoint (both networks' rescaled layers with them).
      {"dqn-popart",
       configs + "dqn_gridworld.yaml algorithm.total_steps=30000 evaluation.every=1000 "
                 "experiment.checkpoint_every=2500 algorithm.value_normalization=true",
       6},
      {"dqn-n-step",
       configs + "dqn_gridworld.yaml algorithm.total_steps=30000 evaluation.every=1000 "
                 "experiment.checkpoint_every=2500 algorithm.n_step=3",
       6},
      // Weighted QMIX: the unrestricted Q*^ and its target and optimizer in the checkpoint, and
      // PopArt's statistics, by which Q*^ is rescaled too.
      {"ow-qmix-popart",
       configs + "nonmonotonic.yaml algorithm.total_steps=6000 experiment.checkpoint_every=1000 "
                 "algorithm.central_hidden=64 algorithm.value_normalization=true",
       5},
      // Deep recurrent Q-learning: each copy's gru state and each copy's ring of episode steps
      // (their in-episode indices included) in the checkpoint; chunks with burn-in.
      {"drqn",
       configs + "tmaze_drqn.yaml algorithm.total_steps=40000 evaluation.every=2000 "
                 "evaluation.episodes=20 experiment.checkpoint_every=3000 algorithm.envs=2 "
                 "algorithm.env_threads=2 algorithm.sequence_length=8 algorithm.burn_in=4 "
                 "algorithm.batch_size=8 'network.layers=[{gru: 16}]'",
       5},
      // Centrally weighted: Q*^ at the greedy joint action in every weight.
      {"cw-qmix",
       configs + "nonmonotonic.yaml algorithm.type=cw_qmix algorithm.total_steps=6000 "
                 "experiment.checkpoint_every=1000 algorithm.central_hidden=64",
       5},
      {"qmix-per",
       configs + "two_step.yaml algorithm.total_steps=6000 experiment.checkpoint_every=1000 "
                 "replay.prioritized=true",
       5},
      // 16,000 steps: the last case's kill point (6 rows) leaves 10,000 steps, not 2,000, so the
      // poller of a loaded machine still catches the run between two checkpoints.
      {"pg",
       configs + "pg_rendezvous.yaml algorithm.total_steps=16000 evaluation.every=1000 "
                 "evaluation.episodes=20 experiment.checkpoint_every=1500",
       5},
      // PopArt's statistics in the checkpoint (the critic's rescaled layer with the networks).
      {"pg-value-norm",
       configs + "pg_rendezvous.yaml algorithm.total_steps=16000 evaluation.every=1000 "
                 "evaluation.episodes=20 experiment.checkpoint_every=1500 "
                 "algorithm.value_normalization=true algorithm.envs=2 algorithm.pipeline=true",
       5},
      // A gru actor: each copy's state as it acts and the states the rollout's chunks start
      // from in the checkpoint (a rollout part-way); episodes restart it within a chunk.
      {"pg-gru",
       configs + "pg_rendezvous.yaml algorithm.total_steps=120000 evaluation.every=2000 "
                 "evaluation.episodes=20 experiment.checkpoint_every=7500 algorithm.envs=2 "
                 "'network.layers=[{dense: 32, activation: relu}, {gru: 32}]'",
       5},
      {"pg-copies",
       configs + "pg_rendezvous.yaml algorithm.total_steps=16000 evaluation.every=1000 "
                 "evaluation.episodes=20 experiment.checkpoint_every=1500 algorithm.envs=3 "
                 "algorithm.env_threads=2",
       5},
      // Pipelined (round k + 1 collected while round k is learned from, on two threads where
      // there are): a checkpoint holds the round still to learn from, and the pg one a rollout
      // part-way.
      {"dqn-pipeline",
       configs + "dqn_gridworld.yaml algorithm.total_steps=30000 evaluation.every=1000 "
                 "experiment.checkpoint_every=2500 algorithm.envs=3 algorithm.pipeline=true",
       6},
      {"vdn-pipeline", team + " algorithm.envs=3 algorithm.pipeline=true", 8},
      {"qmix-pipeline",
       configs + "two_step.yaml algorithm.total_steps=6000 experiment.checkpoint_every=1000 "
                 "algorithm.envs=2 algorithm.pipeline=true",
       5},
      {"pg-pipeline",
       configs + "pg_rendezvous.yaml algorithm.total_steps=16000 evaluation.every=1000 "
                 "evaluation.episodes=20 experiment.checkpoint_every=1500 algorithm.envs=3 "
                 "algorithm.pipeline=true experiment.train_log_every=700",
       5},
      // Each vehicle on its own credit, read from the copy it stores from.
      {"iql-credit",
       configs + "uav_team.yaml algorithm.type=iql algorithm.credit=true algorithm.reward=own "
                 "algorithm.total_steps=3000 algorithm.learning_starts=200 evaluation.every=250 "
                 "evaluation.episodes=2 experiment.checkpoint_every=600 algorithm.envs=2 "
                 "algorithm.pipeline=true",
       3},
      {"pg-centralized",
       configs +
           "pg_two_step.yaml algorithm.execution=centralized experiment.checkpoint_every=3000",
       7},
  };
}

// A test's name from its learner's ("tbvi-network" -> tbvi_network).
std::string learner_name(const ::testing::TestParamInfo<Learner>& info) {
  std::string name = info.param.name;
  for (char& c : name) {
    if (c == '-') c = '_';
  }
  return name;
}

class ResumeOf : public ::testing::TestWithParam<Learner> {};

TEST_P(ResumeOf, KilledRunsEndAsIfNeverStopped) {
  TempDir cwd;
  const fs::path d = cwd.path();
  const Learner& l = GetParam();
  ASSERT_EQ(run_marl(d, l.args + " --quiet --out " + l.name).exit_code, 0) << l.name;
  // Killed just after the first checkpoint, after the second (a previous one kept), and
  // between two checkpoints (rows written after the newest one are cut and written again).
  for (int k = 0; k < 3; ++k) {
    const std::string out = l.name + "-killed" + std::to_string(k);
    const std::string condition = k == 0   ? exists(out + "/checkpoint.bin")
                                  : k == 1 ? exists(out + "/checkpoint.prev.bin")
                                           : rows_at_least(out, l.rows_between);
    kill_when(d, l.args, out, condition);
    ASSERT_FALSE(fs::exists(d / out / "summary.json")) << out << " finished before the kill";
    const MarlRun resumed = run_marl(d, "resume " + out + " --quiet");
    ASSERT_EQ(resumed.exit_code, 0) << out << ": " << resumed.err;
    expect_same_run(d / l.name, d / out);
  }
}

// One test per learner, so that they run side by side.
INSTANTIATE_TEST_SUITE_P(Every, ResumeOf, ::testing::ValuesIn(learners()), learner_name);

// The newest checkpoint damaged: resume passes over it to the one before, with the same end.
// Threads share out sweeps, model building and evaluation episodes, never what a run computes:
// every learner writes the same bytes on one thread and on three.
class ThreadsOf : public ::testing::TestWithParam<Learner> {};

TEST_P(ThreadsOf, TheSameBytesOnOneThreadAndOnThree) {
  TempDir cwd;
  const fs::path d = cwd.path();
  const Learner& l = GetParam();
  ASSERT_EQ(run_marl(d, l.args + " experiment.threads=1 --quiet --out one").exit_code, 0);
  ASSERT_EQ(run_marl(d, l.args + " experiment.threads=3 --quiet --out three").exit_code, 0);
  expect_same_run(d / "one", d / "three", false);
}

INSTANTIATE_TEST_SUITE_P(Every, ThreadsOf, ::testing::ValuesIn(learners()), learner_name);

// A run folder carries the files it read (inputs/, named so in config.resolved.yaml): killed,
// moved to another place with its config and map gone from where they were, it resumes to the
// uninterrupted run, and its resolved config runs again to the same curve.
TEST(Resume, AMovedRunFolderResumesAndRerunsWithoutItsSources) {
  TempDir cwd;
  const fs::path d = cwd.path();
  fs::create_directories(d / "src/maps");
  fs::copy_file(source_dir() / "configs/dqn_gridworld.yaml", d / "src/run.yaml");
  fs::copy_file(source_dir() / "configs/maps/4x3.txt", d / "src/maps/4x3.txt");
  // 10,000 steps: killed after its second checkpoint, 8,000 steps are left to catch it in (the
  // whole config's 30,000 took two and a half minutes under the sanitizers, three times over).
  const std::string args =
      "src/run.yaml algorithm.total_steps=10000 evaluation.every=1000 "
      "experiment.checkpoint_every=1000 optimizer.decay_steps=10000";
  ASSERT_EQ(run_marl(d, args + " --quiet --out whole").exit_code, 0);
  kill_when(d, args, "killed", exists("killed/checkpoint.prev.bin"));
  ASSERT_TRUE(fs::exists(d / "killed/checkpoint.bin"));
  EXPECT_EQ(read_text(d / "killed/inputs/4x3.txt"),
            read_text(source_dir() / "configs/maps/4x3.txt"));
  EXPECT_NE(read_text(d / "killed/config.resolved.yaml").find("  map: inputs/4x3.txt\n"),
            std::string::npos);
  fs::remove_all(d / "src");
  fs::create_directories(d / "elsewhere");
  fs::rename(d / "killed", d / "elsewhere/moved");
  const MarlRun resumed = run_marl(d, "resume elsewhere/moved --quiet");
  ASSERT_EQ(resumed.exit_code, 0) << resumed.err;
  expect_same_run(d / "whole", d / "elsewhere/moved");
  ASSERT_EQ(run_marl(d, "elsewhere/moved/config.resolved.yaml --quiet --out again").exit_code, 0);
  EXPECT_EQ(read_text(d / "whole/curves.csv"), read_text(d / "again/curves.csv"));
  EXPECT_EQ(run_marl(d, "eval elsewhere/moved --episodes 2").exit_code, 0);
  // summary.json's checksums cover the copies: an edited map is refused as an edited model is.
  std::ofstream(d / "elsewhere/moved/inputs/4x3.txt", std::ios::app) << "\n";
  const MarlRun edited = run_marl(d, "eval elsewhere/moved");
  EXPECT_EQ(edited.exit_code, 2);
  EXPECT_NE(edited.err.find("inputs/4x3.txt: error: changed since the run wrote it"),
            std::string::npos)
      << edited.err;
}

TEST(Resume, ADamagedCheckpointFallsBackToThePreviousOne) {
  TempDir cwd;
  const fs::path d = cwd.path();
  const Learner l = learners()[1];
  ASSERT_EQ(run_marl(d, l.args + " --quiet --out whole").exit_code, 0);
  for (const char* damage : {"corrupt", "truncate"}) {
    const std::string out = std::string(damage);
    kill_when(d, l.args, out, exists(out + "/checkpoint.prev.bin"));
    const fs::path newest = d / out / "checkpoint.bin";
    ASSERT_TRUE(fs::exists(newest));
    std::string bytes = read_text(newest);
    if (std::string(damage) == "corrupt") {
      bytes[bytes.size() / 2] ^= 0x40;
    } else {
      bytes.resize(bytes.size() / 3);
    }
    std::ofstream(newest, std::ios::binary | std::ios::trunc) << bytes;
    const MarlRun resumed = run_marl(d, "resume " + out);
    ASSERT_EQ(resumed.exit_code, 0) << resumed.err;
    EXPECT_NE(resumed.out.find("resuming from " + out + "/checkpoint.prev.bin"), std::string::npos)
        << resumed.out;
    expect_same_run(d / "whole", d / out);
  }
}

// Killed while a checkpoint was written: cut short in checkpoint.new.tmp, which resume removes,
// or complete as checkpoint.new but not yet renamed (the one before moved to checkpoint.prev.bin,
// checkpoint.bin not there), which resume takes. A folder in either state, made from one killed
// after its second checkpoint, ends as the uninterrupted run; so does one whose
// train_wall.csv.partial is gone (only its rows' times are lost, and summary.json counts them).
TEST(Resume, AKillDuringACheckpointWriteLosesNothing) {
  TempDir cwd;
  const fs::path d = cwd.path();
  const Learner l = learners()[1];
  ASSERT_EQ(run_marl(d, l.args + " --quiet --out whole").exit_code, 0);
  for (const std::string state : {"half-written", "written"}) {
    const std::string out = state;
    kill_when(d, l.args, out, exists(out + "/checkpoint.prev.bin"));
    const fs::path bin = d / out / "checkpoint.bin", fresh = d / out / "checkpoint.new",
                   partial = d / out / "checkpoint.new.tmp";
    ASSERT_TRUE(fs::exists(bin));
    std::string expected;
    if (state == "half-written") {
      const std::string bytes = read_text(bin);
      std::ofstream(partial, std::ios::binary) << bytes.substr(0, bytes.size() / 2);
      expected = "checkpoint.bin";
    } else {
      fs::rename(bin, fresh);
      expected = "checkpoint.new";
    }
    const MarlRun resumed = run_marl(d, "resume " + out);
    ASSERT_EQ(resumed.exit_code, 0) << resumed.err;
    EXPECT_NE(resumed.out.find("resuming from " + out + "/" + expected), std::string::npos)
        << resumed.out;
    expect_same_run(d / "whole", d / out);
    EXPECT_FALSE(fs::exists(fresh));
    EXPECT_FALSE(fs::exists(partial));
  }
  // train_wall.csv lost as well: its rows' times up to the checkpoint are NaN, and counted.
  kill_when(d, l.args, "train-wall", exists("train-wall/checkpoint.prev.bin"));
  fs::remove(d / "train-wall/train_wall.csv.partial");
  const MarlRun resumed = run_marl(d, "resume train-wall");
  ASSERT_EQ(resumed.exit_code, 0) << resumed.err;
  expect_same_run(d / "whole", d / "train-wall");
  const std::string summary = read_text(d / "train-wall/summary.json");
  EXPECT_NE(summary.find("\"train_wall_times_lost_rows\": "), std::string::npos) << summary;
  EXPECT_EQ(summary.find("\"wall_times_lost_rows\": "), std::string::npos) << summary;
  EXPECT_EQ(testing::read_curve(d / "train-wall/train_wall.csv").size(),
            testing::read_curve(d / "whole/train.csv").size());
}

// Replaces the first `from` in `file` by `to`.
void edit(const fs::path& file, const std::string& from, const std::string& to) {
  std::string text = read_text(file);
  const auto at = text.find(from);
  ASSERT_NE(at, std::string::npos) << from;
  text.replace(at, from.size(), to);
  std::ofstream(file, std::ios::trunc) << text;
}

// A killed run resumes as it was configured: an edited config.resolved.yaml (gamma, the budget)
// is refused in one line naming the key (it used to give a hybrid run that said "completed"),
// and undone it resumes to the uninterrupted run's bytes. A lost curves_wall.csv.partial costs
// only the wall times up to the checkpoint (it used to end the resume as "failed"), and with every
// checkpoint corrupt the run starts over saying which files were passed over and why.
TEST(Resume, AnEditedConfigIsRefusedAndLostWallTimesOrCheckpointsAreSaid) {
  TempDir cwd;
  const fs::path d = cwd.path();
  // Tabular TBVI, whose checkpoints come every 20 trajectories: the same machinery as a network
  // learner's, in seconds under the sanitizers (DQN's five runs took three minutes there).
  const Learner l = learners()[4];
  ASSERT_EQ(run_marl(d, l.args + " --quiet --out whole").exit_code, 0);
  kill_when(d, l.args, "edited", exists("edited/checkpoint.prev.bin"));
  fs::copy(d / "edited", d / "lost-wall", fs::copy_options::recursive);
  fs::copy(d / "edited", d / "corrupt", fs::copy_options::recursive);
  const fs::path config = d / "edited/config.resolved.yaml";
  const std::string original = read_text(config);
  for (const auto& [from, to, key] : std::vector<std::array<std::string, 3>>{
           {"gamma: 0.8", "gamma: 0.9", "algorithm.gamma"},
           {"max_trajectories: 100000", "max_trajectories: 200000",
            "algorithm.max_trajectories"}}) {
    edit(config, from, to);
    const MarlRun refused = run_marl(d, "resume edited");
    EXPECT_EQ(refused.exit_code, 2) << refused.err;
    const std::string value_then = from.substr(from.find(": ") + 2);
    const std::string value_now = to.substr(to.find(": ") + 2);
    EXPECT_NE(refused.err.find("config.resolved.yaml:"), std::string::npos) << refused.err;
    EXPECT_NE(refused.err.find(": error: " + key + ": changed since the run's last checkpoint (" +
                               value_then + " then, " + value_now + " now)"),
              std::string::npos)
        << refused.err;
    EXPECT_EQ(std::count(refused.err.begin(), refused.err.end(), '\n'), 1) << refused.err;
    EXPECT_FALSE(fs::exists(d / "edited/summary.json"));
    std::ofstream(config, std::ios::trunc) << original;
  }
  MarlRun r = run_marl(d, "resume edited");
  ASSERT_EQ(r.exit_code, 0) << r.err;
  expect_same_run(d / "whole", d / "edited");

  fs::remove(d / "lost-wall/curves_wall.csv.partial");
  r = run_marl(d, "resume lost-wall");
  ASSERT_EQ(r.exit_code, 0) << r.err;
  expect_same_run(d / "whole", d / "lost-wall");
  EXPECT_NE(read_text(d / "lost-wall/summary.json").find("\"wall_times_lost_rows\": "),
            std::string::npos);
  EXPECT_EQ(testing::read_curve(d / "lost-wall/curves_wall.csv").size(),
            testing::read_curve(d / "whole/curves.csv").size());

  for (const char* name : {"checkpoint.bin", "checkpoint.prev.bin"}) {
    std::string bytes = read_text(d / "corrupt" / name);
    bytes[bytes.size() / 2] ^= 0x40;
    std::ofstream(d / "corrupt" / name, std::ios::binary | std::ios::trunc) << bytes;
  }
  r = run_marl(d, "resume corrupt");
  ASSERT_EQ(r.exit_code, 0) << r.err;
  EXPECT_NE(r.out.find("marl-run: no usable checkpoint (checkpoint.bin: corrupt: its checksum does "
                       "not match (truncated or overwritten); checkpoint.prev.bin: corrupt: its "
                       "checksum does not match (truncated or overwritten))"),
            std::string::npos)
      << r.out;
  EXPECT_NE(r.out.find("running it again from the start"), std::string::npos) << r.out;
  expect_same_run(d / "whole", d / "corrupt");
}

// What cannot be resumed says so in one line, exit 2: a finished run, a run still going, a
// folder without a run; a run of an algorithm without checkpoints starts again.
TEST(Resume, RefusesWhatCannotBeResumedAndRestartsWhatHasNoCheckpoint) {
  TempDir cwd;
  const fs::path d = cwd.path();
  const std::string configs = (source_dir() / "configs").string() + "/";
  ASSERT_EQ(run_marl(d, configs + "quickstart.yaml --quiet --out done").exit_code, 0);
  MarlRun r = run_marl(d, "resume done");
  EXPECT_EQ(r.exit_code, 2);
  EXPECT_EQ(r.err, "done: error: the run has finished (completed); nothing to resume\n");
  r = run_marl(d, "resume nowhere");
  EXPECT_EQ(r.exit_code, 2);
  EXPECT_EQ(r.err, "nowhere: error: not a run folder (it has no config.resolved.yaml)\n");
  // A baseline learns nothing and writes no checkpoints: its killed run (here: its summary and
  // curve gone, a half-written file left) runs again from the start, to the same bytes.
  ASSERT_EQ(run_marl(d, configs + "uav_team_patrol.yaml evaluation.episodes=2 --quiet --out patrol")
                .exit_code,
            0);
  fs::copy(d / "patrol", d / "patrol-killed", fs::copy_options::recursive);
  fs::remove(d / "patrol-killed/summary.json");
  fs::rename(d / "patrol-killed/curves.csv", d / "patrol-killed/curves.csv.partial");
  std::ofstream(d / "patrol-killed/summary.json.tmp") << "{";
  r = run_marl(d, "resume patrol-killed");
  EXPECT_EQ(r.exit_code, 0) << r.err;
  EXPECT_NE(r.out.find("marl-run: no checkpoint (this algorithm writes none); running it again "
                       "from the start"),
            std::string::npos)
      << r.out;
  expect_same_run(d / "patrol", d / "patrol-killed");
  EXPECT_FALSE(fs::exists(d / "patrol-killed/summary.json.tmp"));
  // A run that is still going keeps its folder.
  const Learner l = learners()[2];
  ASSERT_EQ(
      shell(d, "'" + std::string(MARL_RUN_BINARY) + "' " + l.args +
                   " --quiet --out live & pid=$!; while [ ! -e live/checkpoint.bin ]; do "
                   "sleep 0.002; done; '" +
                   MARL_RUN_BINARY + "' resume live 2> live.err; echo $? > live.rc; wait $pid"),
      0);
  EXPECT_EQ(read_text(d / "live.rc"), "2\n");
  EXPECT_EQ(read_text(d / "live.err"),
            "live: error: the run is still going (another process holds its lock); resume only a "
            "run that was killed\n");
  EXPECT_NE(read_text(d / "live/summary.json").find("\"status\": \"completed\""),
            std::string::npos);
}

}  // namespace
}  // namespace marl
