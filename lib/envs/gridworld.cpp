#include "envs/gridworld.hpp"

#include <cmath>
#include <cstdio>
#include <stdexcept>

#include "core/registry.hpp"

namespace marl::envs {

GridWorldModel::GridWorldModel(GridMap map, GridWorldDef def)
    : map_(std::move(map)), def_(def), state_of_cell_(map_.cells.size(), -1) {
  for (std::size_t i = 0; i < map_.cells.size(); ++i) {
    if (map_.cells[i] == Cell::Blocked) continue;
    state_of_cell_[i] = static_cast<int>(cells_.size());
    cells_.push_back(static_cast<int>(i));
  }
  for (int s = 0; s < num_states(); ++s) {
    const Cell c = cell_type(s);
    if (def_.random_start ? (c == Cell::Empty || c == Cell::Start) : c == Cell::Start) {
      start_states_.push_back(s);
    }
  }
  if (start_states_.empty()) {
    throw std::invalid_argument(def_.random_start ? "the map has no free cell to start from"
                                                  : "the map has no start cell (2); add one or use "
                                                    "start: random");
  }
}

bool GridWorldModel::is_terminal(int state) const {
  const Cell c = cell_type(state);
  return c == Cell::Goal || c == Cell::Pit;
}

double GridWorldModel::step_reward_into(int next_state) const {
  const double own = map_.cell_reward[static_cast<std::size_t>(cell_of(next_state))];
  switch (cell_type(next_state)) {
    case Cell::Goal:
      return def_.step_reward + (std::isnan(own) ? def_.goal_reward : own);
    case Cell::Pit:
      return def_.step_reward + (std::isnan(own) ? def_.pit_reward : own);
    default:
      return def_.step_reward;
  }
}

int GridWorldModel::move(int state, int action) const {
  static constexpr int kDr[] = {-1, 1, 0, 0, 0};
  static constexpr int kDc[] = {0, 0, -1, 1, 0};
  const int r = row_of(state) + kDr[action];
  const int c = col_of(state) + kDc[action];
  if (r < 0 || r >= map_.rows || c < 0 || c >= map_.cols) return state;
  const int next = state_of(r, c);
  return next < 0 ? state : next;
}

int GridWorldModel::outcomes(int state, int action, std::array<Outcome, 3>& out) const {
  if (action == kStay || def_.slip == 0.0) {
    out[0] = {move(state, action), 1.0};
    return 1;
  }
  const bool vertical = action == kUp || action == kDown;
  const int side_a = vertical ? kLeft : kUp;
  const int side_b = vertical ? kRight : kDown;
  const std::array<Outcome, 3> raw = {Outcome{move(state, action), 1.0 - def_.slip},
                                      Outcome{move(state, side_a), def_.slip / 2},
                                      Outcome{move(state, side_b), def_.slip / 2}};
  int n = 0;
  for (const auto& o : raw) {
    if (o.probability == 0.0) continue;
    bool merged = false;
    for (int i = 0; i < n; ++i) {
      if (out[static_cast<std::size_t>(i)].next_state == o.next_state) {
        out[static_cast<std::size_t>(i)].probability += o.probability;
        merged = true;
      }
    }
    if (!merged) out[static_cast<std::size_t>(n++)] = o;
  }
  return n;
}

void GridWorldModel::transitions(int state, int action, std::vector<Transition>& out) const {
  out.clear();
  if (is_terminal(state)) {
    out.push_back({state, 1.0, 0.0});
    return;
  }
  std::array<Outcome, 3> o;
  const int n = outcomes(state, action, o);
  for (int i = 0; i < n; ++i) {
    const auto& x = o[static_cast<std::size_t>(i)];
    out.push_back({x.next_state, x.probability, step_reward_into(x.next_state)});
  }
}

std::vector<std::pair<int, double>> GridWorldModel::initial_distribution() const {
  std::vector<std::pair<int, double>> d;
  const double p = 1.0 / static_cast<double>(start_states_.size());
  for (int s : start_states_) d.emplace_back(s, p);
  return d;
}

std::vector<std::int64_t> GridWorldModel::state_coordinates(int state) const {
  return {row_of(state), col_of(state)};
}

std::string GridWorldModel::action_name(int action) const {
  static const char* const kNames[] = {"up", "down", "left", "right", "stay"};
  if (action < 0 || action >= kNumActions) return "none";
  return kNames[action];
}

std::string GridWorldModel::render_policy(std::span<const int> greedy,
                                          std::span<const double> values) const {
  static const char* const kArrows[] = {"^", "v", "<", ">", "o"};
  std::string policy = "greedy policy (^ v < > moves, o stay, # blocked, G goal, P pit):\n";
  std::string value_grid = "state values (max_a Q):\n";
  char buf[32];
  for (int r = 0; r < map_.rows; ++r) {
    for (int c = 0; c < map_.cols; ++c) {
      const int s = state_of(r, c);
      const char* symbol = "#";
      if (s >= 0) {
        const Cell type = cell_type(s);
        if (type == Cell::Goal) {
          symbol = "G";
        } else if (type == Cell::Pit) {
          symbol = "P";
        } else {
          const int a = greedy[static_cast<std::size_t>(s)];
          symbol = (a >= 0 && a < kNumActions) ? kArrows[a] : "?";
        }
        std::snprintf(buf, sizeof buf, "%8.3f", values[static_cast<std::size_t>(s)]);
      } else {
        std::snprintf(buf, sizeof buf, "%8s", "#");
      }
      policy += "  ";
      policy += symbol;
      value_grid += buf;
    }
    policy += '\n';
    value_grid += '\n';
  }
  return policy + value_grid;
}

GridWorld::GridWorld(std::shared_ptr<const GridWorldModel> model)
    : TabularEpisode("GridWorld"), model_(std::move(model)) {}

void GridWorld::reset(Rng& rng) {
  const auto& starts = model_->start_states();
  state_ = starts.size() == 1 ? starts[0] : starts[rng.below(starts.size())];
  steps_ = 0;
  done_ = false;
}

StepStatus GridWorld::step(std::span<const int> joint_action, std::span<double> rewards, Rng& rng) {
  if (done_) throw std::logic_error("GridWorld::step called on a finished episode; call reset()");
  const int action = joint_action[0];
  if (action < 0 || action >= GridWorldModel::kNumActions) {
    throw std::out_of_range("GridWorld action " + std::to_string(action) + " out of range");
  }
  std::array<GridWorldModel::Outcome, 3> o;
  const int n = model_->outcomes(state_, action, o);
  int pick = 0;
  if (n > 1) {
    std::array<double, 3> p{};
    for (int i = 0; i < n; ++i)
      p[static_cast<std::size_t>(i)] = o[static_cast<std::size_t>(i)].probability;
    pick = rng.categorical({p.data(), static_cast<std::size_t>(n)});
  }
  state_ = o[static_cast<std::size_t>(pick)].next_state;
  rewards[0] = model_->step_reward_into(state_);
  ++steps_;
  StepStatus status;
  status.terminated = model_->is_terminal(state_);
  status.truncated = !status.terminated && steps_ >= model_->def().max_steps;
  done_ = status.terminated || status.truncated;
  return status;
}

void GridWorld::observe(int, std::span<float> out) const {
  out[0] = static_cast<float>(model_->row_of(state_));
  out[1] = static_cast<float>(model_->col_of(state_));
}

namespace {

// The `environment:` section: the map file and the model's definition.
struct GridWorldConfig {
  std::string map;
  GridWorldDef def;
};

const Fields<GridWorldConfig>& gridworld_fields() {
  static const Fields<GridWorldConfig> fields = [] {
    Fields<GridWorldConfig> f;
    f.input_file("map", &GridWorldConfig::map,
                 "grid map (RLPy format: 0 empty, 1 blocked, 2 start, 3 goal, 4 pit; row 0 first)");
    f.add("slip", nested(&GridWorldConfig::def, &GridWorldDef::slip),
          "probability of moving perpendicular instead (half to each side)")
        .in_range(0, 1);
    f.add("step_reward", nested(&GridWorldConfig::def, &GridWorldDef::step_reward),
          "reward of every step");
    f.add("goal_reward", nested(&GridWorldConfig::def, &GridWorldDef::goal_reward),
          "added on entering a goal cell, which ends the episode (a map cell 3=r overrides it)");
    f.add("pit_reward", nested(&GridWorldConfig::def, &GridWorldDef::pit_reward),
          "added on entering a pit cell, which ends the episode (a map cell 4=r overrides it)");
    f.choice("start", nested(&GridWorldConfig::def, &GridWorldDef::random_start),
             {{"map", false}, {"random", true}},
             "the map's start cell, or uniform over free non-terminal cells");
    f.add("max_steps", nested(&GridWorldConfig::def, &GridWorldDef::max_steps),
          "episode step cap; the episode is truncated there")
        .in_range(1, 1e9);
    return f;
  }();
  return fields;
}

std::unique_ptr<Environment> build_gridworld(const GridWorldConfig& config, const Params& p) {
  GridMap map = load_grid_map_param(p, "map");
  return environment_on_model<GridWorld, GridWorldModel>(p, "map", std::move(map), config.def);
}

[[maybe_unused]] const bool registered = EnvironmentRegistry::global().add(
    EnvironmentRegistry::component(
        "gridworld", "stochastic grid world with slip, goals and pits (report section 4.1)",
        gridworld_fields(), &build_gridworld)
        .with_traits({{traits::kTabularModel, ""}}));

}  // namespace
}  // namespace marl::envs
