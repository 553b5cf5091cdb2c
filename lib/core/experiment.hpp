#pragma once

#include <cstdint>
#include <filesystem>
#include <iosfwd>
#include <memory>
#include <optional>
#include <string>

#include "core/algorithm.hpp"
#include "core/config.hpp"
#include "core/fields.hpp"
#include "core/observed_environment.hpp"
#include "core/schema.hpp"
#include "core/sections.hpp"

namespace marl {

/// A section that names a registered component by `type` and gives its parameters.
struct ComponentChoice {
  std::string type;  ///< the registered name
  Params params;     ///< its validated keys
};

/// A config after validation: every key known, typed and range-checked, defaults filled in.
struct ExperimentSpec {
  std::string name;                ///< names the results folder
  std::uint64_t seed = 0;          ///< the one seed of every random stream
  double memory_limit_gib = 0;     ///< experiment.memory_limit (0: the default share)
  long long checkpoint_every = 0;  ///< experiment.checkpoint_every
  double checkpoint_seconds =
      CheckpointSettings::kDefaultSeconds;  ///< experiment.checkpoint_seconds
  int threads = 0;                          ///< experiment.threads; 0: one per core
  long long train_log_every = 1000;         ///< experiment.train_log_every; 0: no train.csv
  ComponentChoice environment;              ///< the `environment:` section
  ComponentChoice algorithm;                ///< the `algorithm:` section
  EvaluationSettings evaluation;            ///< the `evaluation:` section
  Params experiment_params;                 ///< `experiment:` as validated (for error locations)
  Params evaluation_params;                 ///< `evaluation:` as validated (for error locations)
  SectionValues sections;                   ///< module sections (network, optimizer, ...)

  /// One file the run reads (a map, a game, a vehicle file), as the run folder keeps it.
  struct InputFile {
    std::string key;               ///< e.g. environment.map
    std::filesystem::path source;  ///< the file read, absolute
    std::string copy;              ///< its copy, relative to the run folder: inputs/NAME
  };
  /// The input files of the environment and the algorithm, each with the name of its copy.
  std::vector<InputFile> input_files() const;

  /// The fully resolved config as YAML; running it reproduces this experiment. Module sections
  /// appear when a component used them. Input files are named by their copies in the run folder
  /// (input_files()), so that the folder reruns, resumes and evaluates wherever it is moved.
  std::string resolved_yaml() const;
};

/// Copies `spec`'s input files into the run folder `run_dir` as its resolved config names them
/// (ExperimentSpec::input_files), unless a file already is its copy (a run of a run folder's own
/// config).
void copy_input_files(const ExperimentSpec& spec, const std::filesystem::path& run_dir);

/// The `experiment:` section.
struct ExperimentDef {
  std::string name;                ///< empty: the config file's name
  std::uint64_t seed = 0;          ///< the one seed of every random stream
  double memory_limit = 0.0;       ///< GiB the run may plan to use; 0: a share of physical memory
  long long checkpoint_every = 0;  ///< learner units between checkpoints; 0: by time only
  /// Seconds between checkpoints; 0: by units only.
  double checkpoint_seconds = CheckpointSettings::kDefaultSeconds;
  int threads = 0;  ///< worker threads of the learner; 0: one per core
  /// Environment steps between rows of train.csv (the step learners); 0: none.
  long long train_log_every = 1000;
};

/// The key table of `experiment:` (also shown by `marl-run --list`).
const Fields<ExperimentDef>& experiment_fields();
/// The key table of `evaluation:`.
const Fields<EvaluationSettings>& evaluation_fields();

/// Validates a whole config. `default_name` names the experiment when experiment.name is unset
/// (marl-run passes the config file's stem). Throws InputError.
ExperimentSpec resolve_experiment(const ConfigDocument& doc, const std::string& default_name);

/// The environment of `spec` with the decorators its sections ask for (marking those sections
/// used); throws InputError for parameters the environment refuses.
std::unique_ptr<Environment> build_environment(const ExperimentSpec& spec);

/// How a run is carried out: where its folder goes and what it prints.
struct RunOptions {
  /// The run folder itself; by default results_root/NAME/RUN-ID/ is created.
  std::optional<std::filesystem::path> out_dir;
  std::filesystem::path results_root = "results";  ///< parent of results/NAME/RUN-ID
  std::ostream* console = nullptr;  ///< progress and the final report; nullptr runs quietly
  ProgressSettings progress;        ///< the progress line
};

/// What a completed run leaves: its folder and its summary.
struct RunOutcome {
  std::filesystem::path run_dir;  ///< the run folder
  JsonObject summary;             ///< summary.json as written
};

/// Builds the environment and the algorithm (still an InputError if a component rejects its
/// input), and only then creates the run folder, writes config.resolved.yaml, runs, and writes
/// curves.csv, the algorithm's artifacts and summary.json.
RunOutcome run_experiment(const ExperimentSpec& spec, const RunOptions& options);

/// Continues the killed run in `run_dir` from its newest whole checkpoint (or from the start when
/// it wrote none, or its algorithm writes none), in the same folder, to the same bytes an
/// uninterrupted run writes. Throws InputError for a folder without a run, a run that finished
/// and one still running.
RunOutcome resume_run(const std::filesystem::path& run_dir, const RunOptions& options);

/// run_experiment, or with `resume` the resumption of the run in that folder (resume_run).
RunOutcome run_in_folder(const ExperimentSpec& spec, const RunOptions& options,
                         const std::filesystem::path* resume);

/// Rebuilds the run in `run_dir` from its config.resolved.yaml, reloads the model it saved and
/// evaluates the greedy policy for `episodes` episodes (the run's evaluation.episodes when
/// absent), with the run's seed and evaluation stream. Throws InputError for a folder that holds
/// no run, a run whose summary.json does not say it completed, a file the run wrote that is gone,
/// is no longer a regular file or whose size and checksum changed, and a run without a model.
/// Writes eval.json (the run's seed, evaluation_fields and steps_mean). `video` also writes
/// eval.avi and eval.png (the first evaluation.video_episodes episodes), `trajectory`
/// eval.trajectory.jsonl: the first `episodes` episodes where `episodes` is given, else the
/// first evaluation.trajectory_episodes.
ReturnStats evaluate_saved_run(const std::filesystem::path& run_dir, std::optional<int> episodes,
                               bool video = false, bool trajectory = false);

/// A completed run's saved greedy policy and what it refers to, for code that steps the
/// environment itself (marl_run.load_policy): write what the agents see into `observed` (each
/// agent's observation and mask, and the global state where policy.reads_state), then
/// policy.act(*observed, actions) gives the action every agent of the run takes there, and
/// policy.episode_start (where set) is called at each episode's start.
struct SavedRunPolicy {
  ExperimentSpec spec;                            ///< the run's resolved config
  std::unique_ptr<Environment> env;               ///< an instance of the run's environment
  std::unique_ptr<Algorithm> algorithm;           ///< the learner the policy refers into
  std::unique_ptr<ObservedEnvironment> observed;  ///< what the policy reads
  GreedyPolicy policy;                            ///< the run's greedy policy, reloaded
};

/// The policy of the completed run in `run_dir` (the checks of check_saved_run), reloaded as the
/// run's evaluations executed it. Throws InputError for a run whose algorithm saved no model of
/// a policy (Algorithm::load_policy) and for one whose policy reads the environment's state
/// index, which no agent observes.
SavedRunPolicy load_saved_policy(const std::filesystem::path& run_dir);

/// The checks evaluate_saved_run makes of a run folder before it builds anything (a completed
/// run whose files are the ones it wrote, a config that resolves), and the run's spec. `view`
/// makes them too.
ExperimentSpec check_saved_run(const std::filesystem::path& run_dir);

/// Prints every registered component and section with its parameters and defaults.
void print_component_list(std::ostream& out);

}  // namespace marl
