#include "envs/rendezvous.hpp"

#include <algorithm>
#include <cmath>
#include <cstdio>
#include <limits>
#include <stdexcept>

#include "core/registry.hpp"

namespace marl::envs {

RendezvousModel::RendezvousModel(GridMap map, RendezvousDef def)
    : map_(std::move(map)),
      def_(def),
      cell_of_index_(map_.cells.size(), -1),
      space_(std::vector<int>(static_cast<std::size_t>(std::max(def.agents, 1)), kMoves)),
      index_(*this) {  // rebuilt below, once the cells are known
  if (def_.agents < 1) throw std::invalid_argument("Rendezvous needs at least one agent");
  for (std::size_t i = 0; i < map_.cells.size(); ++i) {
    const Cell c = map_.cells[i];
    if (c == Cell::Blocked) continue;
    if (c == Cell::Pit) {
      throw std::invalid_argument("Rendezvous maps have no pits (cell 4 at line " +
                                  std::to_string(map_.where[i].line) + ", column " +
                                  std::to_string(map_.where[i].column) + ")");
    }
    cell_of_index_[i] = static_cast<int>(cells_.size());
    cells_.push_back(static_cast<int>(i));
    const double own = map_.cell_reward[i];
    meeting_.push_back(c == Cell::Goal ? (std::isnan(own) ? def_.meeting_reward : own)
                                       : std::numeric_limits<double>::quiet_NaN());
    if (c != Cell::Goal) random_starts_.push_back(cell_of_index_[i]);
  }
  if (std::none_of(meeting_.begin(), meeting_.end(), [](double r) { return !std::isnan(r); })) {
    throw std::invalid_argument("the map has no meeting point (3)");
  }
  if (def_.random_start) {
    if (random_starts_.empty()) throw std::invalid_argument("the map has no free cell to start on");
  } else {
    const auto n = map_.starts.size();
    if (n != 1 && n != static_cast<std::size_t>(def_.agents)) {
      const auto cells = [](std::size_t k) {
        return std::to_string(k) + (k == 1 ? " start cell" : " start cells");
      };
      throw std::invalid_argument(
          "the map has " + cells(n) + " (cells written 2) for " + std::to_string(def_.agents) +
          " agents: with start: map it needs one, shared by all agents, "
          "or one per agent, " +
          cells(static_cast<std::size_t>(def_.agents)) + "; or use start: random");
    }
    for (int a = 0; a < def_.agents; ++a) {
      fixed_starts_.push_back(cell_of_index_[static_cast<std::size_t>(
          map_.starts[n == 1 ? 0 : static_cast<std::size_t>(a)])]);
    }
  }
  double states = 1;
  for (int a = 0; a < def_.agents; ++a) states *= num_cells();
  if (states * space_.size() < 2.0e9 && states < 2.0e9) {
    joint_states_ = static_cast<int>(states);
    joint_actions_ = static_cast<int>(space_.size());
  }
  index_ = FactoredIndex(*this);
}

int RendezvousModel::move(int cell, int direction) const {
  static constexpr int kDr[] = {-1, 1, 0, 0, 0};
  static constexpr int kDc[] = {0, 0, -1, 1, 0};
  const int r = row_of(cell) + kDr[direction], c = col_of(cell) + kDc[direction];
  if (r < 0 || r >= map_.rows || c < 0 || c >= map_.cols) return cell;
  const int next = cell_of_index_[static_cast<std::size_t>(r * map_.cols + c)];
  return next < 0 ? cell : next;
}

int RendezvousModel::moves(int cell, int direction,
                           std::array<std::pair<int, double>, 3>& out) const {
  if (direction == 4 || def_.slip == 0.0) {
    out[0] = {move(cell, direction), 1.0};
    return 1;
  }
  const bool vertical = direction <= 1;
  const std::pair<int, double> raw[] = {{move(cell, direction), 1.0 - def_.slip},
                                        {move(cell, vertical ? 2 : 0), def_.slip / 2},
                                        {move(cell, vertical ? 3 : 1), def_.slip / 2}};
  int n = 0;
  for (const auto& o : raw) {
    if (o.second == 0.0) continue;
    auto* same = std::find_if(out.begin(), out.begin() + n,
                              [&](const auto& x) { return x.first == o.first; });
    if (same != out.begin() + n) {
      same->second += o.second;
    } else {
      out[static_cast<std::size_t>(n++)] = o;
    }
  }
  return n;
}

int RendezvousModel::meeting_cell(std::span<const int> cells) const {
  const int first = cells[0];
  if (std::isnan(meeting_[static_cast<std::size_t>(first)])) return -1;
  for (int c : cells) {
    if (c != first) return -1;
  }
  return first;
}

void RendezvousModel::rewards_for(std::span<const int> cells, std::span<double> rewards) const {
  const int meet = meeting_cell(cells);
  const double share = meet < 0 ? 0.0 : meeting_[static_cast<std::size_t>(meet)] / def_.agents;
  for (auto& r : rewards) r = def_.step_reward + share;
}

std::vector<int> RendezvousModel::start_cells(int agent) const {
  if (def_.random_start) return random_starts_;
  return {fixed_starts_[static_cast<std::size_t>(agent)]};
}

int RendezvousModel::encode(std::span<const int> cells) const {
  int s = 0;
  for (std::size_t i = cells.size(); i-- > 0;) s = s * num_cells() + cells[i];
  return s;
}

void RendezvousModel::decode(int state, std::span<int> cells) const {
  for (auto& c : cells) {
    c = state % num_cells();
    state /= num_cells();
  }
}

void RendezvousModel::joint_action(int action, std::span<int> per_agent) const {
  space_.decode(action, per_agent);
}

bool RendezvousModel::is_terminal(int state) const {
  std::vector<int> cells(static_cast<std::size_t>(def_.agents));
  decode(state, cells);
  return meeting_cell(cells) >= 0;
}

void RendezvousModel::transitions(int state, int action, std::vector<Transition>& out) const {
  // The joint row from the agents' own moves: the dynamics live once, in local_transitions.
  const auto n = static_cast<std::size_t>(def_.agents);
  std::vector<int> cells(n), moves_of(n);
  decode(state, cells);
  joint_action(action, moves_of);
  factored_transitions(*this, index_, cells, moves_of, out);
}

void RendezvousModel::local_transitions(int, int local, int action,
                                        std::vector<Transition>& out) const {
  std::array<std::pair<int, double>, 3> options;
  const int count = moves(local, action, options);
  out.clear();
  for (int k = 0; k < count; ++k) {
    const auto& [cell, p] = options[static_cast<std::size_t>(k)];
    out.push_back({cell, p, def_.step_reward});
  }
}

double RendezvousModel::arrival_reward(std::span<const int> local) const {
  const int meet = meeting_cell(local);
  return meet < 0 ? 0.0 : meeting_[static_cast<std::size_t>(meet)];
}

std::vector<std::pair<std::vector<int>, double>> RendezvousModel::initial_states() const {
  // Without the joint index, which need not fit an int at this many agents.
  if (!def_.random_start) return {{fixed_starts_, 1.0}};
  const auto n = static_cast<std::size_t>(def_.agents);
  std::vector<std::pair<std::vector<int>, double>> starts;
  std::vector<int> pick(n, 0), cells(n);
  const double p = std::pow(1.0 / static_cast<double>(random_starts_.size()), def_.agents);
  while (true) {
    for (std::size_t i = 0; i < n; ++i)
      cells[i] = random_starts_[static_cast<std::size_t>(pick[i])];
    starts.emplace_back(cells, p);
    std::size_t i = 0;
    while (i < n && ++pick[i] == static_cast<int>(random_starts_.size())) pick[i++] = 0;
    if (i == n) break;
  }
  return starts;
}

std::vector<std::pair<int, double>> RendezvousModel::initial_distribution() const {
  const auto n = static_cast<std::size_t>(def_.agents);
  if (!def_.random_start) return {{encode(fixed_starts_), 1.0}};
  std::vector<std::pair<int, double>> d;
  std::vector<int> pick(n, 0), cells(n);
  const double p = std::pow(1.0 / static_cast<double>(random_starts_.size()), def_.agents);
  while (true) {
    for (std::size_t i = 0; i < n; ++i)
      cells[i] = random_starts_[static_cast<std::size_t>(pick[i])];
    d.emplace_back(encode(cells), p);
    std::size_t i = 0;
    while (i < n && ++pick[i] == static_cast<int>(random_starts_.size())) pick[i++] = 0;
    if (i == n) break;
  }
  return d;
}

std::vector<std::string> RendezvousModel::state_columns() const {
  std::vector<std::string> columns;
  for (int a = 0; a < def_.agents; ++a) {
    columns.push_back("row" + std::to_string(a));
    columns.push_back("col" + std::to_string(a));
  }
  return columns;
}

std::vector<std::int64_t> RendezvousModel::state_coordinates(int state) const {
  std::vector<int> cells(static_cast<std::size_t>(def_.agents));
  decode(state, cells);
  std::vector<std::int64_t> coordinates;
  for (int c : cells) {
    coordinates.push_back(row_of(c));
    coordinates.push_back(col_of(c));
  }
  return coordinates;
}

std::string RendezvousModel::action_name(int action) const {
  static const char* const kNames[] = {"up", "down", "left", "right", "stay"};
  if (action < 0 || action >= joint_actions_) return "none";
  std::vector<int> per(static_cast<std::size_t>(def_.agents));
  joint_action(action, per);
  std::string name;
  for (std::size_t i = 0; i < per.size(); ++i) {
    if (i) name += '+';
    name += kNames[per[i]];
  }
  return name;
}

std::string RendezvousModel::render_policy(std::span<const int> greedy,
                                           std::span<const double> values) const {
  std::string text = "map (# blocked, M meeting point, S start):\n";
  for (int r = 0; r < map_.rows; ++r) {
    for (int c = 0; c < map_.cols; ++c) {
      const Cell cell = map_.at(r, c);
      text += "  ";
      text += cell == Cell::Blocked ? "#"
              : cell == Cell::Goal  ? "M"
              : cell == Cell::Start ? "S"
                                    : ".";
    }
    text += '\n';
  }
  // The greedy joint policy from the most likely start, following each intended move.
  const auto starts = initial_distribution();
  int state = starts.front().first;
  std::vector<int> cells(static_cast<std::size_t>(def_.agents)),
      per(static_cast<std::size_t>(def_.agents));
  // Appends only: GCC 12 reports a false -Wrestrict on some operator+ chains (PR 105329).
  char buf[64];
  std::snprintf(buf, sizeof buf, "%.4f", values[static_cast<std::size_t>(state)]);
  text += "greedy joint policy from the start (value ";
  text += buf;
  text += "), following intended moves:\n";
  for (int step = 0; step < 4 * (map_.rows + map_.cols); ++step) {
    decode(state, cells);
    text += ' ';
    for (int c : cells) {
      std::snprintf(buf, sizeof buf, " (%d,%d)", row_of(c), col_of(c));
      text += buf;
    }
    const int a = greedy[static_cast<std::size_t>(state)];
    if (a < 0) {
      text += "  met\n";
      break;
    }
    text += "  ";
    text += action_name(a);
    text += '\n';
    joint_action(a, per);
    for (std::size_t i = 0; i < cells.size(); ++i) cells[i] = move(cells[i], per[i]);
    state = encode(cells);
  }
  return text;
}

Rendezvous::Rendezvous(std::shared_ptr<const RendezvousModel> model)
    : model_(std::move(model)), cells_(static_cast<std::size_t>(model_->num_agents())) {}

void Rendezvous::reset(Rng& rng) {
  for (int a = 0; a < num_agents(); ++a) {
    const auto starts = model_->start_cells(a);
    cells_[static_cast<std::size_t>(a)] =
        starts.size() == 1 ? starts[0] : starts[rng.below(starts.size())];
  }
  steps_ = 0;
  done_ = false;
}

void Rendezvous::set_tabular_state(int state) {
  if (!model_->has_tabular_model() || state < 0 || state >= model_->num_states()) {
    throw std::out_of_range("Rendezvous state " + std::to_string(state) + " out of range");
  }
  model_->decode(state, cells_);
  steps_ = 0;
  done_ = model_->is_terminal(state);
}

StepStatus Rendezvous::step(std::span<const int> joint_action, std::span<double> rewards,
                            Rng& rng) {
  if (done_) throw std::logic_error("Rendezvous::step called on a finished episode; call reset()");
  std::array<std::pair<int, double>, 3> o;
  for (std::size_t i = 0; i < cells_.size(); ++i) {
    const int a = joint_action[i];
    if (a < 0 || a >= RendezvousModel::kMoves)
      throw std::out_of_range("Rendezvous action out of range");
    const int n = model_->moves(cells_[i], a, o);
    int pick = 0;
    if (n > 1) {
      std::array<double, 3> p{};
      for (int k = 0; k < n; ++k)
        p[static_cast<std::size_t>(k)] = o[static_cast<std::size_t>(k)].second;
      pick = rng.categorical({p.data(), static_cast<std::size_t>(n)});
    }
    cells_[i] = o[static_cast<std::size_t>(pick)].first;
  }
  model_->rewards_for(cells_, rewards);
  ++steps_;
  StepStatus status;
  status.terminated = model_->meeting_cell(cells_) >= 0;
  status.truncated = !status.terminated && steps_ >= model_->def().max_steps;
  done_ = status.terminated || status.truncated;
  return status;
}

void Rendezvous::observe(int agent, std::span<float> out) const {
  const int own = cells_[static_cast<std::size_t>(agent)];
  out[0] = static_cast<float>(model_->row_of(own));
  out[1] = static_cast<float>(model_->col_of(own));
  std::size_t k = 2;
  for (int j = 0; j < num_agents(); ++j) {
    if (j == agent) continue;
    const int other = cells_[static_cast<std::size_t>(j)];
    const int dr = model_->row_of(other) - model_->row_of(own);
    const int dc = model_->col_of(other) - model_->col_of(own);
    const bool visible = std::max(std::abs(dr), std::abs(dc)) <= model_->def().view_radius;
    out[k++] = visible ? 1.0f : 0.0f;
    out[k++] = visible ? static_cast<float>(dr) : 0.0f;
    out[k++] = visible ? static_cast<float>(dc) : 0.0f;
  }
}

void Rendezvous::state(std::span<float> out) const {
  for (std::size_t i = 0; i < cells_.size(); ++i) {
    out[2 * i] = static_cast<float>(model_->row_of(cells_[i]));
    out[2 * i + 1] = static_cast<float>(model_->col_of(cells_[i]));
  }
}

namespace {

struct RendezvousConfig {
  std::string map;
  RendezvousDef def;
};

const Fields<RendezvousConfig>& rendezvous_fields() {
  static const Fields<RendezvousConfig> fields = [] {
    Fields<RendezvousConfig> f;
    f.input_file("map", &RendezvousConfig::map,
                 "grid map (0 empty, 1 blocked, 2 start, 3 meeting point, 3=r one with reward r)");
    f.add("agents", nested(&RendezvousConfig::def, &RendezvousDef::agents), "number of agents")
        .in_range(1, 16);
    f.add("slip", nested(&RendezvousConfig::def, &RendezvousDef::slip),
          "each agent's probability of moving perpendicular (half to each side)")
        .in_range(0, 1);
    f.add("step_reward", nested(&RendezvousConfig::def, &RendezvousDef::step_reward),
          "reward of every agent on every step");
    f.add("meeting_reward", nested(&RendezvousConfig::def, &RendezvousDef::meeting_reward),
          "team reward of a meeting point written as a bare 3");
    f.choice("start", nested(&RendezvousConfig::def, &RendezvousDef::random_start),
             {{"map", false}, {"random", true}},
             "the map's start cells (one shared, or one per agent), or uniform over free cells");
    f.add("max_steps", nested(&RendezvousConfig::def, &RendezvousDef::max_steps),
          "episode step cap; the episode is truncated there")
        .in_range(1, 1e9);
    f.add("view_radius", nested(&RendezvousConfig::def, &RendezvousDef::view_radius),
          "agents see each other within this many cells (local observation)")
        .in_range(0, 1000);
    return f;
  }();
  return fields;
}

std::unique_ptr<Environment> build_rendezvous(const RendezvousConfig& config, const Params& p) {
  GridMap map = load_grid_map_param(p, "map", GridMapOptions{.several_starts = true});
  return environment_on_model<Rendezvous, RendezvousModel>(p, "map", std::move(map), config.def);
}

[[maybe_unused]] const bool registered = EnvironmentRegistry::global().add(
    EnvironmentRegistry::component(
        "rendezvous", "n agents on a grid world meet on the best meeting point (report Figure 5)",
        rendezvous_fields(), &build_rendezvous)
        .with_traits({{traits::kTabularModel, "while its joint states fit a 32-bit index"},
                      {traits::kFactoredModel, ""}}));

}  // namespace
}  // namespace marl::envs
