#pragma once

#include <unistd.h>

#include <filesystem>
#include <fstream>
#include <functional>
#include <map>
#include <memory>
#include <span>
#include <sstream>
#include <string>
#include <utility>
#include <vector>

#include "envs/gridworld.hpp"
#include "nn/network.hpp"
#include "rl/tabular.hpp"

namespace marl::testing {

inline std::filesystem::path source_dir() {
  return MARL_SOURCE_DIR;
}

inline std::string read_text(const std::filesystem::path& path) {
  std::ifstream in(path, std::ios::binary);
  std::ostringstream s;
  s << in.rdbuf();
  return s.str();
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

}  // namespace marl::testing
