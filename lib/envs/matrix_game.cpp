#include "envs/matrix_game.hpp"

#include <algorithm>
#include <charconv>
#include <cmath>
#include <cstdio>
#include <stdexcept>
#include <tuple>

#include "core/config.hpp"
#include "core/registry.hpp"

namespace marl::envs {

namespace {

// Reads one game file, keeping the document for error locations.
class GameReader {
 public:
  explicit GameReader(const std::filesystem::path& path) : doc_(ConfigDocument::from_file(path)) {}

  MatrixGame read() {
    MatrixGame game;
    YAML::Node stages;
    bool has_stages = false;
    int agents = 0;
    for (const auto& [key, node] : doc_.mapping_entries(doc_.root(), "")) {
      if (key == "agents") {
        agents = static_cast<int>(integer(node, key, 1, 16));
      } else if (key == "stages") {
        stages.reset(node);
        has_stages = true;
      } else if (key == "name" || key == "source") {
        if (!node.IsScalar()) fail(node, key, "expected text");
        if (key == "name") game.name = node.Scalar();
      } else {
        fail(node, key, "unknown key; a game file has agents, stages, name and source");
      }
    }
    if (agents == 0) fail(doc_.root(), "agents", "the game file needs agents: (the team size)");
    if (!has_stages || !stages.IsSequence() || stages.size() == 0) {
      fail(has_stages ? stages : doc_.root(), "stages",
           "the game file needs stages: a list of at least one {payoff: ...}");
    }
    agents_ = agents;
    for (std::size_t s = 0; s < stages.size(); ++s) {
      const std::string path = "stages[" + std::to_string(s) + "]";
      // A default YAML::Node is a defined null, so presence is tracked apart.
      YAML::Node payoff, next;
      bool has_payoff = false, has_next = false;
      for (const auto& [key, node] : doc_.mapping_entries(stages[s], path)) {
        if (key == "payoff") {
          payoff.reset(node);
          has_payoff = true;
        } else if (key == "next") {
          next.reset(node);
          has_next = true;
        } else {
          fail(node, path + "." + key, "unknown key; a stage has payoff and next");
        }
      }
      if (!has_payoff) fail(stages[s], path, "a stage needs a payoff");
      if (s == 0) shape_of(payoff, path + ".payoff");
      MatrixGameStage stage;
      const double joint = space().size();
      stage.rewards.assign(static_cast<std::size_t>(joint) * static_cast<std::size_t>(agents), 0);
      stage.next.assign(static_cast<std::size_t>(joint), -1);
      std::vector<int> index;
      read_payoff(payoff, path + ".payoff", index, stage);
      if (has_next) {
        if (next.IsScalar()) {
          const int n = static_cast<int>(integer(next, path + ".next", -1, 1e6));
          std::fill(stage.next.begin(), stage.next.end(), n);
          next_at_.emplace_back(next, path + ".next");
        } else {
          index.clear();
          read_next(next, path + ".next", index, stage);
        }
      }
      game.stages.push_back(std::move(stage));
    }
    for (std::size_t s = 0; s < game.stages.size(); ++s) {
      for (int n : game.stages[s].next) {
        if (n >= static_cast<int>(game.stages.size())) {
          const auto& [node, path] = next_of_stage(s);
          fail(node, path,
               "stage " + std::to_string(n) + " does not exist (the file has " +
                   std::to_string(game.stages.size()) + " stages, numbered from 0)");
        }
      }
    }
    if (const std::vector<int> cycle = stage_cycle(game); !cycle.empty()) {
      // Name the entry that closes the cycle: the last stage's next back to the first.
      const std::size_t last = static_cast<std::size_t>(cycle.back());
      const int first = cycle.front();
      auto [node, path] = next_of_stage(last);
      const std::string prefix = "stages[" + std::to_string(last) + "].next";
      for (const auto& [entry_node, entry_path] : next_at_) {
        if (entry_path.starts_with(prefix) && entry_node.IsScalar() &&
            entry_node.Scalar() == std::to_string(first)) {
          std::tie(node, path) = std::pair{entry_node, entry_path};
          break;
        }
      }
      std::string loop;
      for (int s : cycle) loop += std::to_string(s) + " -> ";
      fail(node, path,
           "the stages " + loop + std::to_string(first) +
               " form a cycle, so a play could never end; every stage must lead on to a later "
               "one or to -1 (a matrix game is finite)");
    }
    game.actions = actions_;
    return game;
  }

 private:
  JointActionSpace space() const { return JointActionSpace(actions_); }

  [[noreturn]] void fail(const YAML::Node& node, const std::string& path,
                         const std::string& message) const {
    throw InputError(doc_.location(node, path), path, message);
  }

  double number(const YAML::Node& node, const std::string& path) const {
    if (!node.IsScalar()) fail(node, path, "expected a number");
    const std::string& text = node.Scalar();
    double v = 0;
    const auto [ptr, ec] = std::from_chars(text.data(), text.data() + text.size(), v);
    if (ec != std::errc() || ptr != text.data() + text.size() || !std::isfinite(v)) {
      fail(node, path, "expected a finite number, found '" + text + "'");
    }
    return v;
  }

  long long integer(const YAML::Node& node, const std::string& path, double lo, double hi) const {
    const double v = number(node, path);
    if (v != std::floor(v) || v < lo || v > hi) {
      fail(node, path,
           "expected an integer in [" + std::to_string(static_cast<long long>(lo)) + ", " +
               std::to_string(static_cast<long long>(hi)) + "]");
    }
    return static_cast<long long>(v);
  }

  // The action counts from the first stage's payoff: the list lengths along its first branch.
  void shape_of(const YAML::Node& payoff, const std::string& path) {
    YAML::Node node = payoff;
    for (int depth = 0; depth < agents_; ++depth) {
      if (!node.IsSequence() || node.size() == 0) {
        fail(node, path,
             "the payoff must be nested " + std::to_string(agents_) +
                 " lists deep (one level per agent), each non-empty");
      }
      actions_.push_back(static_cast<int>(node.size()));
      node.reset(node[0]);  // rebinds (operator= would overwrite the document)
    }
    per_agent_ = node.IsSequence();
    if (space().size() > 1e6) fail(payoff, path, "more than a million joint actions");
  }

  // The joint index of the actions in `index` (agent 0 first).
  std::size_t joint_of(const std::vector<int>& index) const {
    return static_cast<std::size_t>(space().encode(index));
  }

  void expect_length(const YAML::Node& node, const std::string& path, std::size_t depth) const {
    const auto want = static_cast<std::size_t>(actions_[depth]);
    if (!node.IsSequence() || node.size() != want) {
      fail(node, path,
           "expected a list of " + std::to_string(want) + " entries (agent " +
               std::to_string(depth) + "'s actions), as in stage 0");
    }
  }

  void read_payoff(const YAML::Node& node, const std::string& path, std::vector<int>& index,
                   MatrixGameStage& stage) {
    const std::size_t depth = index.size();
    const auto n = static_cast<std::size_t>(agents_);
    if (depth == n) {
      const std::size_t joint = joint_of(index);
      if (per_agent_) {
        if (!node.IsSequence() || node.size() != n) {
          fail(node, path,
               "expected " + std::to_string(n) + " rewards, one per agent, as in stage 0");
        }
        for (std::size_t i = 0; i < n; ++i) {
          stage.rewards[joint * n + i] = number(node[i], path + "[" + std::to_string(i) + "]");
        }
      } else {
        const double r = number(node, path);
        for (std::size_t i = 0; i < n; ++i) stage.rewards[joint * n + i] = r / agents_;
      }
      return;
    }
    expect_length(node, path, depth);
    for (std::size_t a = 0; a < node.size(); ++a) {
      index.push_back(static_cast<int>(a));
      read_payoff(node[a], path + "[" + std::to_string(a) + "]", index, stage);
      index.pop_back();
    }
  }

  void read_next(const YAML::Node& node, const std::string& path, std::vector<int>& index,
                 MatrixGameStage& stage) {
    if (index.size() == static_cast<std::size_t>(agents_)) {
      stage.next[joint_of(index)] = static_cast<int>(integer(node, path, -1, 1e6));
      next_at_.emplace_back(node, path);
      return;
    }
    expect_length(node, path, index.size());
    for (std::size_t a = 0; a < node.size(); ++a) {
      index.push_back(static_cast<int>(a));
      read_next(node[a], path + "[" + std::to_string(a) + "]", index, stage);
      index.pop_back();
    }
  }

  // Where stage s's next entries were written (the whole stage when it has none).
  std::pair<YAML::Node, std::string> next_of_stage(std::size_t s) const {
    const std::string prefix = "stages[" + std::to_string(s) + "].next";
    for (const auto& entry : next_at_) {
      if (entry.second.starts_with(prefix)) return entry;
    }
    return {doc_.root(), prefix};
  }

  ConfigDocument doc_;
  int agents_ = 0;
  std::vector<int> actions_;
  bool per_agent_ = false;
  std::vector<std::pair<YAML::Node, std::string>> next_at_;
};

}  // namespace

std::vector<int> stage_cycle(const MatrixGame& game) {
  // Depth-first search with colours: 0 unvisited, 1 on the current path, 2 finished.
  const std::size_t n = game.stages.size();
  std::vector<int> colour(n, 0), parent(n, -1);
  for (std::size_t root = 0; root < n; ++root) {
    if (colour[root]) continue;
    std::vector<std::pair<int, std::size_t>> stack{{static_cast<int>(root), 0}};
    colour[root] = 1;
    while (!stack.empty()) {
      auto& [stage, edge] = stack.back();
      const auto& next = game.stages[static_cast<std::size_t>(stage)].next;
      if (edge == next.size()) {
        colour[static_cast<std::size_t>(stage)] = 2;
        stack.pop_back();
        continue;
      }
      const int to = next[edge++];
      if (to < 0 || to >= static_cast<int>(n)) continue;
      if (colour[static_cast<std::size_t>(to)] == 1) {
        std::vector<int> cycle;
        for (int s = stage; s != to; s = parent[static_cast<std::size_t>(s)]) cycle.push_back(s);
        cycle.push_back(to);
        std::reverse(cycle.begin(), cycle.end());
        return cycle;
      }
      if (colour[static_cast<std::size_t>(to)] == 0) {
        colour[static_cast<std::size_t>(to)] = 1;
        parent[static_cast<std::size_t>(to)] = stage;
        stack.emplace_back(to, 0);
      }
    }
  }
  return {};
}

int longest_play(const MatrixGame& game) {
  if (!stage_cycle(game).empty()) {
    throw std::invalid_argument("the stages of the game form a cycle: a play could never end");
  }
  // Stages in reverse topological order: a stage's longest play is one step plus the longest
  // of the stages it leads to.
  const std::size_t n = game.stages.size();
  std::vector<int> longest(n, 0);
  std::vector<std::pair<int, std::size_t>> stack;
  for (std::size_t root = 0; root < n; ++root) {
    if (longest[root]) continue;
    stack.emplace_back(static_cast<int>(root), 0);
    while (!stack.empty()) {
      auto& [stage, edge] = stack.back();
      const auto& next = game.stages[static_cast<std::size_t>(stage)].next;
      if (edge == next.size()) {
        int best = 0;
        for (int to : next) {
          if (to >= 0) best = std::max(best, longest[static_cast<std::size_t>(to)]);
        }
        longest[static_cast<std::size_t>(stage)] = best + 1;
        stack.pop_back();
        continue;
      }
      const int to = next[edge++];
      if (to >= 0 && !longest[static_cast<std::size_t>(to)]) stack.emplace_back(to, 0);
    }
  }
  return longest[0];
}

MatrixGame load_matrix_game(const std::filesystem::path& path) {
  return GameReader(path).read();
}

MatrixGameModel::MatrixGameModel(MatrixGame game, int repetitions)
    : game_(std::move(game)),
      repetitions_(repetitions),
      space_(game_.actions),
      joint_actions_(static_cast<int>(space_.size())) {
  if (repetitions_ < 1) throw std::invalid_argument("a matrix game is played at least once");
  if (static_cast<double>(repetitions_) * num_stages() > 1e6) {
    throw std::invalid_argument("repetitions x stages exceeds one million states");
  }
  step_limit_ = repetitions_ * longest_play(game_);
}

int MatrixGameModel::next_state(int state, int joint, std::span<double> rewards) const {
  const int stage = state % num_stages(), repetition = state / num_stages();
  const auto& s = game_.stages[static_cast<std::size_t>(stage)];
  const auto n = static_cast<std::size_t>(num_agents());
  for (std::size_t i = 0; i < n; ++i)
    rewards[i] = s.rewards[static_cast<std::size_t>(joint) * n + i];
  const int next = s.next[static_cast<std::size_t>(joint)];
  if (next >= 0) return repetition * num_stages() + next;
  return repetition + 1 < repetitions_ ? (repetition + 1) * num_stages() : terminal_state();
}

void MatrixGameModel::transitions(int state, int action, std::vector<Transition>& out) const {
  out.clear();
  if (is_terminal(state)) {
    out.push_back({state, 1.0, 0.0});
    return;
  }
  std::vector<double> rewards(static_cast<std::size_t>(num_agents()));
  const int next = next_state(state, action, rewards);
  double team = 0;
  for (double r : rewards) team += r;
  out.push_back({next, 1.0, team});
}

std::vector<std::int64_t> MatrixGameModel::state_coordinates(int state) const {
  if (is_terminal(state)) return {repetitions_, -1};
  return {state / num_stages(), state % num_stages()};
}

std::string MatrixGameModel::action_name(int action) const {
  std::vector<int> per(static_cast<std::size_t>(num_agents()));
  space_.decode(action, per);
  std::string name;
  for (std::size_t i = 0; i < per.size(); ++i) {
    if (i) name += '+';
    name += 'a';
    name += std::to_string(per[i]);
  }
  return name;
}

std::string MatrixGameModel::render_policy(std::span<const int> greedy,
                                           std::span<const double> values) const {
  std::string text = "greedy joint action per (repetition, stage):\n";
  char buf[96];
  for (int s = 0; s < terminal_state(); ++s) {
    std::snprintf(buf, sizeof buf, "  (%d, %d)  value %.4f  ", s / num_stages(), s % num_stages(),
                  values[static_cast<std::size_t>(s)]);
    text += buf;
    text += action_name(greedy[static_cast<std::size_t>(s)]);
    text += '\n';
  }
  return text;
}

MatrixGameEnv::MatrixGameEnv(std::shared_ptr<const MatrixGameModel> model)
    : model_(std::move(model)) {}

void MatrixGameEnv::reset(Rng&) {
  state_ = 0;
}

void MatrixGameEnv::set_tabular_state(int state) {
  if (state < 0 || state >= model_->num_states()) {
    throw std::out_of_range("matrix game state " + std::to_string(state) + " out of range");
  }
  state_ = state;
}

StepStatus MatrixGameEnv::step(std::span<const int> joint_action, std::span<double> rewards, Rng&) {
  if (model_->is_terminal(state_)) {
    throw std::logic_error("MatrixGameEnv::step called on a finished episode; call reset()");
  }
  state_ = model_->next_state(state_, model_->space().encode(joint_action), rewards);
  StepStatus status;
  status.terminated = model_->is_terminal(state_);
  return status;
}

void MatrixGameEnv::observe(int, std::span<float> out) const {
  state(out);
}

void MatrixGameEnv::state(std::span<float> out) const {
  std::fill(out.begin(), out.end(), 0.0f);
  if (!model_->is_terminal(state_)) out[static_cast<std::size_t>(state_)] = 1.0f;
}

namespace {

struct MatrixGameConfig {
  std::string game;
  int repetitions = 1;
};

const Fields<MatrixGameConfig>& matrix_game_fields() {
  static const Fields<MatrixGameConfig> fields = [] {
    Fields<MatrixGameConfig> f;
    f.input_file("game", &MatrixGameConfig::game,
                 "game file: agents and stages of payoff tensors (configs/games/)");
    f.add("repetitions", &MatrixGameConfig::repetitions,
          "plays of the game per episode (each from stage 0)")
        .in_range(1, 1e6);
    return f;
  }();
  return fields;
}

std::unique_ptr<Environment> build_matrix_game(const MatrixGameConfig& config, const Params& p) {
  MatrixGame game;
  try {
    game = load_matrix_game(config.game);
  } catch (const InputError& e) {
    throw InputError(e.where(), e.key(),
                     e.message() + " (the game file of " + p.section() + ".game at " +
                         p.find("game")->where.to_string() + ")");
  }
  return environment_on_model<MatrixGameEnv, MatrixGameModel>(p, "repetitions", std::move(game),
                                                              config.repetitions);
}

[[maybe_unused]] const bool registered = EnvironmentRegistry::global().add(
    EnvironmentRegistry::component(
        "matrix_game",
        "n agents play a repeated, possibly multi-stage matrix game from a game file",
        matrix_game_fields(), &build_matrix_game)
        .with_traits({{traits::kTabularModel, ""}}));

}  // namespace
}  // namespace marl::envs
