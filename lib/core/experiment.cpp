#include "core/experiment.hpp"

#include "core/cpu.hpp"
#include "core/decorators.hpp"

#include <fcntl.h>
#include <sys/file.h>
#include <unistd.h>

#include <algorithm>
#include <cerrno>
#include <chrono>
#include <csignal>
#include <cstring>
#include <ctime>
#include <fstream>
#include <iomanip>
#include <iostream>
#include <iterator>
#include <ostream>
#include <sstream>
#include <system_error>

#include "core/environment.hpp"
#include "core/foreign_names.hpp"
#include "core/memory.hpp"
#include "core/parallel.hpp"
#include "core/registry.hpp"
#include "core/text.hpp"
#include "core/version.hpp"

namespace marl {

namespace fs = std::filesystem;

const Fields<ExperimentDef>& experiment_fields() {
  static const Fields<ExperimentDef> fields = [] {
    Fields<ExperimentDef> f;
    f.add("name", &ExperimentDef::name,
          "names the results folder results/<name>/; empty means the config file's name");
    f.add("seed", &ExperimentDef::seed, "the one seed behind every random stream of the run")
        .at_least(0);
    f.add("checkpoint_every", &ExperimentDef::checkpoint_every,
          "learners checkpoint after this many of their units (iterations, trajectories, "
          "steps); 0: by time only")
        .at_least(0);
    f.add("threads", &ExperimentDef::threads,
          "worker threads: value iteration's model building and sweeps, factored value "
          "iteration's sweeps, the evaluation episodes of value iteration, TBVI and DQN; 0: one "
          "per core. Results do not depend on it")
        .in_range(0, 1024);
    f.add("checkpoint_seconds", &ExperimentDef::checkpoint_seconds,
          "and after this many seconds of wall-clock time; 0: by units only (both 0: never). "
          "marl-run resume RUN_DIR continues a killed run from its last checkpoint")
        .at_least(0);
    f.add("train_log_every", &ExperimentDef::train_log_every,
          "the learners that count environment steps (dqn, drqn, the team learners, "
          "policy_gradient) write a row of training statistics to train.csv every this many "
          "steps and at the last (episode returns and lengths, loss, TD error, Q, epsilon, "
          "learning rate, gradient norm; entropy for policy_gradient), with each row's time and "
          "steps per second in train_wall.csv; 0: no train.csv")
        .in_range(0, 1e12);
    f.add("memory_limit", &ExperimentDef::memory_limit,
          "GiB of memory the run may plan to use: every large allocation (compiled model, replay "
          "memory, networks, feature tables) is estimated from the config and refused above it; "
          "0 means 80% of the machine's physical memory")
        .at_least(0);
    return f;
  }();
  return fields;
}

const Fields<EvaluationSettings>& evaluation_fields() {
  static const Fields<EvaluationSettings> fields = [] {
    Fields<EvaluationSettings> f;
    f.add("episodes", &EvaluationSettings::episodes, "greedy-policy episodes per evaluation")
        .in_range(1, 1e9);
    f.add("every", &EvaluationSettings::every,
          "evaluate every this many of the algorithm's units: sweeps, trajectories or rounds "
          "for the planners and nfq, environment steps for dqn and the team learners")
        .in_range(1, 1e9);
    f.add("video", &EvaluationSettings::video,
          "after the run, replay the saved policy and write evaluation.avi (MJPG) and "
          "evaluation.png");
    f.add("video_episodes", &EvaluationSettings::video_episodes, "episodes in the video")
        .in_range(1, 1000);
    f.add("frame_size", &EvaluationSettings::frame_size, "video frame width and height, pixels")
        .in_range(64, 4096);
    f.add("trajectory", &EvaluationSettings::trajectory,
          "after the run, replay the saved policy and write what the environment's recorder "
          "records of it, sampled at trajectory_rate, to evaluation.trajectory.jsonl (the 3-D "
          "viewer's input; environments with a recorder: uav_team)");
    f.add("trajectory_rate", &EvaluationSettings::trajectory_rate,
          "samples per second of simulated time (rounded to whole simulation steps)")
        .in_range(0.01, 1000);
    f.add("trajectory_episodes", &EvaluationSettings::trajectory_episodes,
          "episodes in the trajectory")
        .in_range(1, 1000);
    return f;
  }();
  return fields;
}

namespace {

std::vector<std::string> section_names() {
  std::vector<std::string> names = {"experiment", "environment", "algorithm", "evaluation"};
  for (const auto& s : SectionRegistry::global().entries()) names.push_back(s.name);
  return names;
}

template <class RegistryT>
ComponentChoice resolve_component(const ConfigDocument& doc, const std::string& section,
                                  const RegistryT& registry) {
  const YAML::Node node = doc.root()[section];
  if (!node.IsDefined() || node.IsNull()) {
    throw InputError(doc.location(node, section), section,
                     "missing required section (expected a mapping with 'type: <one of " +
                         join_alternatives(registry.names()) + ">')");
  }
  std::optional<YAML::Node> found;
  for (const auto& [key, value] : doc.mapping_entries(node, section)) {
    if (key == "type") found = value;
  }
  const std::string type_path = section + ".type";
  if (!found) {
    throw InputError(
        doc.location(node, section), type_path,
        "missing required key (expected one of " + join_alternatives(registry.names()) + ")");
  }
  const YAML::Node type_node = *found;
  if (!type_node.IsScalar()) {
    throw InputError(
        doc.location(type_node, type_path), type_path,
        "expected the name of a component, one of " + join_alternatives(registry.names()));
  }
  const std::string type = type_node.Scalar();
  const auto* entry = registry.find(type);
  if (!entry) {
    std::string message = "unknown " + section + " '" + printable(type) + "'";
    const std::string guess = closest_match(type, registry.names());
    const std::string foreign = section == "algorithm" ? foreign_algorithm_hint(type) : "";
    message += !foreign.empty() ? ": " + foreign
               : guess.empty()  ? "; expected one of " + join_alternatives(registry.names())
                                : "; did you mean '" + guess + "'?";
    throw InputError(doc.location(type_node, type_path), type_path, message);
  }
  static const std::vector<std::string> reserved = {"type"};
  return {type, doc.validate_section(node, section, entry->schema, reserved)};
}

bool is_safe_name(const std::string& name) {
  if (name.empty() || name == "." || name == "..") return false;
  for (char c : name) {
    if (!std::isalnum(static_cast<unsigned char>(c)) && c != '-' && c != '_' && c != '.') {
      return false;
    }
  }
  return true;
}

std::string utc_timestamp() {
  const std::time_t now = std::chrono::system_clock::to_time_t(std::chrono::system_clock::now());
  std::tm tm{};
  gmtime_r(&now, &tm);
  std::ostringstream s;
  s << std::put_time(&tm, "%Y%m%d-%H%M%S");
  return s.str();
}

InputError out_error(const std::string& message) {
  return InputError({"command line", 0, 0}, "--out", message);
}

// Everything about the run folder's path that is the user's to fix, checked before anything is
// built or run: a name too long for the filesystem, a dangling link, a file where a folder must
// be, a folder that cannot be written, a folder that already holds something.
void check_run_path(const fs::path& dir, bool must_be_empty) {
  std::error_code ec;
  const std::string shown = "'" + printable(dir.string()) + "'";
  for (const auto& part : dir) {
    if (part.string().size() > 255) {
      throw out_error(shown + " has a name of " + std::to_string(part.string().size()) +
                      " bytes; the filesystem allows 255");
    }
  }
  const fs::file_status link = fs::symlink_status(dir, ec);
  if (fs::is_symlink(link) && !fs::exists(fs::status(dir, ec))) {
    throw out_error(shown + " is a symbolic link to nothing");
  }
  if (fs::exists(dir, ec)) {
    if (!fs::is_directory(dir, ec)) throw out_error(shown + " exists and is not a folder");
    if (must_be_empty && !fs::is_empty(dir, ec)) {
      throw out_error(shown + " is not empty; refusing to mix or overwrite results");
    }
    if (::access(dir.c_str(), W_OK | X_OK) != 0) throw out_error(shown + " cannot be written");
    return;
  }
  // The nearest part of the path that exists must be a folder we may write into.
  fs::path existing = fs::absolute(dir, ec).parent_path();
  while (!existing.empty() && !fs::exists(fs::symlink_status(existing, ec))) {
    if (existing == existing.root_path()) break;
    existing = existing.parent_path();
  }
  if (fs::is_symlink(fs::symlink_status(existing, ec)) && !fs::exists(existing, ec)) {
    throw out_error(shown + " lies under '" + printable(existing.string()) +
                    "', a symbolic link to nothing");
  }
  if (!fs::is_directory(existing, ec)) {
    throw out_error(shown + " lies under '" + printable(existing.string()) +
                    "', which is not a folder");
  }
  if (::access(existing.c_str(), W_OK | X_OK) != 0) {
    throw out_error("cannot create " + shown + ": '" + printable(existing.string()) +
                    "' cannot be written");
  }
}

// The folder's lock: an flock on .marl-run.lock held while the run lives. Of two runs started
// together one gets it and the other is refused; a run killed with -9 lets go of it at once (the
// kernel drops the lock with the process), so `marl-run resume` can take its folder over.
constexpr const char* kLockName = ".marl-run.lock";

// The lock's file descriptor, or -1 when a live run holds it.
int lock_folder(const fs::path& dir) {
  const fs::path lock = dir / kLockName;
  const int fd = ::open(lock.c_str(), O_CREAT | O_RDWR | O_CLOEXEC, 0644);
  if (fd < 0) {
    throw out_error("cannot claim '" + printable(dir.string()) + "': " + std::strerror(errno));
  }
  if (::flock(fd, LOCK_EX | LOCK_NB) != 0) {
    ::close(fd);
    return -1;
  }
  // The pid is for the person looking; a disk too full for these bytes still lets the run go on
  // to say why it fails in its summary.
  const std::string pid = std::to_string(::getpid()) + "\n";
  [[maybe_unused]] const int cut = ::ftruncate(fd, 0);
  [[maybe_unused]] const auto written = ::pwrite(fd, pid.data(), pid.size(), 0);
  return fd;
}

void unlock_folder(const fs::path& dir, int fd) {
  std::error_code ec;
  fs::remove(dir / kLockName, ec);
  ::close(fd);
}

int claim_empty_folder(const fs::path& dir) {
  std::error_code ec;
  fs::create_directories(dir, ec);
  if (ec && !fs::is_directory(dir)) {
    throw out_error("cannot create '" + printable(dir.string()) + "': " + ec.message());
  }
  const int fd = lock_folder(dir);
  if (fd < 0) {
    throw out_error("'" + printable(dir.string()) +
                    "' was claimed by another run started at the same time");
  }
  for (const auto& entry : fs::directory_iterator(dir, ec)) {
    if (entry.path().filename() != kLockName) {
      unlock_folder(dir, fd);
      throw out_error("'" + printable(dir.string()) +
                      "' is not empty; refusing to mix or overwrite results");
    }
  }
  return fd;
}

fs::path default_parent(const ExperimentSpec& spec, const RunOptions& options) {
  return options.results_root / spec.name;
}

void check_run_paths(const ExperimentSpec& spec, const RunOptions& options) {
  if (options.out_dir) {
    check_run_path(*options.out_dir, true);
    return;
  }
  // Without --out the folder is named by experiment.name: a name too long is that key's fault.
  if (spec.name.size() > 255) {
    const auto* entry = spec.experiment_params.find("name");
    throw InputError(entry ? entry->where : spec.experiment_params.section_where(),
                     "experiment.name",
                     "a name of " + std::to_string(spec.name.size()) +
                         " bytes names the run's folder (results/<name>/...), and the "
                         "filesystem allows 255; shorten it, or give the folder with --out");
  }
  check_run_path(default_parent(spec, options), false);
}

// The run's folder, claimed: its path and the lock's descriptor.
struct ClaimedFolder {
  fs::path dir;
  int lock = -1;
};

ClaimedFolder create_run_dir(const ExperimentSpec& spec, const RunOptions& options) {
  std::error_code ec;
  if (options.out_dir) return {*options.out_dir, claim_empty_folder(*options.out_dir)};
  const fs::path parent = default_parent(spec, options);
  fs::create_directories(parent, ec);
  if (ec) throw std::runtime_error("cannot create " + parent.string() + ": " + ec.message());
  const std::string base = utc_timestamp() + "-seed" + std::to_string(spec.seed);
  for (int attempt = 1;; ++attempt) {
    const fs::path dir = parent / (attempt == 1 ? base : base + "-" + std::to_string(attempt));
    // create_directory is exclusive: two runs started in the same second get two folders.
    if (fs::create_directory(dir, ec)) return {dir, claim_empty_folder(dir)};
    if (ec) throw std::runtime_error("cannot create " + dir.string() + ": " + ec.message());
  }
}

// Lets go of the folder's lock when the run ends, however it ends.
class FolderClaim {
 public:
  explicit FolderClaim(ClaimedFolder folder) : folder_(std::move(folder)) {}
  FolderClaim(const FolderClaim&) = delete;
  FolderClaim& operator=(const FolderClaim&) = delete;
  ~FolderClaim() { unlock_folder(folder_.dir, folder_.lock); }
  const fs::path& dir() const { return folder_.dir; }

 private:
  ClaimedFolder folder_;
};

}  // namespace

ExperimentSpec resolve_experiment(const ConfigDocument& doc, const std::string& default_name) {
  const std::vector<std::string> known_sections = section_names();
  for (const auto& [key, value] : doc.mapping_entries(doc.root(), "")) {
    bool known = false;
    for (const auto& s : known_sections) known = known || s == key;
    if (!known) {
      std::string message = "unknown section '" + printable(key) + "'";
      const std::string hint = did_you_mean(key, closest_match(key, known_sections));
      message += hint.empty() ? "; sections are " + join_alternatives(known_sections) : hint;
      YAML::Node key_node;
      for (const auto& kv : doc.root()) {
        if (kv.first.IsScalar() && kv.first.Scalar() == key) key_node = kv.first;
      }
      throw InputError(doc.location(key_node, key), key, message);
    }
  }
  ExperimentSpec spec;
  spec.experiment_params =
      doc.validate_section(doc.root()["experiment"], "experiment", experiment_fields().schema());
  ExperimentDef experiment = experiment_fields().read(spec.experiment_params);
  spec.name = experiment.name.empty() ? default_name : experiment.name;
  if (!is_safe_name(spec.name)) {
    spec.experiment_params.fail("name",
                                "'" + printable(spec.name) +
                                    "' cannot name a folder; use letters, digits, '-', '_' or '.'");
  }
  spec.experiment_params.set("name", spec.name, spec.experiment_params.find("name")->where);
  spec.seed = experiment.seed;
  spec.memory_limit_gib = experiment.memory_limit;
  spec.checkpoint_every = experiment.checkpoint_every;
  spec.checkpoint_seconds = experiment.checkpoint_seconds;
  spec.train_log_every = experiment.train_log_every;
  spec.threads = experiment.threads;
  spec.environment = resolve_component(doc, "environment", EnvironmentRegistry::global());
  spec.algorithm = resolve_component(doc, "algorithm", AlgorithmRegistry::global());
  spec.evaluation_params =
      doc.validate_section(doc.root()["evaluation"], "evaluation", evaluation_fields().schema());
  spec.evaluation = evaluation_fields().read(spec.evaluation_params);
  for (const auto& def : SectionRegistry::global().entries()) {
    const YAML::Node node = doc.root()[def.name];
    SectionValues::Entry entry;
    entry.present = node.IsDefined() && !node.IsNull();
    entry.where = doc.location(node, def.name);
    entry.value = def.parse(doc, node, def.name);
    spec.sections.set(def.name, std::move(entry));
  }
  return spec;
}

std::vector<ExperimentSpec::InputFile> ExperimentSpec::input_files() const {
  std::vector<InputFile> files;
  const auto add = [&](const ComponentChoice& component, const Schema& schema) {
    for (const ParamSpec& spec : schema.params()) {
      if (spec.kind != ParamKind::InputFile) continue;
      const std::string key = component.params.section() + "." + spec.name;
      const fs::path source = component.params.string(spec.name);
      std::string copy = "inputs/" + source.filename().string();
      for (const InputFile& f : files) {
        if (f.copy == copy && f.source != source)
          copy = "inputs/" + key + "-" + source.filename().string();
      }
      files.push_back({key, source, copy});
    }
  };
  add(environment, EnvironmentRegistry::global().find(environment.type)->schema);
  add(algorithm, AlgorithmRegistry::global().find(algorithm.type)->schema);
  return files;
}

void copy_input_files(const ExperimentSpec& spec, const fs::path& run_dir) {
  for (const ExperimentSpec::InputFile& f : spec.input_files()) {
    const fs::path copy = run_dir / f.copy;
    std::error_code ec;
    if (fs::exists(copy, ec) && fs::equivalent(copy, f.source, ec)) continue;
    fs::create_directories(copy.parent_path());
    fs::copy_file(f.source, copy, fs::copy_options::overwrite_existing);
  }
}

std::string ExperimentSpec::resolved_yaml() const {
  const std::vector<InputFile> inputs = input_files();
  YAML::Emitter out;
  out << YAML::BeginMap;
  out << YAML::Key << "experiment" << YAML::Value << YAML::BeginMap;
  emit_field_values(out, experiment_fields().write(experiment_fields().read(experiment_params)));
  out << YAML::EndMap;
  const auto emit_component = [&](const ComponentChoice& component, const auto& registry) {
    out << YAML::Key << component.params.section() << YAML::Value << YAML::BeginMap;
    out << YAML::Key << "type" << YAML::Value << component.type;
    FieldValues values = registry.find(component.type)->resolve(component.params);
    for (auto& [key, value] : values) {
      for (const InputFile& f : inputs) {
        if (f.key == component.params.section() + "." + key) value = f.copy;
      }
    }
    emit_field_values(out, values);
    out << YAML::EndMap;
  };
  emit_component(environment, EnvironmentRegistry::global());
  emit_component(algorithm, AlgorithmRegistry::global());
  out << YAML::Key << "evaluation" << YAML::Value << YAML::BeginMap;
  emit_field_values(out, evaluation_fields().write(evaluation));
  out << YAML::EndMap;
  for (const auto& [name, entry] : sections.entries()) {
    if (!entry.used) continue;
    out << YAML::Key << name << YAML::Value;
    SectionRegistry::global().find(name)->emit(out, entry.value);
  }
  out << YAML::EndMap;
  return std::string("# Resolved by marl-run ") + std::string(version()) + " (" +
         std::string(source_commit()) + "); run it again with: marl-run <this file>\n" +
         out.c_str() + "\n";
}

std::unique_ptr<Environment> build_environment(const ExperimentSpec& spec) {
  const auto& env_entry = *EnvironmentRegistry::global().find(spec.environment.type);
  return EnvironmentHooks::global().decorate(env_entry.build(spec.environment.params),
                                             spec.sections);
}

namespace {

// A video needs a policy to replay and a picture of the domain; both are checked before
// training, so a night's run does not end without its video.
void check_decorator_sections(const ExperimentSpec& spec, const Algorithm& algorithm) {
  const EnvironmentHooks& hooks = EnvironmentHooks::global();
  const auto refuse = [&](const std::vector<std::string>& names, const char* what) {
    for (const std::string& name : names) {
      throw InputError(spec.sections.entries().at(name).where, name,
                       "algorithm '" + spec.algorithm.type +
                           "' with these settings does not learn from the " + what +
                           ", so this section would be ignored; remove it");
    }
  };
  if (!algorithm.reads_state()) refuse(hooks.state_sections(spec.sections), "global state");
  if (!algorithm.reads_observations()) {
    refuse(hooks.observation_sections(spec.sections), "agents' own observations");
  }
}

void check_video(const ExperimentSpec& spec, const Environment& env, const Algorithm& algorithm,
                 const SourceLocation& where) {
  const EnvironmentHooks& hooks = EnvironmentHooks::global();
  if (!hooks.video_recorder()) {
    throw InputError(where, "evaluation.video", "this build has no video recorder");
  }
  if (!hooks.can_render(env)) {
    throw InputError(where, "evaluation.video",
                     "environment '" + spec.environment.type + "' has no renderer");
  }
  if (const std::string why = hooks.video_unavailable(); !why.empty()) {
    throw InputError(where, "evaluation.video", why);
  }
  if (!algorithm.can_evaluate_saved()) {
    throw InputError(
        where, "evaluation.video",
        "algorithm '" + spec.algorithm.type + "' saves no policy to replay into a video");
  }
}

// The same for a trajectory: a recorder for this environment and a saved policy to replay.
void check_trajectory(const ExperimentSpec& spec, const Environment& env,
                      const Algorithm& algorithm, const SourceLocation& where) {
  const EnvironmentHooks& hooks = EnvironmentHooks::global();
  if (const std::string why = hooks.trajectory_unavailable(env); !why.empty()) {
    throw InputError(where, "evaluation.trajectory",
                     "environment '" + spec.environment.type + "': " + why);
  }
  if (!algorithm.can_evaluate_saved()) {
    throw InputError(
        where, "evaluation.trajectory",
        "algorithm '" + spec.algorithm.type + "' saves no policy to replay into a trajectory");
  }
}

// Replays the saved policy into `file`: the first `episodes` evaluation episodes of the run's
// evaluation stream, so the trajectory is the start of the run's last evaluation.
ReturnStats record_trajectory(const ExperimentSpec& spec, Environment& env, Algorithm& algorithm,
                              const fs::path& run_dir, const fs::path& file, int episodes,
                              int evaluated) {
  // "baseline (random), seed 0": the policy of a baseline, the execution of an actor-critic.
  std::string label = spec.algorithm.type;
  for (const char* key : {"policy", "execution"}) {
    if (spec.algorithm.params.find(key)) label += " (" + spec.algorithm.params.string(key) + ")";
  }
  const TrajectoryRequest request{file, spec.evaluation.trajectory_rate, episodes,
                                  label + ", seed " + std::to_string(spec.seed)};
  ReturnStats stats;
  EnvironmentHooks::global().trajectory_recorder()(env, request, [&](Environment& recording) {
    stats = algorithm.evaluate_saved(run_dir, recording, RngStreams(spec.seed), evaluated);
  });
  return stats;
}

}  // namespace

namespace {

// What a failure says in summary.json and on stderr. An allocation that fails is named for what
// it is; the sizes that the config sets are refused before this with an estimate (memory_limit).
std::string failure_message(const std::exception& e) {
  if (dynamic_cast<const std::bad_alloc*>(&e)) {
    return "out of memory (" + std::string(e.what()) +
           "): the run needed more memory than the machine could give";
  }
  return e.what();
}

// Every file of the finished run with its fingerprint; eval checks them before it trusts one.
JsonObject file_manifest(const fs::path& run_dir) {
  std::vector<std::string> names;
  for (const auto& entry : fs::directory_iterator(run_dir)) {
    const std::string name = entry.path().filename().string();
    if (entry.is_regular_file() && name != "summary.json" && name != kLockName &&
        !name.ends_with(".tmp")) {
      names.push_back(name);
    }
  }
  // The copies of the input files (ExperimentSpec::input_files), so that eval refuses an edited
  // map as it refuses an edited model.
  std::error_code ec;
  for (const auto& entry : fs::directory_iterator(run_dir / "inputs", ec)) {
    if (entry.is_regular_file()) names.push_back("inputs/" + entry.path().filename().string());
  }
  // A curve still being finished is listed under the name it is about to take.
  for (std::string& name : names) {
    if (name.ends_with(".partial")) name.resize(name.size() - std::string_view(".partial").size());
  }
  std::sort(names.begin(), names.end());
  JsonObject files;
  for (const auto& name : names) {
    fs::path path = run_dir / name;
    if (!fs::exists(path, ec)) path += ".partial";
    files.set(name, file_fingerprint(path));
  }
  return files;
}

// summary.json, or a runtime_error that says why it could not be written (marl-run prints it).
void write_summary(const fs::path& run_dir, const JsonObject& summary, const std::string& failure) {
  try {
    write_file_atomically(run_dir / "summary.json", summary.dump() + "\n");
  } catch (const std::exception& e) {
    throw std::runtime_error((failure.empty() ? "" : failure + "; and ") +
                             "summary.json could not be written: " + e.what());
  }
}

MemoryBudget memory_budget(const ExperimentSpec& spec) {
  return MemoryBudget(spec.memory_limit_gib, spec.experiment_params.find("memory_limit")->where,
                      spec.checkpoint_every > 0 || spec.checkpoint_seconds > 0);
}

}  // namespace

namespace {

// A killed run's folder, taken over for `marl-run resume`: no live run may hold its lock.
ClaimedFolder claim_for_resume(const fs::path& dir) {
  const int fd = lock_folder(dir);
  if (fd < 0) {
    throw InputError({printable(dir.string()), 0, 0}, "",
                     "the run is still going (another process holds its lock); resume only a run "
                     "that was killed");
  }
  return {dir, fd};
}

// The newest whole checkpoint of a run folder: checkpoint.new (written, not yet renamed), then
// checkpoint.bin, then checkpoint.prev.bin; a truncated or corrupted one is passed over, and
// `passed_over` says which and why ("checkpoint.bin: corrupt: ...").
std::optional<CheckpointFile> newest_checkpoint(const fs::path& dir,
                                                std::vector<std::string>& passed_over) {
  for (const char* name : {"checkpoint.new", "checkpoint.bin", "checkpoint.prev.bin"}) {
    std::string why;
    if (auto file = read_checkpoint(dir / name, &why)) return file;
    if (!why.empty()) passed_over.push_back(std::string(name) + ": " + why);
  }
  return std::nullopt;
}

// The first key whose value differs between two resolved configs ("algorithm.gamma"), with both
// values as written; empty when they are the same.
struct ConfigChange {
  std::string key, before, after;
};
std::optional<ConfigChange> first_change(const YAML::Node& before, const YAML::Node& after,
                                         const std::string& path) {
  auto text = [](const YAML::Node& n) {
    if (!n.IsDefined() || n.IsNull()) return std::string("(absent)");
    if (n.IsScalar()) return n.Scalar();
    YAML::Emitter out;
    out << YAML::Flow << n;
    return std::string(out.c_str());
  };
  if (before.IsMap() && after.IsMap()) {
    for (const auto& kv : after) {
      const std::string key = kv.first.as<std::string>();
      const std::string sub = path.empty() ? key : path + "." + key;
      if (auto change = first_change(before[key], kv.second, sub)) return change;
    }
    for (const auto& kv : before) {
      const std::string key = kv.first.as<std::string>();
      if (!after[key]) {
        return ConfigChange{path.empty() ? key : path + "." + key, text(kv.second), "(absent)"};
      }
    }
    return std::nullopt;
  }
  if (text(before) != text(after)) return ConfigChange{path, text(before), text(after)};
  return std::nullopt;
}

// config.resolved.yaml and the copies of the input files it names.
void write_resolved_config(const fs::path& run_dir, const ExperimentSpec& spec,
                           const std::string& resolved) {
  copy_input_files(spec, run_dir);
  write_file_atomically(run_dir / "config.resolved.yaml", resolved);
}

// A resume continues the run as its checkpoint was configured: a config.resolved.yaml edited
// since would make a hybrid run (the old steps under one gamma, the rest under another) that
// still says "completed", so it is refused at the first key that differs.
void check_resumed_config(const fs::path& run_dir, const std::string& checkpointed,
                          const std::string& resolved) {
  const auto change = first_change(YAML::Load(checkpointed), YAML::Load(resolved), "");
  if (!change) return;
  const fs::path file = run_dir / "config.resolved.yaml";
  const ConfigDocument doc = ConfigDocument::from_file(file);
  YAML::Node node = doc.root();
  std::string_view rest = change->key;
  while (!rest.empty() && node.IsMap()) {
    const std::size_t dot = rest.find('.');
    const YAML::Node next = node[std::string(rest.substr(0, dot))];
    if (!next) break;
    node.reset(next);
    rest = dot == std::string_view::npos ? std::string_view() : rest.substr(dot + 1);
  }
  throw InputError(doc.location(node, change->key), change->key,
                   "changed since the run's last checkpoint (" + printable(change->before) +
                       " then, " + printable(change->after) +
                       " now); resume continues the run as it was configured: undo the edit, "
                       "or start a new run with the new value");
}

}  // namespace

RunOutcome run_experiment(const ExperimentSpec& spec, const RunOptions& options) {
  return run_in_folder(spec, options, nullptr);
}

RunOutcome resume_run(const fs::path& run_dir, const RunOptions& options) {
  const fs::path config = run_dir / "config.resolved.yaml";
  std::error_code ec;
  if (!fs::is_regular_file(config, ec)) {
    throw InputError({printable(run_dir.string()), 0, 0}, "",
                     "not a run folder (it has no config.resolved.yaml)");
  }
  const fs::path summary = run_dir / "summary.json";
  if (fs::exists(summary, ec)) {
    const std::string text = [&] {
      std::ifstream in(summary);
      return std::string((std::istreambuf_iterator<char>(in)), std::istreambuf_iterator<char>());
    }();
    for (const char* done : {"completed", "diverged"}) {
      if (text.find(std::string("\"status\": \"") + done + "\"") != std::string::npos) {
        throw InputError({printable(run_dir.string()), 0, 0}, "",
                         std::string("the run has finished (") + done + "); nothing to resume");
      }
    }
  }
  const ConfigDocument doc = ConfigDocument::from_file(config);
  const ExperimentSpec spec = resolve_experiment(doc, run_dir.filename().string());
  RunOptions resumed = options;
  resumed.out_dir = run_dir;
  return run_in_folder(spec, resumed, &run_dir);
}

RunOutcome run_in_folder(const ExperimentSpec& spec, const RunOptions& options,
                         const fs::path* resume) {
  if (!resume) check_run_paths(spec, options);
  const MemoryBudget budget = memory_budget(spec);
  const ScopedMemoryBudget scoped_budget(budget);
  // Warnings go to stderr once the run is built and into summary.json, so a sweep's folders keep
  // them.
  ScopedWarnings warnings;
  RunOutcome outcome;
  JsonObject& summary = outcome.summary;
  // The estimate beside the measure: what the builders planned and the process's peak.
  const auto record_memory = [&] {
    JsonObject memory;
    memory.set("limit_bytes", budget.limit_bytes());
    memory.set("planned_bytes", budget.planned_bytes());
    memory.set("peak_resident_bytes", static_cast<std::int64_t>(peak_resident_bytes()));
    summary.set_object("memory", std::move(memory));
    if (!warnings.lines().empty()) {
      std::string all;
      for (const std::string& line : warnings.lines()) all += (all.empty() ? "" : "\n") + line;
      summary.set("warnings", all);
    }
  };
  summary.set("experiment", spec.name);
  summary.set("seed", static_cast<std::int64_t>(spec.seed));
  summary.set("environment", spec.environment.type);
  summary.set("algorithm", spec.algorithm.type);
  summary.set("version", std::string(version()));
  summary.set("commit", std::string(source_commit()));
  summary.set("built_for", build_cpu_description());
  const auto start = std::chrono::steady_clock::now();
  auto wall_time = [&] {
    return std::chrono::duration<double>(std::chrono::steady_clock::now() - start).count();
  };

  std::unique_ptr<Environment> env;
  std::unique_ptr<Algorithm> algorithm;
  try {
    const auto& algo_entry = *AlgorithmRegistry::global().find(spec.algorithm.type);
    spec.sections.reset_use();
    env = build_environment(spec);
    algorithm =
        algo_entry.build(spec.algorithm.params,
                         AlgorithmContext{*env, spec.sections, resolve_threads(spec.threads)});
    check_decorator_sections(spec, *algorithm);
    // The default is in every resolved config, so only another length is refused.
    if (!algorithm->counts_environment_steps() && spec.train_log_every > 0 &&
        spec.train_log_every != ExperimentDef{}.train_log_every) {
      spec.experiment_params.fail("train_log_every",
                                  spec.algorithm.type +
                                      " counts no environment steps and writes no train.csv (its "
                                      "curve is curves.csv); remove the key or set it to 0");
    }
    // A step learner's evaluation.every counts environment steps: N episodes every K <= N steps
    // evaluate at least as many steps as the run trains (a planner's config run by dqn: every 1).
    if (algorithm->counts_environment_steps() &&
        spec.evaluation.episodes >= spec.evaluation.every) {
      spec.evaluation_params.warn(
          "every",
          std::to_string(spec.evaluation.every) + " environment step" +
              (spec.evaluation.every == 1 ? "" : "s") + " (what it counts for " +
              spec.algorithm.type + ") between evaluations of " +
              std::to_string(spec.evaluation.episodes) +
              " episodes each: the evaluations take more environment steps than the training; "
              "raise it (the step learners' shipped configs use thousands)");
    }
    if (spec.evaluation.trajectory) {
      check_trajectory(spec, *env, *algorithm, spec.evaluation_params.find("trajectory")->where);
    }
    if (spec.evaluation.video) {
      check_video(spec, *env, *algorithm, spec.evaluation_params.find("video")->where);
    }
    for (const auto& [name, entry] : spec.sections.entries()) {
      if (entry.present && !entry.used) {
        throw InputError(entry.where, name,
                         "algorithm '" + spec.algorithm.type +
                             "' with these settings does not use this section; remove it");
      }
    }
  } catch (const InputError&) {
    throw;
  } catch (const std::exception& e) {
    // Building failed for a reason that is not the input's (memory, most likely): there is no
    // folder yet, so claim one to say why in its summary.
    const std::string message = "while building the run: " + failure_message(e);
    if (resume) throw std::runtime_error(message);
    const FolderClaim claim(create_run_dir(spec, options));
    outcome.run_dir = claim.dir();
    write_resolved_config(outcome.run_dir, spec, spec.resolved_yaml());
    summary.set("run_dir", outcome.run_dir.string());
    summary.set("status", "failed");
    summary.set("error", message);
    summary.set("wall_time_s", wall_time());
    write_summary(outcome.run_dir, summary, message);
    throw std::runtime_error(message);
  }
  warnings.echo(std::cerr);

  std::optional<CheckpointFile> checkpoint;
  const FolderClaim claim(resume ? claim_for_resume(*resume) : create_run_dir(spec, options));
  outcome.run_dir = claim.dir();
  const std::string resolved = spec.resolved_yaml();
  if (resume) {
    // An algorithm that writes no checkpoints (a baseline, which learns nothing) starts again.
    std::vector<std::string> passed_over;
    if (algorithm->resumable()) checkpoint = newest_checkpoint(*resume, passed_over);
    if (checkpoint) check_resumed_config(*resume, checkpoint->config, resolved);
    if (!checkpoint && !passed_over.empty()) {
      std::string joined;
      for (const auto& p : passed_over) joined += (joined.empty() ? "" : "; ") + p;
      summary.set("checkpoints_passed_over", joined);
      if (options.console) {
        *options.console << "marl-run: no usable checkpoint (" << printable(joined) << ")"
                         << std::endl;
      }
    }
    std::error_code ec;
    for (const auto& entry : fs::directory_iterator(*resume, ec)) {
      const std::string name = entry.path().filename().string();
      // Without a checkpoint (killed before the first one) the run starts again in place, the
      // same run from the start; with one, only what an interrupted write left goes.
      const bool keep =
          checkpoint ? !name.ends_with(".tmp")
                     : name == "config.resolved.yaml" || name == "inputs" || name == kLockName;
      if (!keep) fs::remove_all(entry.path(), ec);
    }
    if (!checkpoint && options.console) {
      *options.console << "marl-run: no checkpoint"
                       << (algorithm->resumable() ? "" : " (this algorithm writes none)")
                       << "; running it again from the start" << std::endl;
    }
  }
  summary.set("run_dir", outcome.run_dir.string());
  if (checkpoint) {
    summary.set("resumed_at", static_cast<std::int64_t>(checkpoint->restored.units));
    if (options.console) {
      *options.console << "marl-run: resuming from " << checkpoint->restored.file << " at "
                       << checkpoint->restored.units << std::endl;
    }
  }
  if (options.console) {
    *options.console << "marl-run: " << spec.algorithm.type << " on " << spec.environment.type
                     << ", experiment '" << spec.name << "', seed " << spec.seed << std::endl;
  }
  const RngStreams rngs(spec.seed);
  ProgressSettings progress = options.progress;
  if (progress.label.empty()) progress.label = spec.algorithm.type;
  std::optional<RunContext> ctx;
  JsonObject files;  // the manifest of the finished run
  try {
    if (!resume) write_resolved_config(outcome.run_dir, spec, resolved);
    ctx.emplace(*env, rngs, spec.evaluation, outcome.run_dir, options.console, progress);
    ctx->set_config(resolved);
    ctx->set_checkpoints({spec.checkpoint_every, spec.checkpoint_seconds});
    ctx->set_threads(resolve_threads(spec.threads));
    if (algorithm->counts_environment_steps()) ctx->set_training_log_every(spec.train_log_every);
    if (checkpoint) {
      ctx->set_restored(std::move(checkpoint->restored), checkpoint->curve, checkpoint->training);
    }
    // Evaluations get an instance of their own, built the same way.
    ctx->set_environment_factory([&spec] { return build_environment(spec); });
    algorithm->run(*ctx);
    if (spec.evaluation.video) {
      const VideoRequest request{outcome.run_dir / "evaluation.avi",
                                 outcome.run_dir / "evaluation.png", spec.evaluation.frame_size,
                                 spec.evaluation.video_episodes};
      EnvironmentHooks::global().video_recorder()(*env, request, [&](Environment& recording) {
        algorithm->evaluate_saved(outcome.run_dir, recording, rngs, request.episodes);
      });
    }
    if (spec.evaluation.trajectory) {
      record_trajectory(spec, *env, *algorithm, outcome.run_dir,
                        outcome.run_dir / "evaluation.trajectory.jsonl",
                        spec.evaluation.trajectory_episodes, spec.evaluation.trajectory_episodes);
    }
    // Only now does the folder look finished: the final curve, then the summary. The files'
    // checksums (a video's take a while) come first, so that the curves' renames and the
    // summary are all a kill can fall between.
    ctx->remove_checkpoints();
    files = file_manifest(outcome.run_dir);
    ctx->finish();
  } catch (const Divergence& d) {
    // A diverged run is a result: its curve up to the divergence is kept under its real name.
    if (ctx) ctx->finish();
    summary.set("status", "diverged");
    summary.set("error", d.what());
    summary.set("diverged_at", static_cast<std::int64_t>(d.step()));
    summary.set("diverged_unit", d.unit());
    summary.set("diverged_quantity", d.quantity());
    summary.set("wall_time_s", wall_time());
    record_memory();
    if (ctx) summary.set_object("metrics", ctx->metrics());
    write_summary(outcome.run_dir, summary, d.what());
    throw;
  } catch (const std::exception& e) {
    const std::string message = failure_message(e);
    summary.set("status", "failed");
    summary.set("error", message);
    summary.set("wall_time_s", wall_time());
    record_memory();
    if (ctx) summary.set_object("metrics", ctx->metrics());
    write_summary(outcome.run_dir, summary, message);
    if (dynamic_cast<const InputError*>(&e) == nullptr && message != e.what()) {
      throw std::runtime_error(message);
    }
    throw;
  }
  summary.set("status", "completed");
  summary.set("wall_time_s", wall_time());
  record_memory();
  if (ctx->wall_times_lost() > 0) {
    summary.set("wall_times_lost_rows", static_cast<std::int64_t>(ctx->wall_times_lost()));
  }
  if (ctx->training_wall_times_lost() > 0) {
    summary.set("train_wall_times_lost_rows",
                static_cast<std::int64_t>(ctx->training_wall_times_lost()));
  }
  summary.set_object("metrics", ctx->metrics());
  summary.set_object("files", files);
  write_summary(outcome.run_dir, summary, "");
  return outcome;
}

namespace {

// A run is finished only when its summary.json says "completed"; and every file it lists must
// still be the regular file the run wrote (a FIFO would block eval, a link to /dev/zero would
// read until memory ran out, an edited values.csv would be evaluated as if it were the run's).
void check_finished_run(const fs::path& run_dir) {
  const fs::path summary_path = run_dir / "summary.json";
  const std::string shown = printable(summary_path.string());
  std::error_code ec;
  if (!fs::is_regular_file(summary_path, ec)) {
    throw InputError({printable(run_dir.string()), 0, 0}, "",
                     "the run has no summary.json, so it did not finish (was it killed?)");
  }
  YAML::Node summary;
  try {
    summary = YAML::LoadFile(summary_path.string());
  } catch (const YAML::Exception& e) {
    throw InputError({shown, 0, 0}, "", "unreadable: " + e.msg);
  }
  const YAML::Node status = summary.IsMap() ? summary["status"] : YAML::Node();
  if (!status.IsScalar()) throw InputError({shown, 0, 0}, "status", "missing");
  if (status.Scalar() != "completed") {
    throw InputError({shown, 0, 0}, "status",
                     "the run did not complete (" + printable(status.Scalar()) +
                         "); there is no final model to evaluate");
  }
  const YAML::Node files = summary["files"];
  if (!files.IsMap()) {
    throw InputError({shown, 0, 0}, "files",
                     "missing: the run lists no files to check (written by an older marl-run?)");
  }
  for (const auto& kv : files) {
    const std::string name = kv.first.as<std::string>();
    const fs::path file = run_dir / name;
    const std::string where = printable(file.string());
    const std::string base = name.starts_with("inputs/") ? name.substr(7) : name;
    if (base.empty() || base.find('/') != std::string::npos || base == ".." || base == "." ||
        !kv.second.IsScalar()) {
      throw InputError({shown, 0, 0}, "files", "'" + printable(name) + "' is not a file name");
    }
    if (!fs::exists(file, ec)) {
      throw InputError({where, 0, 0}, "", "the run wrote this file, and it is gone");
    }
    if (!fs::is_regular_file(file, ec)) {
      throw InputError({where, 0, 0}, "", "is not a regular file; refusing to read it");
    }
    // The size first: a file of another size has changed, and is not read through to say so.
    const std::string& written = kv.second.Scalar();
    const std::string size = std::to_string(fs::file_size(file, ec));
    std::string fingerprint = size + ":(not read)";
    if (written.starts_with(size + ":")) {
      try {
        fingerprint = file_fingerprint(file);
      } catch (const std::exception& e) {
        throw InputError({where, 0, 0}, "", e.what());
      }
    }
    if (fingerprint != written) {
      throw InputError({where, 0, 0}, "",
                       "changed since the run wrote it (size and checksum " + fingerprint +
                           ", the run wrote " + printable(kv.second.Scalar()) +
                           "); refusing to evaluate it");
    }
  }
}

}  // namespace

ExperimentSpec check_saved_run(const fs::path& run_dir) {
  const fs::path config = run_dir / "config.resolved.yaml";
  std::error_code ec;
  if (!fs::is_regular_file(config, ec)) {
    throw InputError({printable(run_dir.string()), 0, 0}, "",
                     "not a run folder (it has no config.resolved.yaml)");
  }
  check_finished_run(run_dir);
  return resolve_experiment(ConfigDocument::from_file(config), run_dir.filename().string());
}

ReturnStats evaluate_saved_run(const fs::path& run_dir, std::optional<int> episodes, bool video,
                               bool trajectory) {
  const ExperimentSpec spec = check_saved_run(run_dir);
  const MemoryBudget budget = memory_budget(spec);
  const ScopedMemoryBudget scoped_budget(budget);
  const auto& algo_entry = *AlgorithmRegistry::global().find(spec.algorithm.type);
  spec.sections.reset_use();
  std::unique_ptr<Environment> env = build_environment(spec);
  std::unique_ptr<Algorithm> algorithm = algo_entry.build(
      spec.algorithm.params, AlgorithmContext{*env, spec.sections, resolve_threads(spec.threads)});
  const int n = episodes.value_or(spec.evaluation.episodes);
  // --episodes N records N episodes of trajectory; without it, the config's trajectory_episodes
  // of the evaluation's. A video keeps the config's video_episodes (a long evaluation for its
  // statistics should not make a video of every episode).
  const int trajectory_episodes = episodes ? n : std::min(n, spec.evaluation.trajectory_episodes);
  const SourceLocation config_where{(run_dir / "config.resolved.yaml").string(), 0, 0};
  if (trajectory) check_trajectory(spec, *env, *algorithm, config_where);
  if (video) check_video(spec, *env, *algorithm, config_where);
  // One evaluation gives the statistics; the recorders keep its first episodes.
  const auto evaluate = [&](Environment& e) {
    return algorithm->evaluate_saved(run_dir, e, RngStreams(spec.seed), n);
  };
  ReturnStats stats;
  if (trajectory) {
    stats = record_trajectory(spec, *env, *algorithm, run_dir, run_dir / "eval.trajectory.jsonl",
                              trajectory_episodes, n);
  }
  if (video) {
    const VideoRequest request{run_dir / "eval.avi", run_dir / "eval.png",
                               spec.evaluation.frame_size,
                               std::min(n, spec.evaluation.video_episodes)};
    EnvironmentHooks::global().video_recorder()(
        *env, request, [&](Environment& recording) { stats = evaluate(recording); });
  }
  if (!trajectory && !video) stats = evaluate(*env);
  // eval.json beside the run: what was evaluated and the statistics, with the names summary.json
  // gives the run's last evaluation (without their eval_ prefix).
  JsonObject out;
  out.set("seed", static_cast<std::int64_t>(spec.seed));
  for (auto& [key, value] : evaluation_fields(stats)) out.set(key, value);
  out.set("steps_mean", stats.steps_mean);
  write_file_atomically(run_dir / "eval.json", out.dump() + "\n");
  return stats;
}

SavedRunPolicy load_saved_policy(const fs::path& run_dir) {
  SavedRunPolicy out{check_saved_run(run_dir), nullptr, nullptr, nullptr, {}};
  const ExperimentSpec& spec = out.spec;
  const MemoryBudget budget = memory_budget(spec);
  const ScopedMemoryBudget scoped_budget(budget);
  const auto& algo_entry = *AlgorithmRegistry::global().find(spec.algorithm.type);
  spec.sections.reset_use();
  out.env = build_environment(spec);
  out.algorithm =
      algo_entry.build(spec.algorithm.params,
                       AlgorithmContext{*out.env, spec.sections, resolve_threads(spec.threads)});
  out.policy = out.algorithm->load_policy(run_dir, RngStreams(spec.seed));
  if (out.policy.reads_state_index) {
    throw InputError({(run_dir / "config.resolved.yaml").string(), 0, 0}, "algorithm.input",
                     "this run's " + spec.algorithm.type +
                         " acts on the index of the environment's state (one_hot), which no "
                         "agent observes; a policy loaded to act on observations needs input: "
                         "state or observations");
  }
  out.observed = std::make_unique<ObservedEnvironment>(*out.env);
  return out;
}

namespace {
// `note(entry)`, where not empty, is a line under the entry's summary.
template <class RegistryT, class Note>
void print_registry(std::ostream& out, const std::string& section, const RegistryT& registry,
                    Note note) {
  out << section << " (choose with " << section << ".type):\n";
  for (const auto& e : registry.entries()) {
    out << "  " << e.name << ": " << e.summary << "\n";
    if (const std::string line = note(e); !line.empty()) out << "    " << line << "\n";
    print_schema(out, e.schema, "    ");
  }
}

// What an environment offers that some algorithms need: "has a tabular model (while ...), ...".
std::string traits_line(const EnvironmentRegistry::Entry& e) {
  std::string line;
  for (const Trait& t : e.traits) {
    line += (line.empty() ? "has " : ", ") + t.name +
            (t.condition.empty() ? "" : " (" + t.condition + ")");
  }
  return line;
}

// Where an algorithm runs, by runs_on: "runs on every environment", or the ones it runs on
// with their conditions and what it needs.
std::string runs_on_line(const AlgorithmRegistry::Entry& a) {
  std::string where;
  bool all = true;
  for (const auto& env : EnvironmentRegistry::global().entries()) {
    const std::optional<std::string> condition = runs_on(a, env);
    if (!condition) {
      all = false;
      continue;
    }
    all = all && condition->empty();
    where += (where.empty() ? "" : ", ") + env.name +
             (condition->empty() ? "" : " (" + *condition + ")");
  }
  if (all) return "runs on every environment";
  std::string why;
  for (const std::string& n : a.needs) why += (why.empty() ? "" : " and ") + n;
  if (!why.empty()) why = "it needs " + why;
  for (const std::string& r : a.refuses) why += (why.empty() ? "it refuses " : ", refuses ") + r;
  return "runs on " + (where.empty() ? std::string("no registered environment") : where) + ": " +
         why;
}
}  // namespace

void print_component_list(std::ostream& out) {
  out << "experiment:\n";
  print_schema(out, experiment_fields().schema(), "    ");
  print_registry(out, "environment", EnvironmentRegistry::global(), traits_line);
  print_registry(out, "algorithm", AlgorithmRegistry::global(), runs_on_line);
  out << "evaluation:\n";
  print_schema(out, evaluation_fields().schema(), "    ");
  for (const auto& def : SectionRegistry::global().entries()) def.describe(out);
}

}  // namespace marl
