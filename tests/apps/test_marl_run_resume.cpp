// marl-run resume: a run killed with -9 (after its first checkpoint, after its second, at a
// checkpoint being written, with its newest checkpoint corrupted or cut short) and resumed ends
// with the same curves.csv, model and summary metrics, byte for byte, as the run that was never
// interrupted.
#include <gtest/gtest.h>

#include <sys/wait.h>

#include <cstdlib>
#include <filesystem>
#include <fstream>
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
  return "[ $(cat " + out + "/curves.csv.partial 2> /dev/null | wc -l) -gt " +
         std::to_string(rows) + " ]";
}

// The summary's metrics object (the rest holds the folder's name and the wall time).
std::string metrics(const fs::path& run_dir) {
  const std::string text = read_text(run_dir / "summary.json");
  const auto begin = text.find("\"metrics\"");
  return text.substr(begin, text.find('}', begin) - begin);
}

void expect_same_run(const fs::path& a, const fs::path& b, const std::string& model) {
  ASSERT_TRUE(fs::is_regular_file(b / "summary.json")) << b;
  EXPECT_EQ(read_text(a / "curves.csv"), read_text(b / "curves.csv")) << b;
  EXPECT_EQ(read_text(a / model), read_text(b / model)) << b;
  EXPECT_EQ(metrics(a), metrics(b)) << b;
  for (const char* name : {"checkpoint.bin", "checkpoint.prev.bin", ".marl-run.lock"}) {
    EXPECT_FALSE(fs::exists(b / name)) << b << " kept " << name;
  }
}

struct Learner {
  std::string name, args, model;
  int rows_between;  // a curve length between the second and third checkpoints
};

std::vector<Learner> learners() {
  const std::string configs = (source_dir() / "configs").string() + "/";
  return {
      {"vi", configs + "blocksworld.yaml evaluation.episodes=10 experiment.checkpoint_every=2",
       "values.csv", 5},
      {"dqn",
       configs + "dqn_gridworld.yaml algorithm.total_steps=30000 evaluation.every=1000 "
                 "experiment.checkpoint_every=2500",
       "model.bin", 6},
      {"per",
       configs + "cartpole_dqn.yaml algorithm.total_steps=9000 evaluation.every=1000 "
                 "evaluation.episodes=5 experiment.checkpoint_every=1000",
       "model.bin", 3},
  };
}

TEST(Resume, KilledRunsEndAsIfNeverStopped) {
  TempDir cwd;
  const fs::path d = cwd.path();
  for (const auto& l : learners()) {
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
      expect_same_run(d / l.name, d / out, l.model);
    }
  }
}

// The newest checkpoint damaged: resume passes over it to the one before, with the same end.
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
    expect_same_run(d / "whole", d / out, l.model);
  }
}

// What cannot be resumed says so in one line, exit 2: a finished run, a run still going, an
// algorithm without checkpoints, a folder without a run.
TEST(Resume, RefusesWhatCannotBeResumed) {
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
  // TBVI writes no checkpoints: its killed run (here: its summary gone) is refused, not restarted
  // silently.
  ASSERT_EQ(run_marl(d, configs + "figure9.yaml --quiet --out tbvi").exit_code, 0);
  fs::remove(d / "tbvi/summary.json");
  r = run_marl(d, "resume tbvi");
  EXPECT_EQ(r.exit_code, 2);
  EXPECT_EQ(r.err,
            "tbvi: error: algorithm 'tbvi' writes no checkpoints, so its run cannot be resumed; "
            "run it again\n");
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
