// What --list says of which algorithm runs on which environment (runs_on, from the traits the
// registrations declare) is what the builders do: every registered algorithm, with its
// defaults, is built on a small shipped config of every environment type, and it must build
// exactly where its needs are among the built environment's traits and its refusals are not;
// and each type's declared traits must be its instances' (a condition where only some have one).
#include <gtest/gtest.h>

#include <algorithm>
#include <map>
#include <sstream>

#include <yaml-cpp/yaml.h>

#include "core/algorithm.hpp"
#include "core/config.hpp"
#include "core/environment.hpp"
#include "core/error.hpp"
#include "core/experiment.hpp"
#include "core/registry.hpp"
#include "core/sections.hpp"
#include "test_support.hpp"

namespace marl {
namespace {

// A small shipped config of each environment type; the how-to example's from its defaults.
const std::map<std::string, std::string> kExamples = {
    {"blocksworld", "blocksworld.yaml"},
    {"cartpole", "cartpole_dqn.yaml"},
    {"gridworld", "figure8.yaml"},
    {"matrix_game", "two_step.yaml"},
    {"pst", "pst2.yaml"},
    {"rendezvous", "rendezvous2.yaml"},
    {"tmaze", "tmaze_stack.yaml"},
    {"uav_team", "uav_team.yaml"},
};

// The environment section of `type`'s example with `algorithm` and nothing else: what an
// algorithm needs of its own (drqn's gru) is given, so that only the environment decides.
ConfigDocument example(const std::string& type, const std::string& algorithm) {
  std::string environment = "{type: " + type + "}", environment_line;
  if (const auto it = kExamples.find(type); it != kExamples.end()) {
    const ConfigDocument file =
        ConfigDocument::from_file(testing::source_dir() / "configs" / it->second);
    YAML::Emitter out;
    out << file.root()["environment"];
    environment.clear();
    for (std::istringstream lines(out.c_str()); std::getline(lines, environment_line);) {
      environment += "\n  " + environment_line;
    }
  }
  const std::string network =
      algorithm == "drqn" ? "network: {layers: [{dense: 16, activation: relu}, {gru: 8}]}\n" : "";
  return ConfigDocument::from_string(
      "environment: " + environment + "\nalgorithm: {type: " + algorithm + "}\n" + network,
      type + ".yaml", testing::source_dir() / "configs");
}

bool has(const std::vector<std::string>& set, const std::string& name) {
  return std::find(set.begin(), set.end(), name) != set.end();
}

TEST(Registry, AlgorithmsBuildWhereTheirDeclaredNeedsSayTheyRun) {
  int pairs = 0;
  for (const auto& env_entry : EnvironmentRegistry::global().entries()) {
    SCOPED_TRACE(env_entry.name);
    const ExperimentSpec spec =
        resolve_experiment(example(env_entry.name, "baseline"), env_entry.name);
    ASSERT_EQ(spec.environment.type, env_entry.name);
    const std::unique_ptr<Environment> env = env_entry.build(spec.environment.params);
    const std::vector<std::string> present = traits_of(*env);
    for (const std::string& t : present) {
      EXPECT_TRUE(std::any_of(env_entry.traits.begin(), env_entry.traits.end(),
                              [&](const Trait& d) { return d.name == t; }))
          << "has " << t << " but does not declare it";
    }
    for (const Trait& d : env_entry.traits) {
      if (d.condition.empty()) {
        EXPECT_TRUE(has(present, d.name)) << "declares " << d.name;
      }
    }
    for (const auto& algo_entry : AlgorithmRegistry::global().entries()) {
      SCOPED_TRACE(algo_entry.name);
      bool expected = true;
      for (const std::string& n : algo_entry.needs) expected = expected && has(present, n);
      for (const std::string& r : algo_entry.refuses) expected = expected && !has(present, r);
      // The declarations' answer for this instance, as --list reads them.
      const std::optional<std::string> listed = runs_on(algo_entry, env_entry);
      if (expected) {
        EXPECT_TRUE(listed.has_value());
      } else if (listed) {
        EXPECT_FALSE(listed->empty()) << "listed as running everywhere";
      }

      const ExperimentSpec with =
          resolve_experiment(example(env_entry.name, algo_entry.name), env_entry.name);
      std::string refusal;
      try {
        algo_entry.build(with.algorithm.params, AlgorithmContext{*env, with.sections, 1});
      } catch (const InputError& e) {
        refusal = e.what();
      }
      EXPECT_EQ(refusal.empty(), expected) << refusal;
      ++pairs;
    }
  }
  EXPECT_GE(pairs, 8 * 13);
}

}  // namespace
}  // namespace marl
