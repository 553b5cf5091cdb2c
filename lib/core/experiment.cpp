#include "core/experiment.hpp"

#include "core/decorators.hpp"

#include <chrono>
#include <ctime>
#include <iomanip>
#include <ostream>
#include <sstream>
#include <system_error>

#include "core/environment.hpp"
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
    return f;
  }();
  return fields;
}

const Fields<EvaluationSettings>& evaluation_fields() {
  static const Fields<EvaluationSettings> fields = [] {
    Fields<EvaluationSettings> f;
    f.add("episodes", &EvaluationSettings::episodes, "greedy-policy episodes per evaluation")
        .in_range(1, 1e9);
    f.add("every", &EvaluationSettings::every, "evaluate every this many iterations")
        .in_range(1, 1e9);
    f.add("video", &EvaluationSettings::video,
          "after the run, replay the saved policy and write evaluation.avi (MJPG) and "
          "evaluation.png");
    f.add("video_episodes", &EvaluationSettings::video_episodes, "episodes in the video")
        .in_range(1, 1000);
    f.add("frame_size", &EvaluationSettings::frame_size, "video frame width and height, pixels")
        .in_range(64, 4096);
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
    std::string message = "unknown " + section + " '" + type + "'";
    const std::string guess = closest_match(type, registry.names());
    message += guess.empty() ? "; expected one of " + join_alternatives(registry.names())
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

fs::path create_run_dir(const ExperimentSpec& spec, const RunOptions& options) {
  std::error_code ec;
  if (options.out_dir) {
    const fs::path dir = *options.out_dir;
    if (fs::exists(dir, ec)) {
      if (!fs::is_directory(dir, ec)) {
        throw InputError({"command line", 0, 0}, "--out",
                         "'" + dir.string() + "' exists and is not a folder");
      }
      if (!fs::is_empty(dir, ec)) {
        throw InputError(
            {"command line", 0, 0}, "--out",
            "'" + dir.string() + "' is not empty; refusing to mix or overwrite results");
      }
      return dir;
    }
    fs::create_directories(dir, ec);
    if (ec) throw std::runtime_error("cannot create " + dir.string() + ": " + ec.message());
    return dir;
  }
  const fs::path parent = options.results_root / spec.name;
  fs::create_directories(parent, ec);
  if (ec) throw std::runtime_error("cannot create " + parent.string() + ": " + ec.message());
  const std::string base = utc_timestamp() + "-seed" + std::to_string(spec.seed);
  for (int attempt = 1;; ++attempt) {
    const fs::path dir = parent / (attempt == 1 ? base : base + "-" + std::to_string(attempt));
    if (fs::create_directory(dir, ec)) return dir;
    if (ec) throw std::runtime_error("cannot create " + dir.string() + ": " + ec.message());
  }
}

}  // namespace

ExperimentSpec resolve_experiment(const ConfigDocument& doc, const std::string& default_name) {
  const std::vector<std::string> known_sections = section_names();
  for (const auto& [key, value] : doc.mapping_entries(doc.root(), "")) {
    bool known = false;
    for (const auto& s : known_sections) known = known || s == key;
    if (!known) {
      std::string message = "unknown section '" + key + "'";
      const std::string guess = closest_match(key, known_sections);
      message += guess.empty() ? "; sections are " + join_alternatives(known_sections)
                               : "; did you mean '" + guess + "'?";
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
    spec.experiment_params.fail(
        "name", "'" + spec.name + "' cannot name a folder; use letters, digits, '-', '_' or '.'");
  }
  spec.experiment_params.set("name", spec.name, spec.experiment_params.find("name")->where);
  spec.seed = experiment.seed;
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

std::string ExperimentSpec::resolved_yaml() const {
  YAML::Emitter out;
  out << YAML::BeginMap;
  out << YAML::Key << "experiment" << YAML::Value << YAML::BeginMap;
  emit_field_values(out, experiment_fields().write(experiment_fields().read(experiment_params)));
  out << YAML::EndMap;
  const auto emit_component = [&](const ComponentChoice& component, const auto& registry) {
    out << YAML::Key << component.params.section() << YAML::Value << YAML::BeginMap;
    out << YAML::Key << "type" << YAML::Value << component.type;
    emit_field_values(out, registry.find(component.type)->resolve(component.params));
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

namespace {

// The environment with the decorators its sections ask for (marking those sections used).
std::unique_ptr<Environment> build_environment(const ExperimentSpec& spec) {
  const auto& env_entry = *EnvironmentRegistry::global().find(spec.environment.type);
  return EnvironmentHooks::global().decorate(env_entry.build(spec.environment.params),
                                             spec.sections);
}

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
  if (!algorithm.can_evaluate_saved()) {
    throw InputError(
        where, "evaluation.video",
        "algorithm '" + spec.algorithm.type + "' saves no policy to replay into a video");
  }
}

}  // namespace

RunOutcome run_experiment(const ExperimentSpec& spec, const RunOptions& options) {
  const auto& algo_entry = *AlgorithmRegistry::global().find(spec.algorithm.type);
  spec.sections.reset_use();
  std::unique_ptr<Environment> env = build_environment(spec);
  std::unique_ptr<Algorithm> algorithm =
      algo_entry.build(spec.algorithm.params, AlgorithmContext{*env, spec.sections});
  check_decorator_sections(spec, *algorithm);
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

  RunOutcome outcome;
  outcome.run_dir = create_run_dir(spec, options);
  if (options.console) {
    *options.console << "marl-run: " << spec.algorithm.type << " on " << spec.environment.type
                     << ", experiment '" << spec.name << "', seed " << spec.seed << std::endl;
  }
  write_file_atomically(outcome.run_dir / "config.resolved.yaml", spec.resolved_yaml());

  JsonObject& summary = outcome.summary;
  summary.set("experiment", spec.name);
  summary.set("run_dir", outcome.run_dir.string());
  summary.set("seed", static_cast<std::int64_t>(spec.seed));
  summary.set("environment", spec.environment.type);
  summary.set("algorithm", spec.algorithm.type);
  summary.set("version", std::string(version()));
  summary.set("commit", std::string(source_commit()));

  const RngStreams rngs(spec.seed);
  ProgressSettings progress = options.progress;
  if (progress.label.empty()) progress.label = spec.algorithm.type;
  RunContext ctx(*env, rngs, spec.evaluation, outcome.run_dir, options.console, progress);
  // Evaluations get an instance of their own, built the same way.
  ctx.set_environment_factory([&spec] { return build_environment(spec); });
  const auto start = std::chrono::steady_clock::now();
  auto wall_time = [&] {
    return std::chrono::duration<double>(std::chrono::steady_clock::now() - start).count();
  };
  try {
    algorithm->run(ctx);
    ctx.finish();
    if (spec.evaluation.video) {
      const VideoRequest request{outcome.run_dir / "evaluation.avi",
                                 outcome.run_dir / "evaluation.png", spec.evaluation.frame_size,
                                 spec.evaluation.video_episodes};
      EnvironmentHooks::global().video_recorder()(*env, request, [&](Environment& recording) {
        algorithm->evaluate_saved(outcome.run_dir, recording, rngs, request.episodes);
      });
    }
  } catch (const std::exception& e) {
    summary.set("status", "failed");
    summary.set("error", e.what());
    summary.set("wall_time_s", wall_time());
    summary.set_object("metrics", ctx.metrics());
    write_file_atomically(outcome.run_dir / "summary.json", summary.dump() + "\n");
    throw;
  }
  summary.set("status", "completed");
  summary.set("wall_time_s", wall_time());
  summary.set_object("metrics", ctx.metrics());
  write_file_atomically(outcome.run_dir / "summary.json", summary.dump() + "\n");
  return outcome;
}

ReturnStats evaluate_saved_run(const fs::path& run_dir, std::optional<int> episodes, bool video) {
  const fs::path config = run_dir / "config.resolved.yaml";
  std::error_code ec;
  if (!fs::is_regular_file(config, ec)) {
    throw InputError({run_dir.string(), 0, 0}, "",
                     "not a run folder (it has no config.resolved.yaml)");
  }
  const ConfigDocument doc = ConfigDocument::from_file(config);
  const ExperimentSpec spec = resolve_experiment(doc, run_dir.filename().string());
  const auto& algo_entry = *AlgorithmRegistry::global().find(spec.algorithm.type);
  spec.sections.reset_use();
  std::unique_ptr<Environment> env = build_environment(spec);
  std::unique_ptr<Algorithm> algorithm =
      algo_entry.build(spec.algorithm.params, AlgorithmContext{*env, spec.sections});
  const int n = episodes.value_or(spec.evaluation.episodes);
  if (!video) return algorithm->evaluate_saved(run_dir, *env, RngStreams(spec.seed), n);
  check_video(spec, *env, *algorithm, {(run_dir / "config.resolved.yaml").string(), 0, 0});
  // One evaluation gives the statistics; the recorder draws its first video_episodes episodes.
  ReturnStats stats;
  const VideoRequest request{run_dir / "eval.avi", run_dir / "eval.png", spec.evaluation.frame_size,
                             std::min(n, spec.evaluation.video_episodes)};
  EnvironmentHooks::global().video_recorder()(*env, request, [&](Environment& recording) {
    stats = algorithm->evaluate_saved(run_dir, recording, RngStreams(spec.seed), n);
  });
  return stats;
}

namespace {
template <class RegistryT>
void print_registry(std::ostream& out, const std::string& section, const RegistryT& registry) {
  out << section << " (choose with " << section << ".type):\n";
  for (const auto& e : registry.entries()) {
    out << "  " << e.name << ": " << e.summary << "\n";
    print_schema(out, e.schema, "    ");
  }
}
}  // namespace

void print_component_list(std::ostream& out) {
  out << "experiment:\n";
  print_schema(out, experiment_fields().schema(), "    ");
  print_registry(out, "environment", EnvironmentRegistry::global());
  print_registry(out, "algorithm", AlgorithmRegistry::global());
  out << "evaluation:\n";
  print_schema(out, evaluation_fields().schema(), "    ");
  for (const auto& def : SectionRegistry::global().entries()) def.describe(out);
}

}  // namespace marl
