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
#include "viewer_assets.hpp"

namespace marl::app {

namespace fs = std::filesystem;

namespace {

constexpr int kTrajectoryVersion = 1;

[[noreturn]] void bad_view(const std::string& message) {
  throw InputError({"command line", 0, 0}, "", message + " (see marl-run --help)");
}

std::string read_file(const fs::path& path) {
  std::ifstream in(path, std::ios::binary);
  if (!in) throw std::runtime_error("cannot read " + path.string());
  std::ostringstream s;
  s << in.rdbuf();
  return s.str();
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

// Refuses a file that is not a trajectory of the version this viewer reads.
void check_header(const fs::path& file, const std::string& text) {
  const std::string first = text.substr(0, text.find('\n'));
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
// appears only inside the string, where \u003c means the same).
std::string script_safe_json_string(std::string_view text) {
  std::string quoted = json_quote(text), out;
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
  std::string data = "[";
  for (std::size_t k = 0; k < runs.size(); ++k) {
    if (!fs::is_directory(runs[k])) {
      throw InputError({runs[k].string(), 0, 0}, "", "not a run folder");
    }
    const fs::path file = trajectory_of(runs[k]);
    const std::string text = read_file(file);
    check_header(file, text);
    data += std::string(k ? ", " : "") +
            "{\"name\": " + script_safe_json_string(run_name(runs[k])) +
            ", \"text\": " + script_safe_json_string(text) + "}";
  }
  data += "]";
  const fs::path target =
      out ? *out : runs[0] / (runs.size() == 1 ? "viewer.html" : "compare.html");
  std::string page(viewer_html());
  replace(page, "<!--MARL-RUNS-->",
          "<script type=\"application/json\" id=\"marl-runs\">" + data + "</script>");
  replace(page, "<!--MARL-THREE-->", script(three_js()));
  replace(page, "<!--MARL-VIEWER-->", script(viewer_script()));
  const fs::path temporary = target.string() + ".partial";
  {
    std::ofstream f(temporary, std::ios::binary | std::ios::trunc);
    f << page;
    f.close();
    if (!f) throw std::runtime_error("cannot write " + temporary.string());
  }
  fs::rename(temporary, target);
  std::cout << "view: open file://" << fs::absolute(target).lexically_normal().string()
            << " in a browser (everything is in the file; nothing is fetched)" << std::endl;
  return 0;
}

}  // namespace marl::app
