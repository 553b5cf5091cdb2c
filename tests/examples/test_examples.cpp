// The how-to examples of docs/design.md work as the recipes say.
#include <gtest/gtest.h>

#include <cmath>
#include <fstream>

#include "core/experiment.hpp"
#include "examples/example_vehicle.hpp"
#include "sim/vehicle_file.hpp"
#include "sim/world.hpp"
#include "test_support.hpp"

namespace marl {
namespace {

using namespace marl::envs;
using namespace marl::rl;

ExperimentSpec spec_of(const std::string& yaml) {
  return resolve_experiment(
      ConfigDocument::from_string(yaml, "example.yaml", testing::source_dir()), "example");
}

// The coin game: a random policy calls half the coins, the heuristic all of them.
TEST(Examples, TheEnvironmentRunsFromAConfig) {
  for (const std::string policy : {"random", "heuristic"}) {
    testing::TempDir dir;
    RunOptions options;
    options.out_dir = dir.path() / "run";
    const RunOutcome outcome =
        run_experiment(spec_of("environment: {type: example_coin_game, length: 10}\n"
                               "algorithm: {type: baseline, policy: " +
                               policy +
                               "}\n"
                               "evaluation: {episodes: 400}\n"),
                       options);
    const std::string summary = testing::read_text(outcome.run_dir / "summary.json");
    const auto at = summary.find("\"eval_return_mean\": ");
    ASSERT_NE(at, std::string::npos) << summary;
    const double mean = std::stod(summary.substr(at + 20));
    if (policy == "random") {
      // Binomial(4000, 1/2) calls over 400 episodes: mean 5, standard error 0.079.
      EXPECT_NEAR(mean, 5.0, 4 * std::sqrt(10 * 0.25 / 400));
    } else {
      EXPECT_DOUBLE_EQ(mean, 10.0);
    }
  }
}

// The learner reaches the value-iteration optimum of the 4x3 world, and reads its section.
TEST(Examples, TheLearnerReachesTheOptimumAndReadsItsSection) {
  testing::TempDir dir;
  RunOptions options;
  const std::string yaml =
      "environment: {type: gridworld, map: configs/maps/4x3.txt}\n"
      "algorithm: {type: example_q_learning, gamma: 0.9, steps: 100000}\n"
      "example_exploration: {start: 1.0, end: 0.2, decay_steps: 20000}\n";
  std::filesystem::path run;
  for (int seed = 0; seed < 5; ++seed) {
    options.out_dir = run = dir.path() / ("run" + std::to_string(seed));
    ConfigDocument doc = ConfigDocument::from_string(yaml, "example.yaml", testing::source_dir());
    doc.apply_override("experiment.seed=" + std::to_string(seed));
    const RunOutcome outcome = run_experiment(resolve_experiment(doc, "example"), options);
    const std::string summary = testing::read_text(outcome.run_dir / "summary.json");
    const double value = std::stod(summary.substr(summary.find("\"policy_value\": ") + 16));
    const double optimum = std::stod(summary.substr(summary.find("\"optimal_value\": ") + 17));
    EXPECT_NEAR(value, optimum, 0.01 * std::abs(optimum)) << "seed " << seed;
  }
  const RunOutcome outcome{run, {}};
  const std::string resolved = testing::read_text(outcome.run_dir / "config.resolved.yaml");
  EXPECT_NE(resolved.find("example_exploration:\n  start: 1\n  end: 0.2\n  decay_steps: 20000"),
            std::string::npos)
      << resolved;
  // A section no component reads is refused, never silently ignored.
  const ExperimentSpec unused = spec_of(
      "environment: {type: gridworld, map: configs/maps/4x3.txt}\n"
      "algorithm: {type: value_iteration}\n"
      "example_exploration: {start: 0.5}\n");
  options.out_dir = dir.path() / "unused";
  EXPECT_THROW(run_experiment(unused, options), InputError);
}

// The mixer of one file is an algorithm with every team learner's keys and its own. A weighted
// sum of utilities is still a sum of per-agent functions, the class VDN learns: trained to
// convergence on the two-step game it finds VDN's 7 (Rashid et al. 2018, Table 1), not QMIX's
// 8, on every seed. (At the config's 5000 steps one seed in five is still at 8 on its way; at
// 20000 every one of five is at 7.)
TEST(Examples, TheMixerTrainsOnTheTwoStepGameAsPublishedForVdn) {
  testing::TempDir dir;
  RunOptions options;
  for (int seed = 0; seed < 3; ++seed) {
    options.out_dir = dir.path() / ("run" + std::to_string(seed));
    ConfigDocument doc = ConfigDocument::from_file(testing::source_dir() / "configs/two_step.yaml");
    doc.apply_override("algorithm.type=example_weighted_vdn");
    doc.apply_override("algorithm.initial_weight=0.5");
    doc.apply_override("algorithm.total_steps=20000");
    doc.apply_override("experiment.seed=" + std::to_string(seed));
    const RunOutcome outcome = run_experiment(resolve_experiment(doc, "two_step"), options);
    const std::string summary = testing::read_text(outcome.run_dir / "summary.json");
    EXPECT_NE(summary.find("\"eval_return_mean\": 7,"), std::string::npos) << summary;
    EXPECT_NE(summary.find("\"mixer_parameters\": 4,"), std::string::npos) << summary;
    const std::string resolved = testing::read_text(outcome.run_dir / "config.resolved.yaml");
    EXPECT_NE(resolved.find("  initial_weight: 0.5\n"), std::string::npos) << resolved;
    // The weights are saved with the utilities.
    EXPECT_TRUE(std::filesystem::exists(outcome.run_dir / "mixer0.bin"));
  }
  // Its keys are checked like every other component's.
  ConfigDocument bad = ConfigDocument::from_file(testing::source_dir() / "configs/two_step.yaml");
  bad.apply_override("algorithm.type=example_weighted_vdn");
  bad.apply_override("algorithm.initial_weight=-1");
  EXPECT_THROW(resolve_experiment(bad, "two_step"), InputError);
}

// The vehicle kind: read from a vehicle file, flown to a waypoint 30 m away in the ODE world.
TEST(Examples, TheVehicleKindIsReadFromTheFileAndFlies) {
  testing::TempDir dir;
  const auto path = dir.path() / "vehicles.yaml";
  { std::ofstream(path) << "example_point_mass: {mass: 3.0, max_accel: 4.0}\n"; }
  const sim::VehicleSet set = sim::load_vehicle_file(path);
  const auto& p = sim::params_of<examples::PointMassParams>(set.at("example_point_mass"));
  EXPECT_DOUBLE_EQ(p.mass, 3.0);
  EXPECT_DOUBLE_EQ(p.max_accel, 4.0);
  EXPECT_DOUBLE_EQ(p.velocity_gain, 2.0);
  auto team = std::make_shared<sim::TeamModel>();
  team->vehicles.push_back(set.at("example_point_mass"));
  team->base = sim::Vec3(-1000, -1000, 0);
  sim::World world(team);
  sim::BodyState start;
  start.position = sim::Vec3(0, 0, 20);
  world.reset({&start, 1});
  const sim::Goal goal{sim::Vec3(30, 0, 20), 0};
  for (int k = 0; k < 2000; ++k) world.step({&goal, 1});
  EXPECT_LT((world.body(0).position - goal.target).norm(), 1.0);
  EXPECT_EQ(world.crash(0), sim::Crash::None);
}

}  // namespace
}  // namespace marl
