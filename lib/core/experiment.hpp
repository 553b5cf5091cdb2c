#pragma once

#include <cstdint>
#include <filesystem>
#include <iosfwd>
#include <optional>
#include <string>

#include "core/algorithm.hpp"
#include "core/config.hpp"
#include "core/fields.hpp"
#include "core/schema.hpp"
#include "core/sections.hpp"

namespace marl {

// A section that names a registered component by `type` and gives its parameters.
struct ComponentChoice {
  std::string type;
  Params params;
};

// A config after validation: every key known, typed and range-checked, defaults filled in.
struct ExperimentSpec {
  std::string name;
  std::uint64_t seed = 0;
  ComponentChoice environment;
  ComponentChoice algorithm;
  EvaluationSettings evaluation;
  Params experiment_params;
  Params evaluation_params;
  SectionValues sections;  // module sections (network, optimizer, ...)

  // The fully resolved config as YAML; running it reproduces this experiment. Module sections
  // appear when a component used them.
  std::string resolved_yaml() const;
};

// The `experiment:` section.
struct ExperimentDef {
  std::string name;  // empty: the config file's name
  std::uint64_t seed = 0;
};

// The fixed sections' key tables (also shown by `marl-run --list`).
const Fields<ExperimentDef>& experiment_fields();
const Fields<EvaluationSettings>& evaluation_fields();

// Validates a whole config. `default_name` names the experiment when experiment.name is unset
// (marl-run passes the config file's stem). Throws InputError.
ExperimentSpec resolve_experiment(const ConfigDocument& doc, const std::string& default_name);

struct RunOptions {
  // The run folder itself; by default results_root/<name>/<run-id>/ is created.
  std::optional<std::filesystem::path> out_dir;
  std::filesystem::path results_root = "results";
  std::ostream* console = nullptr;  // progress and the final report; nullptr runs quietly
  ProgressSettings progress;
};

struct RunOutcome {
  std::filesystem::path run_dir;
  JsonObject summary;
};

// Builds the environment and the algorithm (still an InputError if a component rejects its
// input), and only then creates the run folder, writes config.resolved.yaml, runs, and writes
// curves.csv, the algorithm's artifacts and summary.json.
RunOutcome run_experiment(const ExperimentSpec& spec, const RunOptions& options);

// Rebuilds the run in `run_dir` from its config.resolved.yaml, reloads the model it saved and
// evaluates the greedy policy for `episodes` episodes (the run's evaluation.episodes when
// absent), with the run's seed and evaluation stream. Throws InputError for a folder that holds
// no run or a run without a model.
ReturnStats evaluate_saved_run(const std::filesystem::path& run_dir, std::optional<int> episodes,
                               bool video = false);

// Prints every registered component and section with its parameters and defaults.
void print_component_list(std::ostream& out);

}  // namespace marl
