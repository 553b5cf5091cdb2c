#pragma once

#include <sys/wait.h>
#include <unistd.h>

#include <cstdlib>
#include <filesystem>
#include <fstream>
#include <functional>
#include <limits>
#include <map>
#include <memory>
#include <span>
#include <sstream>
#include <string>
#include <utility>
#include <vector>

#include "core/algorithm.hpp"
#include "envs/gridworld.hpp"
#include "envs/matrix_game.hpp"
#include "nn/network.hpp"
#include "rl/tabular.hpp"

namespace marl::testing {

inline std::filesystem::path source_dir() {
  return MARL_SOURCE_DIR;
}

// The tolerance of a sum of `terms` products of numbers below 1 in magnitude, against the same
// sum in long double: the kernels' tests (dense and convolution).
template <class T>
double sum_tolerance(long terms) {
  return 8 * static_cast<double>(terms) * std::numeric_limits<T>::epsilon();
}

inline std::string read_text(const std::filesystem::path& path) {
  std::ifstream in(path, std::ios::binary);
  std::ostringstream s;
  s << in.rdbuf();
  return s.str();
}

/// A value of one of our JSON files (summary.json, eval.json) by its path ("status",
/// "memory.planned_bytes"), as written (strings without their quotes; our writer puts one key per
/// line, two spaces per level), or "" where there is none.
inline std::string json_value(const std::filesystem::path& file, const std::string& path) {
  const std::string text = read_text(file);
  std::size_t from = 0;
  std::string indent = "\n  ", rest = path;
  for (;;) {
    const auto dot = rest.find('.');
    const std::string key = "\"" + rest.substr(0, dot) + "\": ";
    const auto at = text.find(indent + key, from);
    if (at == std::string::npos) return "";
    from = at + indent.size() + key.size();
    if (dot == std::string::npos) break;
    rest = rest.substr(dot + 1);
    indent += "  ";
  }
  std::string value = text.substr(from, text.find('\n', from) - from);
  if (value.ends_with(",")) value.pop_back();
  if (value.size() >= 2 && value.front() == '"') value = value.substr(1, value.size() - 2);
  return value;
}

/// json_value of a run's summary.json.
inline std::string summary_value(const std::filesystem::path& run_dir, const std::string& path) {
  return json_value(run_dir / "summary.json", path);
}

/// summary_value as a number; NaN where there is none.
inline double summary_number(const std::filesystem::path& run_dir, const std::string& path) {
  const std::string value = summary_value(run_dir, path);
  return value.empty() ? std::numeric_limits<double>::quiet_NaN() : std::stod(value);
}

// What marl-run printed and returned.
struct MarlRun {
  int exit_code = -1;
  std::string out, err;
};

// Runs marl-run in `cwd` with the given arguments through the shell (so they may hold
// redirections or variables; our paths have no spaces or quotes).
inline MarlRun run_marl(const std::filesystem::path& cwd, const std::string& args) {
  const std::filesystem::path out = cwd / ".stdout", err = cwd / ".stderr";
  const std::string command = "cd '" + cwd.string() + "' && '" + MARL_RUN_BINARY + "' " + args +
                              " > '" + out.string() + "' 2> '" + err.string() + "'";
  const int status = std::system(command.c_str());
  MarlRun r;
  r.exit_code = WIFEXITED(status) ? WEXITSTATUS(status) : -1;
  r.out = read_text(out);
  r.err = read_text(err);
  std::filesystem::remove(out);
  std::filesystem::remove(err);
  return r;
}

// Whether this build (and so the marl-run it tests) runs under AddressSanitizer: its
// allocator reserves more address space, and its runs are several times slower.
#if defined(__SANITIZE_ADDRESS__)
constexpr bool kSanitized = true;
#elif defined(__has_feature)
#if __has_feature(address_sanitizer)
constexpr bool kSanitized = true;
#else
constexpr bool kSanitized = false;
#endif
#else
constexpr bool kSanitized = false;
#endif

// Runs a shell command in `cwd`; its exit code.
inline int shell(const std::filesystem::path& cwd, const std::string& command) {
  const std::string line = "cd '" + cwd.string() + "' && { " + command + "; }";
  const int status = std::system(line.c_str());
  return WIFEXITED(status) ? WEXITSTATUS(status) : -1;
}

// A fresh empty folder under the system temp dir, removed when the object goes.
class TempDir {
 public:
  TempDir() {
    static int counter = 0;
    path_ = std::filesystem::temp_directory_path() /
            ("marl-test-" + std::to_string(::getpid()) + "-" + std::to_string(counter++));
    std::filesystem::remove_all(path_);
    std::filesystem::create_directories(path_);
  }
  ~TempDir() {
    std::error_code ec;
    std::filesystem::remove_all(path_, ec);
  }
  TempDir(const TempDir&) = delete;
  TempDir& operator=(const TempDir&) = delete;
  const std::filesystem::path& path() const { return path_; }

 private:
  std::filesystem::path path_;
};

// Russell and Norvig's 4x3 world (configs/maps/4x3.txt) with `def`.
inline std::shared_ptr<const envs::GridWorldModel> textbook_world(
    const envs::GridWorldDef& def = {}) {
  return std::make_shared<const envs::GridWorldModel>(
      envs::load_grid_map(source_dir() / "configs/maps/4x3.txt"), def);
}

// A curves.csv as one map from column to value per row.
inline std::vector<std::map<std::string, double>> read_curve(const std::filesystem::path& file) {
  std::istringstream in(read_text(file));
  std::string line;
  std::getline(in, line);
  std::vector<std::string> names;
  for (std::istringstream h(line); std::getline(h, line, ',');) names.push_back(line);
  std::vector<std::map<std::string, double>> rows;
  while (std::getline(in, line)) {
    std::map<std::string, double> row;
    std::istringstream cells(line);
    std::string cell;
    for (const auto& name : names) {
      std::getline(cells, cell, ',');
      row[name] = cell == "nan" ? std::nan("") : std::stod(cell);
    }
    rows.push_back(row);
  }
  return rows;
}

// The exact value at the start of a network's greedy policy, and the optimum, from the model.
inline std::pair<double, double> policy_and_optimum(
    const nn::Network<float>& network, const TabularModel& model, double gamma,
    const std::function<void(int, std::span<float>)>& obs) {
  const rl::CompiledModel m = rl::compile_model(model);
  std::vector<int> policy(static_cast<std::size_t>(m.num_states), 0);
  nn::Matrix<float> x(network.input_shape().size(), 1);
  for (int s = 0; s < m.num_states; ++s) {
    obs(s, {x.data(), static_cast<std::size_t>(x.rows())});
    Eigen::Index best = 0;
    const_cast<nn::Network<float>&>(network).forward(x).col(0).maxCoeff(&best);
    policy[static_cast<std::size_t>(s)] = static_cast<int>(best);
  }
  const auto v = rl::policy_values(m, gamma, policy);
  const auto rows = static_cast<std::size_t>(m.num_states) * m.num_actions;
  std::vector<double> q(rows, 0.0), next(rows), vs(static_cast<std::size_t>(m.num_states));
  while (rl::bellman_sweep(m, gamma, q, next, vs) > 1e-12) q.swap(next);
  rl::state_values(m, next, vs);
  double pv = 0, opt = 0;
  for (const auto& [s, p] : m.initial) {
    pv += p * v[static_cast<std::size_t>(s)];
    opt += p * vs[static_cast<std::size_t>(s)];
  }
  return {pv, opt};
}

// A number or boolean metric of summary.json (NaN when absent).
inline double metric(const RunContext& ctx, const std::string& key) {
  const std::string text = ctx.metrics().dump();
  const std::string quoted = "\"" + key + "\":";
  const auto at = text.find(quoted);
  if (at == std::string::npos) return std::nan("");
  const char* value = text.c_str() + at + quoted.size();
  while (*value == ' ') ++value;
  if (std::string_view(value).starts_with("true")) return 1;
  if (std::string_view(value).starts_with("false")) return 0;
  return std::strtod(value, nullptr);
}

// The climbing game with agent 0's action 0 forbidden: no explored, greedy or evaluated action
// is ever a masked one, although the masked action holds the game's best payoff.
class MaskedClimbing final : public Environment {
 public:
  explicit MaskedClimbing(std::shared_ptr<const envs::MatrixGameModel> model)
      : inner_(std::move(model)) {}
  static inline int violations = 0;

  int num_agents() const override { return 2; }
  int num_actions(int) const override { return 3; }
  std::vector<int> observation_shape(int a) const override { return inner_.observation_shape(a); }
  std::vector<int> state_shape() const override { return inner_.state_shape(); }
  void reset(Rng& rng) override { inner_.reset(rng); }
  int step_limit() const override { return inner_.step_limit(); }
  StepStatus step(std::span<const int> joint, std::span<double> rewards, Rng& rng) override {
    violations += joint[0] == 0;
    return inner_.step(joint, rewards, rng);
  }
  void observe(int a, std::span<float> out) const override { inner_.observe(a, out); }
  void state(std::span<float> out) const override { inner_.state(out); }
  void action_mask(int agent, std::span<std::uint8_t> mask) const override {
    std::fill(mask.begin(), mask.end(), std::uint8_t{1});
    if (agent == 0) mask[0] = 0;
  }

 private:
  envs::MatrixGameEnv inner_;
};

}  // namespace marl::testing
