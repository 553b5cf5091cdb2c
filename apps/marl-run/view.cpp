#include "view.hpp"

#include <yaml-cpp/yaml.h>

#include <filesystem>
#include <fstream>
#include <iostream>
#include <optional>
#include <sstream>
#include <stdexcept>

#include "core/error.hpp"
#include "core/experiment.hpp"
#include "core/results.hpp"
#include "core/text.hpp"
#include "viewer_assets.hpp"

namespace marl::app {

namespace fs = std::filesystem;

namespace {

constexpr int kTrajectoryVersion = 1;

[[noreturn]] void bad_view(const std::string& message) {
  throw InputError({"command line", 0, 0}, "", message + " (see marl-run --help)");
}

// The run's trajectory: the one its evaluation wrote, the one `eval --trajectory` wrote, or a
// new one recorded now.
fs::path trajectory_of(const fs::path& run_dir) {
  for (const char* name : {"evaluation.trajectory.jsonl", "eval.trajectory.jsonl"}) {
    if (fs::is_regular_file(run_dir / name)) return run_dir / name;
  }
  std::cout << "view: " << run_dir.string()
            << " has no trajectory; recording one (marl-run eval RUN_DIR --trajectory)"
            << std::endl;
  evaluate_saved_run(run_dir, std::nullopt, false, true);
  return run_dir / "eval.trajectory.jsonl";
}

// Refuses a file that is not a trajectory of the version this viewer reads, on its first line.
void check_header(const fs::path& file, const std::string& first) {
  YAML::Node header;
  try {
    header = YAML::Load(first);
  } catch (const YAML::Exception&) {
  }
  if (!header.IsMap() || !header["format"] ||
      header["format"].as<std::string>("") != "marl-run trajectory") {
    throw InputError({file.string(), 1, 1}, "", "not a marl-run trajectory");
  }
  const int version = header["version"] ? header["version"].as<int>(0) : 0;
  if (version != kTrajectoryVersion) {
    throw InputError({file.string(), 1, 1}, "version",
                     "trajectory format version " + std::to_string(version) +
                         "; this viewer reads " + std::to_string(kTrajectoryVersion));
  }
}

// `text` as a JSON string that is safe inside a <script> element: no "</" can close it ('<'
// appears only inside the string, where \u003c means the same). Without its quotes when `bare`
// (one piece of a longer string).
std::string script_safe_json_string(std::string_view text, bool bare = false) {
  std::string quoted = json_quote(text), out;
  if (bare) quoted = quoted.substr(1, quoted.size() - 2);
  out.reserve(quoted.size() + quoted.size() / 8);
  for (const char c : quoted) {
    if (c == '<') {
      out += "\\u003c";
    } else {
      out += c;
    }
  }
  return out;
}

// A script element holding `code`, which must not end the element early.
std::string script(std::string_view code) {
  if (code.find("</script") != std::string_view::npos) {
    throw std::logic_error("an inlined script contains </script");
  }
  return "<script>\n" + std::string(code) + "\n</script>";
}

void replace(std::string& page, std::string_view placeholder, const std::string& with) {
  const auto at = page.find(placeholder);
  if (at == std::string::npos) throw std::logic_error("the viewer page lost a placeholder");
  page.replace(at, placeholder.size(), with);
}

// "experiment/run-id" of a run folder.
std::string run_name(const fs::path& run_dir) {
  const fs::path absolute = fs::absolute(run_dir).lexically_normal();
  fs::path p = absolute.filename().empty() ? absolute.parent_path() : absolute;
  return (p.parent_path().filename() / p.filename()).string();
}

// The trajectory open at its start, its first line checked before anything else is read (a
// 3 GB file that is no trajectory used to be read whole first).
std::ifstream open_trajectory(const fs::path& file) {
  std::ifstream in(file, std::ios::binary);
  if (!in) throw std::runtime_error("cannot read " + file.string());
  std::string first;
  char c;
  while (first.size() < 4096 && in.get(c) && c != '\n') first += c;
  check_header(file, first);
  in.clear();
  in.seekg(0);
  return in;
}

// Writes `in` into `out` as the inside of a JSON string, a line at a time: memory stays at one
// line whatever the trajectory's size.
void stream_json_string(std::istream& in, std::ostream& out) {
  std::string line;
  while (std::getline(in, line)) {
    if (!in.eof()) line += '\n';
    out << script_safe_json_string(line, true);
  }
}

}  // namespace

int view(const std::vector<std::string>& args) {
  std::vector<fs::path> runs;
  std::optional<fs::path> out;
  for (std::size_t i = 1; i < args.size(); ++i) {
    if (args[i] == "--out") {
      if (i + 1 >= args.size()) bad_view("option --out needs a file name");
      out = args[++i];
    } else if (args[i].starts_with("--")) {
      bad_view("unexpected option '" + args[i] + "' for view");
    } else {
      runs.emplace_back(args[i]);
    }
  }
  if (runs.empty()) bad_view("view needs a run folder (or several, side by side)");
  std::error_code ec;
  if (out && fs::is_directory(*out, ec)) {
    bad_view("--out " + printable(out->string()) +
             " is a folder; give the file to write, such as " +
             printable((*out / "viewer.html").string()));
  }
  // Every run is checked, as eval checks it, and its trajectory's first line read, before the
  // page is written.
  std::vector<fs::path> files;
  for (const fs::path& run : runs) {
    if (!fs::is_directory(run, ec)) {
      throw InputError({printable(run.string()), 0, 0}, "", "not a run folder");
    }
    (void)check_saved_run(run);
    files.push_back(trajectory_of(run));
    (void)open_trajectory(files.back());
  }
  const fs::path target =
      out ? *out : runs[0] / (runs.size() == 1 ? "viewer.html" : "compare.html");
  std::string page(viewer_html());
  replace(page, "<!--MARL-THREE-->", script(three_js()));
  replace(page, "<!--MARL-VIEWER-->", script(viewer_script()));
  constexpr std::string_view kRuns = "<!--MARL-RUNS-->";
  const auto at = page.find(kRuns);
  if (at == std::string::npos) throw std::logic_error("the viewer page lost a placeholder");
  const fs::path temporary = target.string() + ".partial";
  try {
    std::ofstream f(temporary, std::ios::binary | std::ios::trunc);
    f << std::string_view(page).substr(0, at)
      << "<script type=\"application/json\" id=\"marl-runs\">[";
    for (std::size_t k = 0; k < runs.size(); ++k) {
      std::ifstream in = open_trajectory(files[k]);
      f << (k ? ", " : "") << "{\"name\": " << script_safe_json_string(run_name(runs[k]))
        << ", \"text\": \"";
      stream_json_string(in, f);
      f << "\"}";
    }
    f << "]</script>" << std::string_view(page).substr(at + kRuns.size());
    f.close();
    if (!f) throw std::runtime_error("cannot write " + temporary.string());
    fs::rename(temporary, target);
  } catch (...) {
    fs::remove(temporary, ec);
    throw;
  }
  std::cout << "view: open file://" << fs::absolute(target).lexically_normal().string()
            << " in a browser (everything is in the file; nothing is fetched)" << std::endl;
  return 0;
}

}  // namespace marl::app
