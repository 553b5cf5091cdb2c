// Every registered environment bounds its episodes (a matrix game whose stages formed a cycle
// once hung every learner and planner): step_limit() is positive, and random play, masked actions
// left out, ends every episode within it. Each is built from the shipped config of its type with
// the smallest bound, or from its defaults; a new environment with neither fails here.
#include <gtest/gtest.h>

#include <algorithm>
#include <filesystem>
#include <limits>
#include <map>
#include <memory>
#include <vector>

#include "core/config.hpp"
#include "core/environment.hpp"
#include "core/error.hpp"
#include "core/experiment.hpp"
#include "core/registry.hpp"
#include "core/rng.hpp"
#include "test_support.hpp"

namespace marl {
namespace {

// Per environment type, the built environment with the smallest step limit.
std::map<std::string, std::unique_ptr<Environment>> smallest_of_each_type() {
  std::map<std::string, std::unique_ptr<Environment>> built;
  for (const auto& file : std::filesystem::directory_iterator(testing::source_dir() / "configs")) {
    if (file.path().extension() != ".yaml" || file.path().stem() == "vehicles") continue;
    const ExperimentSpec spec =
        resolve_experiment(ConfigDocument::from_file(file.path()), file.path().stem().string());
    std::unique_ptr<Environment> env =
        EnvironmentRegistry::global().find(spec.environment.type)->build(spec.environment.params);
    auto& slot = built[spec.environment.type];
    if (!slot || env->step_limit() < slot->step_limit()) slot = std::move(env);
  }
  for (const auto& entry : EnvironmentRegistry::global().entries()) {
    if (built.count(entry.name)) continue;
    Params defaults("environment", {});
    bool complete = true;
    for (const auto& spec : entry.schema.params()) {
      if (spec.default_value) {
        defaults.set(spec.name, *spec.default_value, {});
      } else {
        complete = false;
      }
    }
    if (complete) built[entry.name] = entry.build(defaults);
  }
  return built;
}

TEST(EveryEnvironment, EndsEveryEpisodeWithinItsStepLimit) {
  const auto built = smallest_of_each_type();
  for (const auto& entry : EnvironmentRegistry::global().entries()) {
    SCOPED_TRACE(entry.name);
    ASSERT_TRUE(built.count(entry.name))
        << "no shipped config uses this environment and its defaults do not build it";
    Environment& env = *built.at(entry.name);
    const int limit = env.step_limit();
    ASSERT_GT(limit, 0);
    const auto agents = static_cast<std::size_t>(env.num_agents());
    std::vector<int> action(agents);
    std::vector<double> rewards(agents);
    Rng rng(7);
    for (int episode = 0; episode < 3; ++episode) {
      env.reset(rng);
      StepStatus status;
      int steps = 0;
      do {
        for (std::size_t i = 0; i < agents; ++i) {
          const int n = env.num_actions(static_cast<int>(i));
          std::vector<std::uint8_t> mask(static_cast<std::size_t>(n), 1);
          env.action_mask(static_cast<int>(i), mask);
          std::vector<int> allowed;
          for (int a = 0; a < n; ++a) {
            if (mask[static_cast<std::size_t>(a)]) allowed.push_back(a);
          }
          ASSERT_FALSE(allowed.empty());
          action[i] = allowed[rng.below(allowed.size())];
        }
        status = env.step(action, rewards, rng);
        ++steps;
      } while (!status.terminated && !status.truncated && steps <= limit);
      EXPECT_LE(steps, limit) << "episode " << episode << " ran past the step limit";
    }
  }
}

}  // namespace
}  // namespace marl
