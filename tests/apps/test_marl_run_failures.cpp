// What marl-run does when things go wrong: a run that diverges, two runs racing for one folder,
// a folder that cannot hold a run, a full disk, memory that a config asks for and cannot have, a
// run killed while it writes its video, artifacts changed after the run, hostile input. Each test
// failed before its fix.
#include <gtest/gtest.h>

#include <sys/stat.h>
#include <sys/wait.h>
#include <unistd.h>

#include <cmath>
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
using testing::kSanitized;
using testing::MarlRun;
using testing::read_text;
using testing::run_marl;
using testing::shell;
using testing::source_dir;
using testing::summary_number;
using testing::summary_value;
using testing::TempDir;

std::string config(const std::string& name) {
  return (source_dir() / "configs" / name).string();
}

bool one_line(const std::string& text) {
  return !text.empty() && text.find('\n') == text.size() - 1;
}

// `text` without its lines that are warnings ("file:line:col: warning: ...").
std::string without_warnings(const std::string& text) {
  std::istringstream lines(text);
  std::string kept;
  for (std::string line; std::getline(lines, line);) {
    if (line.find(": warning: ") == std::string::npos) kept += line + "\n";
  }
  return kept;
}

// marl-run under bash, after `setup` (ulimit, trap), in `cwd`; its exit code. Its stderr goes
// through a pipe to `name`.err, so that a file size limit does not silence it too.
int limited_run(const fs::path& cwd, const std::string& setup, const std::string& args,
                const std::string& name) {
  return shell(cwd, "bash -c \"set -o pipefail; (" + setup + "; exec '" + MARL_RUN_BINARY + "' " +
                        args + ") 2>&1 > /dev/null | cat > " + name + ".err\"");
}

// Every learner stops at the first non-finite loss, value or parameter: exit 1, one line on
// stderr, status "diverged" with the step and the quantity in summary.json, and the curve up to
// there kept under its real name (a learning rate of 1e10 and rewards of 1e308 used to finish as
// "completed" with NaN in every row, and prioritized replay died in the sum tree). Returns that
// overflow in the evaluation are a divergence too (a step reward of -1e307 used to be
// "completed", converged, with -inf in the curve). A goal cell of 1e308 overflows nothing but
// the sums of the evaluation, whose mean and spread are then taken from scaled returns: VI and
// tabular TBVI finish with returns near 1e308 (they used to show -inf, then to be called
// diverged).
TEST(Failures, DivergenceStopsTheRunAndKeepsItsCurve) {
  TempDir cwd;
  const std::string steps = " algorithm.total_steps=3000 evaluation.every=500";
  { std::ofstream(cwd.path() / "big.txt") << "0 0 0 3=1e308\n0 1 0 4\n2 0 0 0\n"; }
  const std::string big_goal = " environment.map=" + (cwd.path() / "big.txt").string();
  const std::vector<std::pair<std::string, std::string>> runs = {
      {"dqn", config("dqn_gridworld.yaml") + steps + " optimizer.learning_rate=1e10"},
      {"per", config("cartpole_dqn.yaml") + steps + " optimizer.learning_rate=1e10"},
      {"nfq", config("nfq_gridworld.yaml") + " optimizer.learning_rate=1e10"},
      {"tbvi_net", config("tbvi_network.yaml") + " optimizer.learning_rate=1e10"},
      {"vi", config("quickstart.yaml") + " environment.step_reward=1e308 "
                                         "environment.goal_reward=1e308"},
      {"vdn", config("team_rendezvous.yaml") + steps + " optimizer.learning_rate=1e10"},
      {"pg", config("pg_rendezvous.yaml") + steps + " optimizer.learning_rate=1e10"},
      // Finite parameters with infinite logits: "failed" (no valid action) before.
      {"pg_1e12", config("pg_rendezvous.yaml") + steps + " optimizer.learning_rate=1e12"},
      {"vi_return", config("quickstart.yaml") + " environment.step_reward=-1e307"},
  };
  for (const auto& [name, args] : runs) {
    const MarlRun r = run_marl(cwd.path(), args + " --quiet --out " + name);
    EXPECT_EQ(r.exit_code, 1) << name << ": " << r.err;
    // One line for the divergence, after the run's warnings (these runs shorten the budget).
    EXPECT_TRUE(one_line(without_warnings(r.err))) << name << ": " << r.err;
    EXPECT_NE(r.err.find("marl-run: the run diverged at "), std::string::npos) << r.err;
    const fs::path dir = cwd.path() / name;
    EXPECT_EQ(summary_value(dir, "status"), "diverged") << name;
    const std::string at = summary_value(dir, "diverged_at");
    EXPECT_FALSE(at.empty()) << name;
    EXPECT_FALSE(summary_value(dir, "diverged_quantity").empty()) << name;
    ASSERT_TRUE(fs::is_regular_file(dir / "curves.csv")) << name;
    EXPECT_FALSE(fs::exists(dir / "curves.csv.partial")) << name;
    // Every row of the curve comes from before (or at) the divergence.
    const auto curve = testing::read_curve(dir / "curves.csv");
    if (!curve.empty()) {
      const auto& last = curve.back();
      const std::string unit = summary_value(dir, "diverged_unit");
      const auto column = last.count(unit) ? unit : last.begin()->first;
      EXPECT_LE(last.at(column), std::stod(at)) << name;
    }
    // There is no final model to evaluate.
    const MarlRun eval = run_marl(cwd.path(), "eval " + name);
    EXPECT_EQ(eval.exit_code, 2) << name;
  }
  for (const auto& [name, args] : {std::pair{"vi_goal_cell", config("quickstart.yaml")},
                                   std::pair{"tbvi_goal_cell", config("figure9.yaml")}}) {
    const MarlRun r = run_marl(cwd.path(), args + big_goal + " --quiet --out " + name);
    EXPECT_EQ(r.exit_code, 0) << name << ": " << r.err;
    const std::string curve = read_text(cwd.path() / name / "curves.csv");
    EXPECT_EQ(curve.find("inf"), std::string::npos) << name << ": " << curve;
    EXPECT_EQ(curve.find("nan"), std::string::npos) << name << ": " << curve;
    const fs::path dir = cwd.path() / name;
    const std::string summary = read_text(dir / "summary.json");
    EXPECT_GT(summary_number(dir, "metrics.eval_return_mean"), 9e307) << name << ": " << summary;
    EXPECT_GT(summary_number(dir, "metrics.eval_return_std"), 0) << name << ": " << summary;
  }
}

// A minibatch larger than the replay memory is refused in one line by every learner with one
// (they used to accept it), and NFQ fits a transition set smaller than its batch as one batch (it
// used to fit nothing and end "diverged" on a NaN loss at iteration 1).
TEST(Failures, BatchesLargerThanTheirMemoryAreRefusedOrFitWhole) {
  TempDir cwd;
  const std::vector<std::pair<std::string, std::string>> refused = {
      {config("dqn_gridworld.yaml") + " replay.capacity=16",
       "dqn_gridworld.yaml:12:15: error: algorithm.batch_size: 64 is more than the replay "
       "memory holds (replay.capacity 16): raise the capacity or lower the batch"},
      {config("team_rendezvous.yaml") + " replay.capacity=16", "team_rendezvous.yaml:"},
      {config("tmaze_drqn.yaml") + " replay.capacity=4", "tmaze_drqn.yaml:"},
  };
  for (const auto& [args, message] : refused) {
    const MarlRun r = run_marl(cwd.path(), args + " --quiet --out run");
    EXPECT_EQ(r.exit_code, 2) << args;
    EXPECT_TRUE(one_line(r.err)) << r.err;
    EXPECT_NE(r.err.find(message), std::string::npos) << r.err;
    EXPECT_NE(r.err.find("is more than the replay memory holds"), std::string::npos) << r.err;
    EXPECT_FALSE(fs::exists(cwd.path() / "run"));
  }
  const MarlRun nfq = run_marl(cwd.path(), config("nfq_gridworld.yaml") +
                                               " algorithm.batch_size=100000 "
                                               "algorithm.iterations=3 --quiet --out nfq");
  EXPECT_EQ(nfq.exit_code, 0) << nfq.err;
  EXPECT_EQ(summary_value(cwd.path() / "nfq", "status"), "completed");
  for (const auto& row : testing::read_curve(cwd.path() / "nfq/curves.csv")) {
    EXPECT_TRUE(std::isfinite(row.at("loss"))) << "iteration " << row.at("iteration");
  }
}

// `view` checks before it reads: a run folder as eval checks it (a garbage summary.json or
// config is refused the same way; view used to write a page from them), a trajectory on its first
// line (a 3 GB file that was none used to be read whole, 9.2 GB, before it was refused), and an
// --out that is a folder (it used to exit 1 with a filesystem error and leave DIR.partial). The
// page itself streams the trajectory a line at a time.
TEST(Failures, ViewChecksTheRunAndItsTrajectoryBeforeReading) {
  TempDir cwd;
  const fs::path d = cwd.path();
  ASSERT_EQ(run_marl(d, config("uav_team_patrol.yaml") +
                            " evaluation.episodes=1 evaluation.trajectory=true "
                            "evaluation.trajectory_episodes=1 --quiet --out run")
                .exit_code,
            0);
  fs::create_directory(d / "folder");
  MarlRun r = run_marl(d, "view run --out folder");
  EXPECT_EQ(r.exit_code, 2) << r.err;
  EXPECT_EQ(r.err,
            "command line: error: --out folder is a folder; give the file to write, such as "
            "folder/viewer.html (see marl-run --help)\n");
  EXPECT_FALSE(fs::exists(d / "folder.partial"));
  r = run_marl(d, "view run --out page.html");
  ASSERT_EQ(r.exit_code, 0) << r.err;
  const std::string page = read_text(d / "page.html");
  EXPECT_NE(page.find("{\"name\": "), std::string::npos);

  for (const char* garbage : {"summary.json", "config.resolved.yaml"}) {
    fs::copy(d / "run", d / garbage, fs::copy_options::recursive);
    std::ofstream(d / garbage / garbage, std::ios::trunc) << "{{{ not [ yaml";
    const MarlRun eval = run_marl(d, std::string("eval ") + garbage);
    const MarlRun view = run_marl(d, std::string("view ") + garbage);
    EXPECT_EQ(eval.exit_code, 2) << eval.err;
    EXPECT_EQ(view.exit_code, 2) << view.err;
    EXPECT_EQ(view.err, eval.err);
    EXPECT_FALSE(fs::exists(d / garbage / "viewer.html"));
  }

  // A 3 GiB file (sparse: no disk) whose first line is no trajectory header. Read whole it would
  // need more than the 2 GiB of address space the run gets here; refused on its first line, it
  // is over at once.
  ASSERT_EQ(
      run_marl(d, config("uav_team_patrol.yaml") + " evaluation.episodes=1 --quiet --out huge")
          .exit_code,
      0);
  { std::ofstream(d / "huge/eval.trajectory.jsonl") << "no header\n"; }
  fs::resize_file(d / "huge/eval.trajectory.jsonl", std::uintmax_t{3} << 30);
  const std::string limit = kSanitized ? "true" : "ulimit -v 2097152";
  EXPECT_EQ(limited_run(d, limit, "view huge", "huge"), 2);
  EXPECT_NE(read_text(d / "huge.err")
                .find("eval.trajectory.jsonl:1:1: error: not a marl-run "
                      "trajectory"),
            std::string::npos)
      << read_text(d / "huge.err");
  EXPECT_FALSE(fs::exists(d / "huge/viewer.html.partial"));
}

// Two runs started together on one --out: exactly one owns the folder and completes, the other
// is refused with exit 2, and the folder holds the winner's config and summary (13 of 700 such
// trials used to let both in, once leaving run A's "completed" over run B's files).
TEST(Failures, RacingRunsForOneFolderLetExactlyOneIn) {
  TempDir cwd;
  for (int trial = 0; trial < 12; ++trial) {
    const std::string out = "race" + std::to_string(trial);
    std::string command;
    for (int seed : {1, 2}) {
      command += "('" + std::string(MARL_RUN_BINARY) + "' " + config("quickstart.yaml") +
                 " --quiet --seed " + std::to_string(seed) + " --out " + out + " 2> " + out +
                 ".err" + std::to_string(seed) + "; echo $? > " + out + ".rc" +
                 std::to_string(seed) + ") & ";
    }
    ASSERT_EQ(shell(cwd.path(), command + "wait"), 0);
    const fs::path d = cwd.path();
    const std::string rc1 = read_text(d / (out + ".rc1")), rc2 = read_text(d / (out + ".rc2"));
    ASSERT_TRUE((rc1 == "0\n" && rc2 == "2\n") || (rc1 == "2\n" && rc2 == "0\n"))
        << "trial " << trial << ": exit codes " << rc1 << " and " << rc2;
    const int winner = rc1 == "0\n" ? 1 : 2;
    const std::string loser_err = read_text(d / (out + ".err" + std::to_string(3 - winner)));
    EXPECT_TRUE(loser_err.find("is not empty") != std::string::npos ||
                loser_err.find("was claimed by another run") != std::string::npos)
        << loser_err;
    EXPECT_EQ(summary_value(d / out, "status"), "completed");
    EXPECT_EQ(summary_value(d / out, "seed"), std::to_string(winner));
    EXPECT_NE(read_text(d / out / "config.resolved.yaml").find("seed: " + std::to_string(winner)),
              std::string::npos);
    EXPECT_FALSE(fs::exists(d / out / ".marl-run.lock")) << "the claim goes when the run ends";
  }
}

// A folder that cannot hold the run is the user's input: exit 2 before anything runs, one line
// naming --out (these used to exit 1 with no summary.json anywhere).
TEST(Failures, OutFoldersThatCannotHoldARunAreRefusedFirst) {
  TempDir cwd;
  const fs::path d = cwd.path();
  { std::ofstream(d / "file") << "x"; }
  fs::create_symlink(d / "nowhere", d / "dangling");
  const std::string long_name(300, 'n');
  const std::vector<std::pair<std::string, std::string>> cases = {
      {"file/run", "command line: error: --out: 'file/run' lies under '" + (d / "file").string() +
                       "', which is not a folder"},
      {"dangling", "command line: error: --out: 'dangling' is a symbolic link to nothing"},
      {long_name, "command line: error: --out: '" + long_name.substr(0, 200) +
                      "... (300 bytes in all)' has a name of 300 bytes; the filesystem allows "
                      "255"},
      {"file", "command line: error: --out: 'file' exists and is not a folder"},
  };
  for (const auto& [out, message] : cases) {
    const MarlRun r = run_marl(d, config("quickstart.yaml") + " --quiet --out " + out);
    EXPECT_EQ(r.exit_code, 2) << out;
    EXPECT_EQ(r.err, message + "\n");
  }
  std::error_code ec;
  EXPECT_FALSE(fs::exists(d / long_name, ec));
  EXPECT_EQ(read_text(d / "file"), "x");
  // Without --out, a name too long is experiment.name's (the message used to name --out).
  {
    std::ofstream(d / "long.yaml")
        << "experiment: {name: " << long_name << "}\nenvironment: {type: gridworld, map: "
        << (source_dir() / "configs/maps/4x3.txt").string()
        << "}\nalgorithm: {type: value_iteration, gamma: 0.9}\n";
  }
  const MarlRun r = run_marl(d, "long.yaml --quiet");
  EXPECT_EQ(r.exit_code, 2);
  EXPECT_EQ(r.err,
            "long.yaml:1:20: error: experiment.name: a name of 300 bytes names the run's folder "
            "(results/<name>/...), and the filesystem allows 255; shorten it, or give the folder "
            "with --out\n");
  EXPECT_FALSE(fs::exists(d / "results"));
}

// Exit 1 always leaves a summary.json that says why, or says on stderr why it could not: here
// with the file size limit standing in for a full disk, and an address-space limit making an
// allocation that the memory estimate allowed fail.
TEST(Failures, ExitOneAlwaysLeavesASummaryOrSaysWhyNot) {
  TempDir cwd;
  const fs::path d = cwd.path();
  // 1 KiB per file: the config fits, the curve does not.
  const std::string quickstart = config("quickstart.yaml") + " --quiet --out ";
  EXPECT_EQ(limited_run(d, "trap '' XFSZ; ulimit -f 1", quickstart + "full", "full"), 1);
  EXPECT_EQ(summary_value(d / "full", "status"), "failed");
  EXPECT_NE(summary_value(d / "full", "error").find("File too large"), std::string::npos)
      << read_text(d / "full/summary.json");
  EXPECT_TRUE(one_line(read_text(d / "full.err")));
  // Nothing may be written at all: stderr says so.
  EXPECT_EQ(limited_run(d, "trap '' XFSZ; ulimit -f 0", quickstart + "none", "none"), 1);
  const std::string err = read_text(d / "none.err");
  EXPECT_TRUE(one_line(err)) << err;
  EXPECT_NE(err.find("summary.json could not be written"), std::string::npos) << err;
  if (kSanitized) return;  // the sanitizers reserve more address space than the limit allows
  // 600 MB of address space; the replay memory of 2e7 CartPole transitions (2 GB) passes the
  // estimate with memory_limit 100 GiB, then cannot be allocated.
  EXPECT_EQ(limited_run(d, "ulimit -v 600000",
                        config("cartpole_dqn.yaml") +
                            " replay.capacity=2e7 experiment.memory_limit=100 --quiet --out oom",
                        "oom"),
            1)
      << read_text(d / "oom.err");
  EXPECT_EQ(summary_value(d / "oom", "status"), "failed");
  EXPECT_EQ(summary_value(d / "oom", "error").rfind("out of memory", 0), 0u)
      << read_text(d / "oom/summary.json");
}

// What a config asks for is estimated before it is allocated: exit 2 within a second, one line
// with the estimate, the limit and the key to change, and no folder (these used to end in a bare
// std::bad_alloc after 15-45 s and gigabytes).
TEST(Failures, MemoryIsRefusedBeforeItIsAllocated) {
  TempDir cwd;
  const fs::path d = cwd.path();
  {
    std::ofstream map(d / "open4.txt");
    map << "2 0 0 2\n0 0 0 0\n0 0 3=1 0\n2 0 0 2\n";
  }
  const std::vector<std::pair<std::string, std::string>> cases = {
      {config("quickstart.yaml") + " experiment.memory_limit=1e-6",
       "quickstart.yaml:16:3: error: algorithm.type: value iteration's compiled model (55 "
       "state-action pairs, about 115 outcomes) would need about 2.91 KiB, more than the memory "
       "limit of 1.05 KiB (experiment.memory_limit); use tbvi, which samples the model along "
       "trajectories, or raise experiment.memory_limit (GiB)"},
      {config("rendezvous2.yaml") + " environment.map=open4.txt environment.agents=4",
       "rendezvous2.yaml:8:12: error: algorithm.type: value iteration's compiled model (40960000 "
       "state-action pairs, about 2920080000 outcomes) has more outcomes than its 32-bit index "
       "holds; use factored_value_iteration, which stores no transition rows"},
      // With checkpoints (the default) the memory counts twice: a checkpoint holds its copy.
      {config("cartpole_dqn.yaml") + " replay.capacity=1e8 experiment.memory_limit=4",
       "cartpole_dqn.yaml:23:9: error: replay.capacity: the replay memory of 100000000 "
       "transitions and its copy in a checkpoint would need about 18.5 GiB, more than the memory "
       "limit of 4.00 GiB (experiment.memory_limit); lower replay.capacity, or write no "
       "checkpoints (experiment.checkpoint_seconds: 0), or raise experiment.memory_limit (GiB)"},
      {config("team_rendezvous.yaml") +
           " replay.capacity=1e8 experiment.memory_limit=4 experiment.checkpoint_seconds=0",
       "team_rendezvous.yaml:28:9: error: replay.capacity: the replay memory of 100000000 "
       "transitions would need about 19.7 GiB, more than the memory limit of 4.00 GiB "
       "(experiment.memory_limit); lower replay.capacity, or raise experiment.memory_limit "
       "(GiB)"},
      {config("dqn_gridworld.yaml") + " 'network.layers=[{dense: 1e7}, {dense: 1e7}]'",
       "dqn_gridworld.yaml:18:3: error: network.layers: the network would have 100000090000005 "
       "parameters, more than 2^31 - 1"},
      {config("dqn_gridworld.yaml") +
           " 'network.layers=[{dense: 1e5}, {dense: 1e4}]' experiment.memory_limit=4",
       "dqn_gridworld.yaml:18:3: error: network.layers: the network (1000360005 parameters) "
       "would need about 29.9 GiB, more than the memory limit of 4.00 GiB "
       "(experiment.memory_limit); use fewer or smaller layers, or raise "
       "experiment.memory_limit (GiB)"},
      {config("figure9.yaml") + " experiment.memory_limit=1e-7",
       "figure9.yaml:12:19: error: algorithm.representation: tbvi's table of 11 x 5 Q-values "
       "would need about 440 bytes, more than the memory limit of 107 bytes "
       "(experiment.memory_limit); use representation: linear, which stores one weight per "
       "feature, or raise experiment.memory_limit (GiB)"},
  };
  const auto expect_refused = [&](const std::string& args, const std::string& message) {
    const MarlRun r = run_marl(d, args + " --quiet --out run");
    EXPECT_EQ(r.exit_code, 2) << args;
    EXPECT_EQ(r.err, message + "\n");
    EXPECT_FALSE(fs::exists(d / "run")) << args;
  };
  for (const auto& [args, message] : cases) {
    expect_refused(args, (source_dir() / "configs").string() + "/" + message);
  }
  // Linear features (measured: 58.9 MiB more peak memory than a 2-tiling run, which needs about
  // 3 MiB), factored value iteration's vectors, and the exact optimum that a learner asks for.
  {
    std::ofstream tiles(d / "tiles.yaml");
    tiles << "experiment: {name: tiles, seed: 0, memory_limit: 0.05}\n"
             "environment: {type: pst, agents: 2, max_steps: 100}\n"
             "algorithm: {type: tbvi, gamma: 0.9, representation: linear, features: tiles, "
             "tilings: 64, tile_width: 2}\n";
  }
  const std::vector<std::pair<std::string, std::string>> more = {
      {"tiles.yaml",
       "tiles.yaml:3:53: error: algorithm.representation: tbvi's linear features (30976 states x "
       "65 features, 451585 weights per action) would need about 62.4 MiB, more than the memory "
       "limit of 51.2 MiB (experiment.memory_limit); use fewer tilings, a wider tile_width or "
       "fewer RBF centres, or raise experiment.memory_limit (GiB)"},
      {config("pst3.yaml") + " experiment.memory_limit=0.01",
       (source_dir() / "configs").string() +
           "/pst3.yaml:8:12: error: algorithm.type: factored value iteration's value vectors "
           "(5.45178e+06 joint states) would need about 192.4 MiB, more than the memory limit of "
           "10.2 MiB (experiment.memory_limit); use fewer agents, or raise "
           "experiment.memory_limit (GiB)"},
      {config("dqn_gridworld.yaml") + " algorithm.reference=optimum experiment.memory_limit=1e-6",
       "command line override 'algorithm.reference=optimum': error: algorithm.reference: the "
       "optimum needs an environment with a tabular model of at most 5e6 (state, action) pairs, "
       "or a factored model of at most 1e7 joint states, whose solution fits the memory limit "
       "(experiment.memory_limit)"},
  };
  for (const auto& [args, message] : more) expect_refused(args, message);
}

// The estimates hold: a run's measured peak stays within what its builders planned, above the
// peak of a run that plans almost nothing (the process itself). A convolutional network on
// pixels used to peak at twice its estimate (512 x 512 pixels under a 2 GiB limit reached 4.3 GB,
// since a target copy, the batch's inputs and gradients and the pooling layers' buffers went
// uncounted); now it is refused there. Under the sanitizers the children run without the
// allocator's quarantine (freed memory it holds back on purpose to catch use after free, not
// memory the run uses), and the shadow memory adds an eighth.
TEST(Failures, TheMeasuredPeakStaysWithinTheMemoryEstimate) {
  TempDir cwd;
  const fs::path d = cwd.path();
  {
    std::ofstream map(d / "open4.txt");
    map << "2 0 0 2\n0 0 0 0\n0 0 3=1 0\n2 0 0 0\n";
  }
  const std::string prefix = kSanitized
                                 ? "env ASAN_OPTIONS=\"${ASAN_OPTIONS}:quarantine_size_mb=0\" '" +
                                       std::string(MARL_RUN_BINARY) + "' "
                                 : "'" + std::string(MARL_RUN_BINARY) + "' ";
  const auto run = [&](const std::string& name, const std::string& args) {
    const int rc = shell(d, prefix + args + " experiment.checkpoint_seconds=0 --quiet --out " +
                                name + " > /dev/null 2> " + name + ".err");
    EXPECT_EQ(rc, 0) << name << ": " << read_text(d / (name + ".err"));
    return std::pair{summary_number(d / name, "memory.planned_bytes"),
                     summary_number(d / name, "memory.peak_resident_bytes")};
  };
  const std::string short_dqn =
      " algorithm.total_steps=200 algorithm.learning_starts=150 evaluation.every=200 "
      "evaluation.episodes=2";
  const auto [base_planned, base_peak] = run("base", config("quickstart.yaml"));
  ASSERT_GT(base_peak, 0) << "no peak_resident_bytes in summary.json";
  EXPECT_LT(base_planned, 1e6);
  const std::vector<std::pair<std::string, std::string>> cases = {
      {"conv", config("dqn_gridworld_pixels.yaml") +
                   " pixels.width=64 pixels.height=64 pixels.render_size=64 replay.capacity=200" +
                   short_dqn},
      {"dense", config("dqn_gridworld.yaml") +
                    " 'network.layers=[{dense: 1000, activation: relu}, {dense: 1000}]'" +
                    short_dqn},
      {"replay", config("cartpole_dqn.yaml") + " replay.capacity=1e6" + short_dqn},
      {"model", config("rendezvous2.yaml") + " environment.map=open4.txt environment.agents=3"},
  };
  for (const auto& [name, args] : cases) {
    const auto [planned, peak] = run(name, args);
    // What no estimate names is a few MiB: the curve, a file being hashed, an evaluation's copy.
    const double allowed = base_peak + (kSanitized ? 1.125 : 1.0) * planned + 16 * 1024 * 1024;
    EXPECT_GT(planned, 2e7) << name << ": too small a case to test the estimate";
    EXPECT_LE(peak, allowed) << name << ": peak " << peak << " bytes, planned " << planned
                             << " above a base of " << base_peak;
  }
  // The case is refused before anything large is allocated.
  const MarlRun big = run_marl(
      d, config("dqn_gridworld_pixels.yaml") +
             " pixels.width=512 pixels.height=512 pixels.render_size=512 replay.capacity=500 "
             "experiment.checkpoint_seconds=0 experiment.memory_limit=2 --quiet --out big");
  EXPECT_EQ(big.exit_code, 2) << big.err;
  EXPECT_NE(big.err.find("more than the memory limit of 2.00 GiB"), std::string::npos) << big.err;
}

// A run is finished only when summary.json says so: killed at any moment of a run that ends with
// a video, the folder either has a completed summary or no final curve, and eval refuses it (the
// curve used to be renamed before the video was recorded).
TEST(Failures, AKilledRunNeverLooksFinished) {
  TempDir cwd;
  const fs::path d = cwd.path();
  const std::string args = config("uav_team_patrol.yaml") + " evaluation.video=true --quiet";
  for (const int delay_ms : {50, 150, 300, 500, 700, 900}) {
    const std::string out = "k" + std::to_string(delay_ms);
    ASSERT_EQ(shell(d, "('" + std::string(MARL_RUN_BINARY) + "' " + args + " --out " + out +
                           " & pid=$!; sleep " + std::to_string(delay_ms / 1000.0) +
                           "; kill -9 $pid 2> /dev/null; wait $pid; true) 2> /dev/null"),
              0);
    if (summary_value(d / out, "status") == "completed") continue;
    EXPECT_FALSE(fs::exists(d / out / "curves.csv")) << out << ": a final curve, no summary";
    const MarlRun eval = run_marl(d, "eval " + out);
    EXPECT_EQ(eval.exit_code, 2) << out;
    if (fs::exists(d / out / "config.resolved.yaml")) {
      EXPECT_EQ(eval.err, out +
                              ": error: the run has no summary.json, so it did not finish (was "
                              "it killed?)\n");
    }
  }
}

// eval reads only the files the run wrote, as it wrote them: a changed values.csv, a FIFO or a
// link to /dev/zero in place of a model, are refused in one line without reading them.
TEST(Failures, EvalTrustsOnlyWhatTheRunWrote) {
  TempDir cwd;
  const fs::path d = cwd.path();
  ASSERT_EQ(run_marl(d, config("quickstart.yaml") + " --quiet --out vi").exit_code, 0);
  const std::string values = read_text(d / "vi/values.csv");
  // Two rows swapped: same bytes, other order.
  std::vector<std::string> lines;
  for (std::size_t at = 0; at < values.size();) {
    const auto end = values.find('\n', at);
    lines.push_back(values.substr(at, end + 1 - at));
    at = end + 1;
  }
  std::swap(lines[1], lines[2]);
  {
    std::ofstream out(d / "vi/values.csv", std::ios::binary);
    for (const auto& l : lines) out << l;
  }
  const MarlRun swapped = run_marl(d, "eval vi");
  EXPECT_EQ(swapped.exit_code, 2);
  EXPECT_NE(swapped.err.find("vi/values.csv: error: changed since the run wrote it"),
            std::string::npos)
      << swapped.err;
  fs::remove(d / "vi/values.csv");
  ASSERT_EQ(::mkfifo((d / "vi/values.csv").c_str(), 0644), 0);
  const MarlRun fifo = run_marl(d, "eval vi");
  EXPECT_EQ(fifo.exit_code, 2);
  EXPECT_EQ(fifo.err, "vi/values.csv: error: is not a regular file; refusing to read it\n");

  const std::string dqn = config("dqn_gridworld.yaml") +
                          " algorithm.total_steps=600 evaluation.every=300 evaluation.episodes=2";
  ASSERT_EQ(run_marl(d, dqn + " --quiet --out dqn").exit_code, 0);
  fs::remove(d / "dqn/model.bin");
  fs::create_symlink("/dev/zero", d / "dqn/model.bin");
  const MarlRun zero = run_marl(d, "eval dqn");
  EXPECT_EQ(zero.exit_code, 2);
  EXPECT_EQ(zero.err, "dqn/model.bin: error: is not a regular file; refusing to read it\n");
}

// A policy picture too large to read stays in policy.txt; the console says where it is (a
// 5000x5000 map used to print 263 MB).
TEST(Failures, LargePolicyPicturesStayInTheirFile) {
  TempDir cwd;
  const fs::path d = cwd.path();
  {
    std::ofstream map(d / "tall.txt");
    map << "2 0\n";
    for (int r = 0; r < 300; ++r) map << "0 0\n";
    map << "0 3\n";
  }
  const MarlRun r = run_marl(d, config("quickstart.yaml") + " environment.map=tall.txt " +
                                    "environment.max_steps=1000 evaluation.every=100000 " +
                                    "evaluation.episodes=2 --out tall");
  ASSERT_EQ(r.exit_code, 0) << r.err;
  EXPECT_LT(r.out.size(), 2000u) << r.out.substr(0, 400);
  EXPECT_NE(r.out.find("lines; it is in policy.txt)"), std::string::npos) << r.out;
  EXPECT_GT(read_text(d / "tall/policy.txt").size(), 600u);
}

// Messages are one line, and short, whatever the input: control bytes escaped, a 10 MB value cut,
// a duplicate key blamed on the file and not on an override of the same key, a seed past 2^63
// called too large, .nan and nan worded alike, and files that are not configs refused before
// they are read.
TEST(Failures, MessagesAreOneShortLine) {
  TempDir cwd;
  const fs::path d = cwd.path();
  const auto write = [&](const std::string& name, const std::string& text) {
    std::ofstream(d / name, std::ios::binary) << text;
    return (d / name).string();
  };
  const std::string blocks =
      "environment: {type: blocksworld, blocks: 3, start: \"0 1\\n2\\u0007\"}\n"
      "algorithm: {type: value_iteration}\n";
  const std::string huge = "environment: {type: blocksworld, blocks: 3, start: \"" +
                           std::string(10 << 20, '7') + "\"}\nalgorithm: {type: value_iteration}\n";
  const std::string twice =
      "environment: {type: blocksworld}\nalgorithm:\n  type: value_iteration\n  gamma: 0.9\n"
      "  gamma: 0.8\n";
  const std::string seed = "experiment: {seed: 18446744073709551616}\n" + blocks;
  const std::string nan1 =
      "environment: {type: blocksworld}\n"
      "algorithm: {type: value_iteration, eta: nan}\n";
  const std::string nan2 =
      "environment: {type: blocksworld}\n"
      "algorithm: {type: value_iteration, eta: .nan}\n";
  struct Case {
    std::string args, message;
  };
  const std::vector<Case> cases = {
      {write("control.yaml", blocks),
       "control.yaml:1:52: error: environment.start: '2\\x07' is not a block number (0 to 2)"},
      {write("huge.yaml", huge), ""},
      {write("twice.yaml", twice) + " algorithm.gamma=0.5",
       "twice.yaml:5:3: error: algorithm.gamma: duplicate key (each key may appear once)"},
      {write("seed.yaml", seed),
       "seed.yaml:1:20: error: experiment.seed: 18446744073709551616 is too large for a 64-bit "
       "integer; expected an integer >= 0"},
      {write("nan1.yaml", nan1),
       "nan1.yaml:2:41: error: algorithm.eta: expected a real number > 0, found the non-finite "
       "value 'nan'"},
      {write("nan2.yaml", nan2),
       "nan2.yaml:2:41: error: algorithm.eta: expected a real number > 0, found the non-finite "
       "value '.nan'"},
  };
  for (const auto& c : cases) {
    const MarlRun r = run_marl(d, c.args + " --quiet --out run");
    EXPECT_EQ(r.exit_code, 2) << c.args.substr(0, 100);
    EXPECT_TRUE(one_line(r.err)) << r.err.substr(0, 300);
    EXPECT_LT(r.err.size(), 1000u) << r.err.substr(0, 300);
    if (!c.message.empty()) {
      EXPECT_EQ(r.err, d.string() + "/" + c.message + "\n");
    }
  }
  const MarlRun zero = run_marl(d, "/dev/zero --quiet");
  EXPECT_EQ(zero.err, "/dev/zero: error: is not a regular file, expected a YAML config file\n");
  // An override with a newline is echoed escaped.
  const MarlRun newline =
      run_marl(d, write("ok.yaml", nan1) + " \"$(printf 'algorithm.eta=1\\n2')\" --quiet");
  EXPECT_TRUE(one_line(newline.err)) << newline.err;
  EXPECT_NE(newline.err.find("algorithm.eta=1\\n2"), std::string::npos) << newline.err;
  // More than a config may be.
  const MarlRun big =
      run_marl(d, write("big.yaml", "# " + std::string(17 << 20, 'x')) + " --quiet");
  EXPECT_EQ(big.exit_code, 2);
  EXPECT_NE(big.err.find("bytes, more than a config may be (16777216)"), std::string::npos)
      << big.err.substr(0, 200);
}

// summary.json is valid UTF-8 whatever bytes the run folder's path holds.
TEST(Failures, SummaryIsUtf8WhateverThePath) {
  TempDir cwd;
  const fs::path d = cwd.path();
  const std::string name = "run-\xff\xfe-\xc3\xa9";  // two stray bytes, then a real e-acute
  const MarlRun r = run_marl(
      d, config("quickstart.yaml") + " --quiet --out \"$(printf 'run-\\377\\376-')\xc3\xa9\"");
  ASSERT_EQ(r.exit_code, 0) << r.err;
  const std::string summary = read_text(d / name / "summary.json");
  EXPECT_NE(summary.find("\"run_dir\": \"run-\\u00ff\\u00fe-\xc3\xa9\""), std::string::npos)
      << summary;
  EXPECT_EQ(summary.find('\xff'), std::string::npos);
}

}  // namespace
}  // namespace marl
