#include "core/config.hpp"

#include <gtest/gtest.h>

#include "core/experiment.hpp"
#include "core/foreign_names.hpp"
#include "core/text.hpp"
#include "test_support.hpp"

namespace marl {
namespace {

const std::string kValid = R"(experiment:
  name: unit
  seed: 3
environment:
  type: gridworld
  map: configs/maps/4x3.txt
algorithm:
  type: value_iteration
  gamma: 0.95
)";

ConfigDocument document(const std::string& text) {
  return ConfigDocument::from_string(text, "test.yaml", testing::source_dir());
}

std::string error_of(const std::string& text, const std::vector<std::string>& overrides = {}) {
  try {
    ConfigDocument doc = document(text);
    for (const auto& o : overrides) doc.apply_override(o);
    resolve_experiment(doc, "unit");
  } catch (const InputError& e) {
    return e.what();
  }
  return "no error";
}

TEST(Config, ResolvesDefaultsAndTypes) {
  const ExperimentSpec spec = resolve_experiment(document(kValid), "unit");
  EXPECT_EQ(spec.name, "unit");
  EXPECT_EQ(spec.seed, 3u);
  EXPECT_EQ(spec.environment.type, "gridworld");
  EXPECT_DOUBLE_EQ(spec.environment.params.real("slip"), 0.2);
  EXPECT_EQ(spec.environment.params.string("map"),
            (testing::source_dir() / "configs/maps/4x3.txt").lexically_normal().string());
  EXPECT_DOUBLE_EQ(spec.algorithm.params.real("gamma"), 0.95);
  EXPECT_EQ(spec.algorithm.params.integer("max_iterations"), 1000);
  EXPECT_EQ(spec.evaluation.episodes, 100);
}

TEST(Config, OverridesApplyBeforeValidation) {
  ConfigDocument doc = document(kValid);
  doc.apply_override("algorithm.gamma=0.5");
  doc.apply_override("environment.slip=0");
  doc.apply_override("evaluation.episodes=1e3");  // integral scientific notation is an integer
  doc.apply_override("experiment.seed=12");
  const ExperimentSpec spec = resolve_experiment(doc, "unit");
  EXPECT_DOUBLE_EQ(spec.algorithm.params.real("gamma"), 0.5);
  EXPECT_DOUBLE_EQ(spec.environment.params.real("slip"), 0.0);
  EXPECT_EQ(spec.evaluation.episodes, 1000);
  EXPECT_EQ(spec.seed, 12u);
}

// A user arriving from EPyMARL, CleanRL, Stable-Baselines3 or MAPPO writes their names; the
// message says this project's, across sections, and whose name it was.
TEST(Config, NamesFromOtherFrameworksPointToThisProjectsKeys) {
  EXPECT_EQ(error_of(kValid, {"lr=0.1"}),
            "command line override 'lr=0.1': error: lr: unknown section 'lr'; did you mean "
            "'optimizer.learning_rate'? (EPyMARL's and CleanRL's lr)");
  EXPECT_EQ(error_of(kValid, {"algorithm.t_max=100"}),
            "command line override 'algorithm.t_max=100': error: algorithm.t_max: unknown key "
            "'t_max'; did you mean 'algorithm.total_steps'? (EPyMARL's t_max)");
  EXPECT_EQ(error_of(kValid, {"algorithm.type=mappo"}).substr(0, 150),
            std::string("command line override 'algorithm.type=mappo': error: algorithm.type: "
                        "unknown algorithm 'mappo': MAPPO is policy_gradient: PPO clipping, GAE "
                        "and a critic on the global state")
                .substr(0, 150));
  EXPECT_NE(error_of(kValid, {"algorithm.type=IPPO"})
                .find("policy_gradient with execution: "
                      "decentralized"),
            std::string::npos);
  // A spelling of this project's own key comes first, the other framework's meaning beside it.
  EXPECT_EQ(did_you_mean("n_steps", "n_step"),
            "; did you mean 'n_step'? (Stable-Baselines3's n_steps is algorithm.rollout_steps)");
  EXPECT_EQ(did_you_mean("gama", "gamma"), "; did you mean 'gamma'?");
  EXPECT_EQ(did_you_mean("zzz", ""), "");
}

TEST(Config, OverrideErrorsNameTheArgument) {
  EXPECT_EQ(error_of(kValid, {"algorithm.gama=0.5"}),
            "command line override 'algorithm.gama=0.5': error: algorithm.gama: unknown key "
            "'gama'; did you mean 'gamma'?");
  EXPECT_EQ(error_of(kValid, {"algorithm.gamma=2"}),
            "command line override 'algorithm.gamma=2': error: algorithm.gamma: 2 is out of "
            "range; expected a real number in [0, 1]");
  EXPECT_EQ(error_of(kValid, {"algorithm.gamma.x=1"}),
            "command line override 'algorithm.gamma.x=1': error: algorithm.gamma.x: cannot set a "
            "key inside 'algorithm.gamma', which is '0.95'");
  EXPECT_EQ(error_of(kValid, {"algorithm.gamma"}),
            "command line override 'algorithm.gamma': error: an override must look like "
            "key.path=value");
  EXPECT_EQ(error_of(kValid, {"algorithm..gamma=1"}),
            "command line override 'algorithm..gamma=1': error: algorithm..gamma: empty key in "
            "the key path");
}

// Inputs that made the YAML parser loop forever (yaml-cpp 0.7's LoadAll on a stray ','; found by
// fuzzing, tests/data/fuzz/fuzz_config/) and control bytes, which YAML does not allow: one clear
// error each.
TEST(Config, InputsThatHungTheParserAreMalformed) {
  EXPECT_EQ(error_of("- nt\n,ronment\n"), "test.yaml:2:1: error: malformed YAML: unexpected ','");
  EXPECT_EQ(error_of(",\n"), "test.yaml:1:1: error: malformed YAML: unexpected ','");
  EXPECT_EQ(error_of(std::string("a: 1\nb: \0\n", 10)),
            "test.yaml:2:4: error: control character 0x00 in the config; YAML allows only tab, "
            "line feed and carriage return");
}

TEST(Config, ErrorsPointAtLineAndColumn) {
  EXPECT_EQ(error_of(kValid + "  eta: -1\n"),
            "test.yaml:10:8: error: algorithm.eta: -1 is out of range; expected a real number > 0");
  EXPECT_EQ(error_of(kValid + "  max_iterations: many\n"),
            "test.yaml:10:19: error: algorithm.max_iterations: expected an integer in [1, "
            "1000000000], found 'many'");
  EXPECT_EQ(error_of(kValid + "  max_iterations: 1e10\n"),
            "test.yaml:10:19: error: algorithm.max_iterations: 1e10 is out of range; expected an "
            "integer in [1, 1000000000]");
  EXPECT_EQ(error_of(kValid + "  max_iterations: 99999999999999999999999\n"),
            "test.yaml:10:19: error: algorithm.max_iterations: 99999999999999999999999 is too "
            "large for a 64-bit integer; expected an integer in [1, 1000000000]");
  EXPECT_EQ(error_of(kValid + "  max_iterations: 2.5\n"),
            "test.yaml:10:19: error: algorithm.max_iterations: expected an integer in [1, "
            "1000000000], found '2.5'");
}

// The resolved config is a complete config: resolving it again gives the same text.
// A resolved config names its input files by their copies in the run folder (inputs/): read
// back from a folder holding them, it resolves to itself.
TEST(Config, ResolvedConfigIsAFixedPoint) {
  const ExperimentSpec spec = resolve_experiment(document(kValid), "unit");
  const std::string once = spec.resolved_yaml();
  const testing::TempDir run;
  copy_input_files(spec, run.path());
  EXPECT_NE(once.find("map: inputs/4x3.txt\n"), std::string::npos) << once;
  const ExperimentSpec again =
      resolve_experiment(ConfigDocument::from_string(once, "test.yaml", run.path()), "other");
  EXPECT_EQ(again.resolved_yaml(), once);
  EXPECT_EQ(again.name, "unit");
}

TEST(ClosestMatch, SuggestsOnlyPlausibleSpellings) {
  const std::vector<std::string> words = {"gamma", "eta", "max_iterations"};
  EXPECT_EQ(closest_match("gama", words), "gamma");
  EXPECT_EQ(closest_match("gmama", words), "gamma");
  EXPECT_EQ(closest_match("max_iteration", words), "max_iterations");
  EXPECT_EQ(closest_match("learning_rate", words), "");
}

}  // namespace
}  // namespace marl
