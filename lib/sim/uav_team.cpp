#include "sim/uav_team.hpp"

#include <algorithm>
#include <cmath>
#include <stdexcept>

#include "core/error.hpp"
#include "core/registry.hpp"
#include "core/schema.hpp"
#include "core/text.hpp"
#include "sim/attitude.hpp"
#include "sim/vehicle_file.hpp"

namespace marl::sim {

UavTeamModel::UavTeamModel(UavTeamDef def) : def_(std::move(def)) {
  if (def_.team.empty()) throw std::invalid_argument("the team needs at least one vehicle");
  if (def_.rows < 1 || def_.cols < 1) throw std::invalid_argument("the area needs cells");
  if (def_.base_row < 0 || def_.base_row >= def_.rows || def_.base_col < 0 ||
      def_.base_col >= def_.cols) {
    throw std::invalid_argument("the base cell is outside the area");
  }
  const double steps = def_.decision_seconds / def_.physics_dt;
  if (steps < 1 || std::abs(steps - std::round(steps)) > 1e-9) {
    throw std::invalid_argument("decision_seconds must be a whole number of physics steps");
  }
  steps_per_decision_ = static_cast<int>(std::round(steps));
  team_ = std::make_shared<TeamModel>();
  for (const std::string& kind : def_.team) {
    const auto it = def_.vehicles.find(kind);
    if (it == def_.vehicles.end()) throw std::invalid_argument("no model of kind '" + kind + "'");
    team_->vehicles.push_back(it->second);
  }
  team_->physics_dt = def_.physics_dt;
  team_->base = cell_centre(def_.base_row, def_.base_col);
  team_->base.z() = 0;
  team_->base_radius = 0.25 * def_.cell_size;
}

Vec3 UavTeamModel::cell_centre(int row, int col) const {
  return {(col + 0.5) * def_.cell_size, (row + 0.5) * def_.cell_size, 0.0};
}

std::pair<int, int> UavTeamModel::cell_of(const Vec3& p) const {
  const int col =
      std::clamp(static_cast<int>(std::floor(p.x() / def_.cell_size)), 0, def_.cols - 1);
  const int row =
      std::clamp(static_cast<int>(std::floor(p.y() / def_.cell_size)), 0, def_.rows - 1);
  return {row, col};
}

double UavTeamModel::flight_altitude(int agent) const {
  return def_.altitude + agent * def_.altitude_step;
}

UavTeam::UavTeam(std::shared_ptr<const UavTeamModel> model)
    : model_(std::move(model)), world_(model_->team()) {
  const auto n = static_cast<std::size_t>(world_.size());
  goals_.resize(n);
  linked_.assign(n, 1);
  route_index_.assign(n, 0);
  refuelling_.assign(n, 0);
  trails_.resize(n);
  ages_.assign(static_cast<std::size_t>(model_->num_cells()), 0.0);
  const UavTeamDef& d = model_->def();
  for (int r = 0; r < d.rows; ++r) {
    for (int k = 0; k < d.cols; ++k)
      route_.push_back(r * d.cols + (r % 2 == 0 ? k : d.cols - 1 - k));
  }
}

void UavTeam::reset(Rng& rng) {
  const UavTeamDef& d = model_->def();
  const auto n = static_cast<std::size_t>(world_.size());
  std::vector<BodyState> starts(n);
  const Vec3 base = model_->team()->base;
  for (std::size_t i = 0; i < n; ++i) {
    Vec3 p = base;
    if (d.start_jitter > 0) {
      p.x() += d.start_jitter * (2 * rng.uniform() - 1);
      p.y() += d.start_jitter * (2 * rng.uniform() - 1);
    }
    p.z() = model_->flight_altitude(static_cast<int>(i));
    starts[i] = model_->team()->vehicles[i]->start_state(p);
    goals_[i] = Goal{p, 0.0};
    route_index_[i] = (i * route_.size()) / n;
    refuelling_[i] = 0;
  }
  world_.reset(starts);
  for (std::size_t i = 0; i < n; ++i)
    trails_[i].assign(1, world_.body(static_cast<int>(i)).position);
  std::fill(ages_.begin(), ages_.end(), 0.0);
  decisions_ = 0;
  done_ = false;
  observe_cells();
  update_links();
}

void UavTeam::observe_cells() {
  const UavTeamDef& d = model_->def();
  const double r2 = d.sensor_radius * d.sensor_radius;
  for (int i = 0; i < world_.size(); ++i) {
    if (world_.crash(i) != Crash::None) continue;
    const Vec3& p = world_.body(i).position;
    for (int row = 0; row < d.rows; ++row) {
      for (int col = 0; col < d.cols; ++col) {
        const Vec3 c = model_->cell_centre(row, col);
        const double dx = c.x() - p.x(), dy = c.y() - p.y();
        if (dx * dx + dy * dy <= r2) ages_[static_cast<std::size_t>(row * d.cols + col)] = 0;
      }
    }
  }
}

void UavTeam::update_links() {
  const double range = model_->def().comm_range;
  const auto n = static_cast<std::size_t>(world_.size());
  if (range <= 0) {
    std::fill(linked_.begin(), linked_.end(), std::uint8_t{1});
    return;
  }
  // Breadth-first over the graph of vehicles within range of each other, from the base.
  std::fill(linked_.begin(), linked_.end(), std::uint8_t{0});
  std::vector<std::size_t> frontier;
  const Vec3 base = model_->team()->base;
  for (std::size_t i = 0; i < n; ++i) {
    if (world_.crash(static_cast<int>(i)) == Crash::None &&
        (world_.body(static_cast<int>(i)).position - base).norm() <= range) {
      linked_[i] = 1;
      frontier.push_back(i);
    }
  }
  while (!frontier.empty()) {
    const std::size_t i = frontier.back();
    frontier.pop_back();
    for (std::size_t j = 0; j < n; ++j) {
      if (linked_[j] || world_.crash(static_cast<int>(j)) != Crash::None) continue;
      if ((world_.body(static_cast<int>(i)).position - world_.body(static_cast<int>(j)).position)
              .norm() <= range) {
        linked_[j] = 1;
        frontier.push_back(j);
      }
    }
  }
}

StepStatus UavTeam::step(std::span<const int> joint_action, std::span<double> rewards, Rng&) {
  if (done_) throw std::logic_error("UavTeam::step called on a finished episode; call reset()");
  const UavTeamDef& d = model_->def();
  const int n = world_.size();
  for (int i = 0; i < n; ++i) {
    const int a = joint_action[static_cast<std::size_t>(i)];
    if (a < 0 || a >= kNumActions) {
      throw std::out_of_range("UavTeam action " + std::to_string(a) + " out of range");
    }
    Goal& g = goals_[static_cast<std::size_t>(i)];
    const double z = model_->flight_altitude(i);
    if (a == kBase) {
      g.target = model_->team()->base;
      g.target.z() = z;
    } else if (a != kLoiter) {
      auto [row, col] = model_->cell_of(world_.body(i).position);
      row += a == kNorth ? 1 : a == kSouth ? -1 : 0;
      col += a == kEast ? 1 : a == kWest ? -1 : 0;
      row = std::clamp(row, 0, d.rows - 1);
      col = std::clamp(col, 0, d.cols - 1);
      g.target = model_->cell_centre(row, col);
      g.target.z() = z;
    }
  }
  std::vector<double> used_before(static_cast<std::size_t>(n));
  for (int i = 0; i < n; ++i) used_before[static_cast<std::size_t>(i)] = world_.energy_used(i);
  const double dt = d.physics_dt;
  for (int k = 0; k < model_->physics_steps_per_decision() && !world_.any_crash(); ++k) {
    world_.step(goals_);
    for (double& a : ages_) a += dt;
    observe_cells();
    if (std::fmod(world_.time() + 0.5 * dt, 1.0) < dt) {
      for (int i = 0; i < n; ++i) {
        auto& trail = trails_[static_cast<std::size_t>(i)];
        trail.push_back(world_.body(i).position);
        if (trail.size() > 60) trail.pop_front();
      }
    }
  }
  update_links();
  ++decisions_;

  double mean_age = 0;
  for (double a : ages_) mean_age += a;
  mean_age /= static_cast<double>(ages_.size()) * d.decision_seconds;
  double energy = 0;
  int unlinked = 0;
  for (int i = 0; i < n; ++i) {
    energy += (world_.energy_used(i) - used_before[static_cast<std::size_t>(i)]) /
              model_->team()->vehicles[static_cast<std::size_t>(i)]->energy_capacity;
    unlinked += linked_[static_cast<std::size_t>(i)] ? 0 : 1;
  }
  const bool crashed = world_.any_crash();
  const double team = -d.age_weight * mean_age - d.energy_weight * energy -
                      d.comm_penalty * unlinked - (crashed ? d.crash_penalty : 0.0);
  for (double& r : rewards) r = team / n;
  StepStatus status;
  status.terminated = crashed;
  status.truncated = !crashed && decisions_ >= d.max_decisions;
  done_ = status.terminated || status.truncated;
  return status;
}

void UavTeam::vehicle_features(int i, float* out) const {
  const UavTeamDef& d = model_->def();
  const BodyState& s = world_.body(i);
  const double extent = d.cell_size * std::max(d.rows, d.cols);
  const double h = heading(s.rotation);
  out[0] = static_cast<float>(s.position.x() / extent);
  out[1] = static_cast<float>(s.position.y() / extent);
  out[2] = static_cast<float>(s.position.z() / std::max(1.0, d.altitude));
  out[3] = static_cast<float>(s.velocity.x() / 25.0);
  out[4] = static_cast<float>(s.velocity.y() / 25.0);
  out[5] = static_cast<float>(std::cos(h));
  out[6] = static_cast<float>(std::sin(h));
  out[7] = static_cast<float>(world_.energy_fraction(i));
  out[8] = world_.at_base(i) ? 1.0f : 0.0f;
}

void UavTeam::state(std::span<float> out) const {
  const int n = world_.size();
  for (int i = 0; i < n; ++i) vehicle_features(i, out.data() + i * kVehicleFeatures);
  const double scale = age_scale();
  for (std::size_t c = 0; c < ages_.size(); ++c) {
    out[static_cast<std::size_t>(n * kVehicleFeatures) + c] = static_cast<float>(ages_[c] / scale);
  }
}

void UavTeam::observe(int agent, std::span<float> out) const {
  const UavTeamDef& d = model_->def();
  vehicle_features(agent, out.data());
  std::size_t k = kVehicleFeatures;
  const double extent = d.cell_size * std::max(d.rows, d.cols);
  const Vec3& own = world_.body(agent).position;
  for (int j = 0; j < world_.size(); ++j) {
    if (j == agent) continue;
    const Vec3 rel = world_.body(j).position - own;
    const bool visible = d.comm_range <= 0 || rel.norm() <= d.comm_range;
    out[k++] = visible ? 1.0f : 0.0f;
    out[k++] = visible ? static_cast<float>(rel.x() / extent) : 0.0f;
    out[k++] = visible ? static_cast<float>(rel.y() / extent) : 0.0f;
    out[k++] = visible ? static_cast<float>(world_.energy_fraction(j)) : 0.0f;
  }
  const auto [row, col] = model_->cell_of(own);
  const double scale = age_scale();
  for (int dr = -1; dr <= 1; ++dr) {
    for (int dc = -1; dc <= 1; ++dc) {
      const int r = row + dr, c = col + dc;
      out[k++] = r < 0 || r >= d.rows || c < 0 || c >= d.cols
                     ? -1.0f
                     : static_cast<float>(age(r, c) / scale);
    }
  }
}

// Ages in units of one sweep of the area at one cell per decision, so an input of 1 is a cell
// left alone for as long as a lone vehicle needs to visit every cell.
double UavTeam::age_scale() const {
  return model_->def().decision_seconds * model_->num_cells();
}

void UavTeam::heuristic_action(std::span<int> joint_action) {
  const UavTeamDef& d = model_->def();
  for (int i = 0; i < world_.size(); ++i) {
    const auto ui = static_cast<std::size_t>(i);
    const double energy = world_.energy_fraction(i);
    if (energy < 0.3) refuelling_[ui] = 1;
    if (refuelling_[ui] && energy > 0.95) refuelling_[ui] = 0;
    if (refuelling_[ui]) {
      joint_action[ui] = kBase;
      continue;
    }
    const auto [row, col] = model_->cell_of(world_.body(i).position);
    if (route_[route_index_[ui]] == row * d.cols + col) {
      route_index_[ui] = (route_index_[ui] + 1) % route_.size();
    }
    const int target = route_[route_index_[ui]];
    const int tr = target / d.cols, tc = target % d.cols;
    joint_action[ui] = tr > row   ? kNorth
                       : tr < row ? kSouth
                       : tc > col ? kEast
                       : tc < col ? kWest
                                  : kLoiter;
  }
}

namespace {

// The `environment:` section: the vehicle file and the team as written, and the mission.
struct UavTeamConfig {
  std::string vehicles;
  std::string team = "multirotor,multirotor";
  UavTeamDef def;
};

const Fields<UavTeamConfig>& uav_team_fields() {
  static const Fields<UavTeamConfig> fields = [] {
    Fields<UavTeamConfig> f;
    f.input_file("vehicles", &UavTeamConfig::vehicles, "vehicle models (configs/vehicles.yaml)");
    f.add("team", &UavTeamConfig::team,
          "comma-separated vehicle types, one per agent: multirotor, helicopter, fixed_wing");
    f.add("rows", nested(&UavTeamConfig::def, &UavTeamDef::rows), "cells north-south")
        .in_range(1, 100);
    f.add("cols", nested(&UavTeamConfig::def, &UavTeamDef::cols), "cells east-west")
        .in_range(1, 100);
    f.add("cell_size", nested(&UavTeamConfig::def, &UavTeamDef::cell_size), "m").greater_than(0);
    f.add("altitude", nested(&UavTeamConfig::def, &UavTeamDef::altitude),
          "m, agent 0's flight altitude")
        .greater_than(0);
    f.add("altitude_step", nested(&UavTeamConfig::def, &UavTeamDef::altitude_step),
          "m higher per agent index")
        .at_least(0);
    f.add("sensor_radius", nested(&UavTeamConfig::def, &UavTeamDef::sensor_radius),
          "m, ground footprint")
        .greater_than(0);
    f.add("base_row", nested(&UavTeamConfig::def, &UavTeamDef::base_row), "base cell row")
        .in_range(0, 99);
    f.add("base_col", nested(&UavTeamConfig::def, &UavTeamDef::base_col), "base cell column")
        .in_range(0, 99);
    f.add("decision_seconds", nested(&UavTeamConfig::def, &UavTeamDef::decision_seconds),
          "s of flight per decision")
        .greater_than(0);
    f.add("max_decisions", nested(&UavTeamConfig::def, &UavTeamDef::max_decisions),
          "decisions per episode")
        .in_range(1, 1e7);
    f.add("physics_dt", nested(&UavTeamConfig::def, &UavTeamDef::physics_dt), "s, physics step")
        .in_range(1e-4, 0.05);
    f.add("age_weight", nested(&UavTeamConfig::def, &UavTeamDef::age_weight),
          "reward weight of the mean cell age")
        .at_least(0);
    f.add("energy_weight", nested(&UavTeamConfig::def, &UavTeamDef::energy_weight),
          "reward weight of the energy drawn")
        .at_least(0);
    f.add("crash_penalty", nested(&UavTeamConfig::def, &UavTeamDef::crash_penalty),
          "paid once when a crash ends the episode")
        .at_least(0);
    f.add("comm_range", nested(&UavTeamConfig::def, &UavTeamDef::comm_range),
          "m; 0 is off, else vehicles must link to base")
        .at_least(0);
    f.add("comm_penalty", nested(&UavTeamConfig::def, &UavTeamDef::comm_penalty),
          "per decision and unlinked vehicle")
        .at_least(0);
    f.add("start_jitter", nested(&UavTeamConfig::def, &UavTeamDef::start_jitter),
          "m, uniform offset of the starts")
        .at_least(0);
    f.check([](const UavTeamConfig& c, const Params& p) {
      const UavTeamDef& d = c.def;
      if (d.base_row >= d.rows) p.fail("base_row", "outside the area's rows");
      if (d.base_col >= d.cols) p.fail("base_col", "outside the area's columns");
    });
    return f;
  }();
  return fields;
}

std::unique_ptr<Environment> build_uav_team(const UavTeamConfig& config, const Params& p) {
  UavTeamDef d = config.def;
  try {
    d.vehicles = load_vehicle_file(config.vehicles);
  } catch (const InputError& e) {
    throw InputError(
        e.where(), e.key(),
        e.message() + " (vehicles named at " + p.find("vehicles")->where.to_string() + ")");
  }
  d.team.clear();
  const std::string& team = config.team;
  std::size_t start = 0;
  while (start <= team.size()) {
    const std::size_t end = std::min(team.find(',', start), team.size());
    std::string name = team.substr(start, end - start);
    name.erase(0, name.find_first_not_of(' '));
    name.erase(name.find_last_not_of(' ') + 1);
    if (!VehicleKindRegistry::global().find(name)) {
      p.fail("team", "unknown vehicle type '" + name + "'; expected " +
                         join_alternatives(VehicleKindRegistry::global().names()));
    }
    d.team.push_back(name);
    start = end + 1;
  }
  if (d.team.size() > 8) p.fail("team", "at most 8 vehicles");
  if (d.team.size() > 1 && d.altitude_step < 5) {
    p.fail("altitude_step", "vehicles closer than 5 m in altitude would collide at the base");
  }
  try {
    return std::make_unique<UavTeam>(std::make_shared<const UavTeamModel>(d));
  } catch (const std::invalid_argument& e) {
    p.fail("decision_seconds", e.what());
  }
}

[[maybe_unused]] const bool registered =
    EnvironmentRegistry::global().add(EnvironmentRegistry::component(
        "uav_team", "persistent surveillance by a UAV team in the ODE rigid-body world",
        uav_team_fields(), &build_uav_team));

}  // namespace
}  // namespace marl::sim
