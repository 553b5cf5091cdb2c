// marl-run: command line -> config -> build -> run -> exit code.
// Exit codes: 0 success, 1 the run failed, 2 bad input (config, map, command line).
#include <malloc.h>
#include <unistd.h>
#include <charconv>
#include <cstdlib>
#include <filesystem>
#include <iostream>
#include <optional>
#include <string>
#include <vector>

#include "core/config.hpp"
#include "core/cpu.hpp"
#include "core/error.hpp"
#include "core/experiment.hpp"
#include "core/floating_point.hpp"
#include "core/text.hpp"
#include "core/version.hpp"
#include "view.hpp"

namespace {

constexpr int kExitFailure = 1;
constexpr int kExitBadInput = 2;

const char* const kUsage =
    R"(usage: marl-run CONFIG.yaml [key.path=value ...] [--out DIR] [--seed N] [--quiet]
       marl-run eval RUN_DIR [--episodes N] [--video] [--trajectory]
       marl-run resume RUN_DIR [--quiet]
       marl-run view RUN_DIR [RUN_DIR ...] [--out FILE.html]
       marl-run --list | --help | --version

Runs the experiment described by CONFIG.yaml and writes its results to
results/<experiment.name>/<run-id>/ (or DIR): config.resolved.yaml, curves.csv,
summary.json and the algorithm's own files.

  eval RUN_DIR    reload the model a run saved and evaluate its greedy policy (the run's
                  seed and evaluation stream, so it repeats the run's last evaluation) over
                  evaluation.episodes or N episodes; writes RUN_DIR/eval.json (the names of
                  summary.json's eval_ metrics); --video also writes RUN_DIR/eval.avi (MJPG)
                  and eval.png; --trajectory RUN_DIR/eval.trajectory.jsonl, the flight the
                  3-D viewer shows (uav_team), of N episodes where --episodes is given, else
                  of the config's trajectory_episodes
  resume RUN_DIR  continue a killed run from its last checkpoint (every learner writes one
                  every experiment.checkpoint_seconds, default 300, or
                  experiment.checkpoint_every units; the baseline learns nothing and writes
                  none); the finished folder is the same, byte for byte, as if the run had
                  never stopped
  view RUN_DIR    write RUN_DIR/viewer.html, a 3-D replay of the run's recorded flight
                  (evaluation.trajectory: true, or recorded now) that a browser opens from
                  file:// with nothing to fetch; several runs play side by side on one
                  clock (RUN_DIR/compare.html, or --out FILE.html)
  key.path=value  override a config value before validation, e.g. algorithm.gamma=0.95
                  or environment.map=configs/maps/4x5.txt (values are YAML)
  --out DIR       write the run into DIR (which must be empty or not exist)
  --seed N        same as experiment.seed=N
  --quiet         print nothing but errors
  --progress-interval S
                  seconds between progress lines when not on a terminal (default 5)
  --list          show every registered component with its parameters and defaults
  --help          show this text
  --version       show the version and source commit

Exit codes: 0 done, 1 the run failed, 2 bad input (the message names file, line and key).
)";

struct Cli {
  std::optional<std::string> config;
  std::vector<std::string> overrides;
  std::optional<std::string> out;
  bool quiet = false;
  double progress_interval = 5.0;
};

[[noreturn]] void bad_cli(const std::string& message) {
  throw marl::InputError({"command line", 0, 0}, "", message + " (see marl-run --help)");
}

Cli parse_cli(const std::vector<std::string>& args) {
  static const std::vector<std::string> kOptions = {
      "--out", "--seed", "--quiet", "--progress-interval", "--list", "--help", "--version"};
  Cli cli;
  for (std::size_t i = 0; i < args.size(); ++i) {
    std::string arg = args[i];
    std::optional<std::string> inline_value;
    if (arg.starts_with("--")) {
      if (const auto eq = arg.find('='); eq != std::string::npos) {
        inline_value = arg.substr(eq + 1);
        arg = arg.substr(0, eq);
      }
      auto value = [&]() -> std::string {
        if (inline_value) return *inline_value;
        if (i + 1 >= args.size()) bad_cli("option " + arg + " needs a value");
        return args[++i];
      };
      if (arg == "--out") {
        cli.out = value();
        if (cli.out->empty()) bad_cli("--out needs a folder name");
      } else if (arg == "--seed") {
        const std::string text = value();
        std::uint64_t seed = 0;
        const auto [ptr, ec] = std::from_chars(text.data(), text.data() + text.size(), seed);
        if (text.empty() || ec != std::errc() || ptr != text.data() + text.size() ||
            seed > static_cast<std::uint64_t>(INT64_MAX)) {
          bad_cli("--seed expects a non-negative integer, got '" + text + "'");
        }
        cli.overrides.push_back("experiment.seed=" + text);
      } else if (arg == "--progress-interval") {
        const std::string text = value();
        char* end = nullptr;
        const double seconds = std::strtod(text.c_str(), &end);
        if (text.empty() || *end != '\0' || !(seconds >= 0) || seconds > 1e6) {
          bad_cli("--progress-interval expects seconds (a number >= 0), got '" + text + "'");
        }
        cli.progress_interval = seconds;
      } else if (arg == "--quiet" && !inline_value) {
        cli.quiet = true;
      } else {
        std::string message = "unknown option '" + args[i] + "'";
        const std::string guess = marl::closest_match(arg, kOptions);
        if (!guess.empty()) message += "; did you mean '" + guess + "'?";
        bad_cli(message);
      }
    } else if (arg.find('=') != std::string::npos) {
      cli.overrides.push_back(arg);
    } else if (!cli.config) {
      cli.config = arg;
    } else {
      bad_cli("unexpected argument '" + arg + "'; give one config file, and overrides as " +
              "key.path=value");
    }
  }
  return cli;
}

int evaluate(const std::vector<std::string>& args) {
  std::optional<std::string> run_dir;
  std::optional<int> episodes;
  bool video = false, trajectory = false;
  for (std::size_t i = 1; i < args.size(); ++i) {
    if (args[i] == "--video") {
      video = true;
    } else if (args[i] == "--trajectory") {
      trajectory = true;
    } else if (args[i] == "--episodes" || args[i].starts_with("--episodes=")) {
      std::string text;
      if (args[i] == "--episodes") {
        if (i + 1 >= args.size()) bad_cli("option --episodes needs a value");
        text = args[++i];
      } else {
        text = args[i].substr(11);
      }
      int n = 0;
      const auto [ptr, ec] = std::from_chars(text.data(), text.data() + text.size(), n);
      if (text.empty() || ec != std::errc() || ptr != text.data() + text.size() || n < 1) {
        bad_cli("--episodes expects a positive integer, got '" + text + "'");
      }
      episodes = n;
    } else if (!run_dir && !args[i].starts_with("--")) {
      run_dir = args[i];
    } else {
      bad_cli("unexpected argument '" + args[i] + "' for eval");
    }
  }
  if (!run_dir) bad_cli("eval needs a run folder");
  const marl::ReturnStats stats = marl::evaluate_saved_run(*run_dir, episodes, video, trajectory);
  std::cout << "eval: greedy return " << marl::format_real(stats.return_mean) << " +- "
            << marl::format_real(stats.return_std) << " (std) over " << stats.episodes
            << " episodes, " << marl::format_real(stats.steps_mean) << " steps on average"
            << std::endl;
  if (video) {
    std::cout << "eval: video " << (std::filesystem::path(*run_dir) / "eval.avi").string()
              << ", last frame " << (std::filesystem::path(*run_dir) / "eval.png").string()
              << std::endl;
  }
  if (trajectory) {
    std::cout << "eval: trajectory "
              << (std::filesystem::path(*run_dir) / "eval.trajectory.jsonl").string() << std::endl;
  }
  return 0;
}

// Where a run prints: nothing when quiet, else progress redrawn on a terminal or plain lines.
marl::RunOptions console_options(bool quiet, double progress_interval) {
  marl::RunOptions options;
  options.console = quiet ? nullptr : &std::cout;
  options.progress.mode = quiet                     ? marl::ProgressSettings::Mode::Off
                          : ::isatty(STDOUT_FILENO) ? marl::ProgressSettings::Mode::Terminal
                                                    : marl::ProgressSettings::Mode::Plain;
  options.progress.interval_s = progress_interval;
  return options;
}

int resume(const std::vector<std::string>& args) {
  std::optional<std::string> run_dir;
  bool quiet = false;
  for (std::size_t i = 1; i < args.size(); ++i) {
    if (args[i] == "--quiet") {
      quiet = true;
    } else if (!run_dir && !args[i].starts_with("--")) {
      run_dir = args[i];
    } else {
      bad_cli("unexpected argument '" + args[i] + "' for resume");
    }
  }
  if (!run_dir) bad_cli("resume needs a run folder");
  const marl::RunOptions options = console_options(quiet, 5.0);
  const marl::RunOutcome outcome = marl::resume_run(*run_dir, options);
  if (!quiet) std::cout << "marl-run: results in " << outcome.run_dir.string() << "/" << std::endl;
  return 0;
}

int run(const std::vector<std::string>& args) {
  if (!args.empty() && args[0] == "eval") return evaluate(args);
  if (!args.empty() && args[0] == "resume") return resume(args);
  if (!args.empty() && args[0] == "view") return marl::app::view(args);
  for (const auto& a : args) {
    if (a == "--help" || a == "-h") {
      std::cout << kUsage;
      return 0;
    }
    if (a == "--version") {
      std::cout << "marl-run " << marl::version() << " (" << marl::source_commit()
                << "), built for " << marl::build_cpu_description() << "\n";
      return 0;
    }
    if (a == "--list") {
      marl::print_component_list(std::cout);
      return 0;
    }
  }
  const Cli cli = parse_cli(args);
  if (!cli.config) bad_cli("no config file given");

  marl::ConfigDocument doc = marl::ConfigDocument::from_file(*cli.config);
  // --seed lands after the key=value overrides, so it wins over experiment.seed=... as well.
  for (const auto& o : cli.overrides) doc.apply_override(o);
  const marl::ExperimentSpec spec =
      marl::resolve_experiment(doc, std::filesystem::path(*cli.config).stem().string());

  marl::RunOptions options = console_options(cli.quiet, cli.progress_interval);
  if (cli.out) options.out_dir = *cli.out;
  const marl::RunOutcome outcome = marl::run_experiment(spec, options);
  if (!cli.quiet) {
    std::cout << "marl-run: results in " << outcome.run_dir.string() << "/" << std::endl;
  }
  return 0;
}

// Eigen's general product takes its packing buffers from malloc on every product. Past 128 KB
// (a 256 x 256 layer's minibatch in the portable build) glibc maps and unmaps them each time, and
// the page faults made a DQN step at width 256 1.6 times slower there. Fixed thresholds keep such
// buffers in the heap (up to 4 MB, a layer of about 1,000 units); larger arrays (the value tables)
// are still mapped and given back whole, so the peak memory stays what it was.
void keep_product_buffers_in_the_heap() {
#ifdef __GLIBC__
  mallopt(M_MMAP_THRESHOLD, 4 << 20);
  mallopt(M_TRIM_THRESHOLD, 8 << 20);
#endif
}

}  // namespace

int main(int argc, char** argv) {
  marl::flush_denormals_to_zero();
  keep_product_buffers_in_the_heap();
  const std::vector<std::string> args(argv + 1, argv + argc);
  try {
    return run(args);
  } catch (const marl::InputError& e) {
    std::cerr << e.what() << std::endl;
    return kExitBadInput;
  } catch (const marl::Divergence& e) {
    std::cerr << "marl-run: the run " << e.what()
              << "; it stopped there (status \"diverged\" in summary.json, the curve up to "
                 "there kept)"
              << std::endl;
    return kExitFailure;
  } catch (const std::exception& e) {
    std::cerr << "marl-run: error: " << e.what() << std::endl;
    return kExitFailure;
  }
}
