#include "sim/uav_team.hpp"

#include <algorithm>
#include <cmath>
#include <limits>
#include <stdexcept>

#include "core/error.hpp"
#include "core/registry.hpp"
#include "core/schema.hpp"
#include "core/text.hpp"
#include "sim/attitude.hpp"
#include "sim/vehicle_file.hpp"

namespace marl::sim {

namespace {

// A bounding box of no cells (rows and columns lo > hi).
constexpr std::array<int, 4> kNoBox{0, -1, 0, -1};

// A whole number of `step`-long steps in `span`, or 0.
int whole_steps(double span, double step) {
  const double steps = span / step;
  if (steps < 1 || std::abs(steps - std::round(steps)) > 1e-9 * steps) return 0;
  return static_cast<int>(std::round(steps));
}

// The probability of at least one event of a Poisson process of `per_hour` in `seconds`.
double failure_probability(double per_hour, double seconds) {
  return -std::expm1(-per_hour * seconds / 3600);
}

}  // namespace

UavTeamModel::UavTeamModel(UavTeamDef def) : def_(std::move(def)) {
  if (def_.team.empty()) throw std::invalid_argument("the team needs at least one vehicle");
  if (def_.rows < 1 || def_.cols < 1) throw std::invalid_argument("the area needs cells");
  if (def_.base_row < 0 || def_.base_row >= def_.rows || def_.base_col < 0 ||
      def_.base_col >= def_.cols) {
    throw std::invalid_argument("the base cell is outside the area");
  }
  team_ = std::make_shared<TeamModel>();
  for (const std::string& kind : def_.team) {
    const auto it = def_.vehicles.find(kind);
    if (it == def_.vehicles.end()) throw std::invalid_argument("no model of kind '" + kind + "'");
    team_->vehicles.push_back(it->second);
  }
  if (def_.patrol == PatrolRoute::Cycle && !closed_route_fits(def_.rows, def_.cols)) {
    throw std::invalid_argument(
        "a closed patrol route needs at least 2 x 2 cells and an even number of rows or columns");
  }
  if (def_.physics_dt != 0 && !(def_.physics_dt >= 1e-4)) {
    throw std::invalid_argument("physics_dt is 0 (each vehicle kind's own) or at least 1e-4 s");
  }
  // One step for the team, or each kind's own on a world stepping at the smallest of them.
  double dt = def_.physics_dt;
  if (dt == 0) {
    dt = team_->vehicles.front()->physics_dt;
    for (const VehicleModel& v : team_->vehicles) dt = std::min(dt, v->physics_dt);
    for (const VehicleModel& v : team_->vehicles) {
      const int span = whole_steps(v->physics_dt, dt);
      if (span == 0) {
        throw std::invalid_argument(
            "the physics step of " + v->kind() + " (" + format_real(v->physics_dt) +
            " s) is not a whole number of the team's smallest (" + format_real(dt) + " s)");
      }
      team_->vehicle_steps.push_back(span);
    }
    if (std::all_of(team_->vehicle_steps.begin(), team_->vehicle_steps.end(),
                    [](int k) { return k == 1; })) {
      team_->vehicle_steps.clear();
    }
  }
  team_->physics_dt = dt;
  steps_per_decision_ = whole_steps(def_.decision_seconds, dt);
  if (steps_per_decision_ == 0) {
    throw std::invalid_argument("decision_seconds must be a whole number of physics steps");
  }
  for (int span : team_->vehicle_steps) {
    if (steps_per_decision_ % span != 0) {
      throw std::invalid_argument(
          "decision_seconds must be a whole number of every vehicle kind's physics step");
    }
  }
  steps_per_exchange_ = whole_steps(def_.comm_period, dt);
  if (steps_per_exchange_ == 0 || steps_per_decision_ % steps_per_exchange_ != 0) {
    throw std::invalid_argument("decision_seconds must be a whole number of comm periods");
  }
  if (def_.map_channels.empty()) throw std::invalid_argument("a map needs at least one channel");
  if (def_.map_height < 1 || def_.map_height > kMaxMapSide || def_.map_width < 1 ||
      def_.map_width > kMaxMapSide) {
    throw std::invalid_argument("a map is 1 to " + std::to_string(kMaxMapSide) + " pixels a side");
  }
  sensor_failure_ = failure_probability(def_.sensor_failure_rate, def_.decision_seconds);
  actuator_failure_ = failure_probability(def_.actuator_failure_rate, def_.decision_seconds);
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

bool closed_route_fits(int rows, int cols) {
  return rows >= 2 && cols >= 2 && (rows % 2 == 0 || cols % 2 == 0);
}

std::vector<int> patrol_route(const UavTeamDef& d) {
  std::vector<int> route;
  if (d.patrol == PatrolRoute::Boustrophedon) {
    for (int r = 0; r < d.rows; ++r) {
      for (int k = 0; k < d.cols; ++k)
        route.push_back(r * d.cols + (r % 2 == 0 ? k : d.cols - 1 - k));
    }
    return route;
  }
  // Along rows when their number is even (the last one then runs west, next to column 0), else
  // along columns (the same route with rows and columns swapped).
  const bool by_rows = d.rows % 2 == 0;
  const int lines = by_rows ? d.rows : d.cols, length = by_rows ? d.cols : d.rows;
  const auto at = [&](int line, int k) { return by_rows ? line * d.cols + k : k * d.cols + line; };
  for (int k = 0; k < length; ++k) route.push_back(at(0, k));
  for (int line = 1; line < lines; ++line) {
    for (int j = 1; j < length; ++j) route.push_back(at(line, line % 2 == 1 ? length - j : j));
  }
  for (int line = lines - 1; line >= 1; --line) route.push_back(at(line, 0));
  return route;
}

UavTeam::UavTeam(std::shared_ptr<const UavTeamModel> model)
    : model_(std::move(model)), world_(model_->team()), gusts_(model_->def().wind, world_.size()) {
  const auto n = static_cast<std::size_t>(world_.size());
  const auto cells = static_cast<std::size_t>(model_->num_cells());
  air_.assign(n, model_->def().wind.mean());
  goals_.resize(n);
  linked_.assign(n, 1);
  sensor_ok_.assign(n, 1);
  actuator_ok_.assign(n, 1);
  component_.assign(n, 0);
  route_index_.assign(n, 0);
  refuelling_.assign(n, 0);
  trails_.resize(n);
  seen_.assign(cells, 0);
  belief_seen_.assign(n * cells, 0);
  age_of_steps_.assign(1, 0.0);
  view_box_.assign(n, kNoBox);
  sensed_at_.assign(n, Vec3::Zero());
  sensed_margin_.assign(n, 0.0);
  sensed_valid_.assign(n, 0);
  sighted_.resize(n);
  in_view_.assign(n * cells, 0);
  detected_.assign(n * cells, 0);
  refreshed_.assign(n, 0.0);
  credit_.assign(n, 0.0);
  linked_decisions_.assign(n, 0);
  route_ = patrol_route(model_->def());
}

std::vector<int> UavTeam::observation_shape(int) const {
  const UavTeamDef& d = model_->def();
  if (d.observation == ObservationKind::Map) {
    return {static_cast<int>(d.map_channels.size()), d.map_height, d.map_width};
  }
  return {kVehicleFeatures + 4 * (num_agents() - 1) + 9 + (d.has_failures() ? 2 : 0)};
}

std::vector<int> UavTeam::state_shape() const {
  const UavTeamDef& d = model_->def();
  if (d.observation == ObservationKind::Map) {
    return {num_agents() * static_cast<int>(d.map_channels.size()), d.map_height, d.map_width};
  }
  return {kVehicleFeatures * num_agents() + model_->num_cells() +
          (model_->def().has_failures() ? 2 * num_agents() : 0)};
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
  gusts_.reset(rng);
  for (std::size_t i = 0; i < n; ++i)
    trails_[i].assign(1, world_.body(static_cast<int>(i)).position);
  tick_ = 0;
  std::fill(seen_.begin(), seen_.end(), 0);
  std::fill(belief_seen_.begin(), belief_seen_.end(), 0);
  std::fill(view_box_.begin(), view_box_.end(), kNoBox);
  std::fill(sensed_valid_.begin(), sensed_valid_.end(), std::uint8_t{0});
  std::fill(in_view_.begin(), in_view_.end(), std::uint8_t{0});
  std::fill(detected_.begin(), detected_.end(), std::uint8_t{0});
  std::fill(sensor_ok_.begin(), sensor_ok_.end(), std::uint8_t{1});
  std::fill(actuator_ok_.begin(), actuator_ok_.end(), std::uint8_t{1});
  messages_sent_ = messages_lost_ = passes_ = detections_ = 0;
  decisions_ = 0;
  episode_mean_age_sum_ = episode_max_age_ = 0;
  std::fill(linked_decisions_.begin(), linked_decisions_.end(), 0);
  done_ = false;
  sense(false, rng);
  exchange(rng);
}

void UavTeam::end_passes_outside(int i, std::array<int, 4> box) {
  const auto [row_lo, row_hi, col_lo, col_hi] = view_box_[static_cast<std::size_t>(i)];
  std::uint8_t* in_view = in_view_.data() + static_cast<std::size_t>(i) * seen_.size();
  for (int row = row_lo; row <= row_hi; ++row) {
    for (int col = col_lo; col <= col_hi; ++col) {
      if (row < box[0] || row > box[1] || col < box[2] || col > box[3]) in_view[cell(row, col)] = 0;
    }
  }
  view_box_[static_cast<std::size_t>(i)] = box;
}

// Ages grow by one physics step; then each working sensor resets, in the truth and in its own
// belief, the cells of its footprint that it detected on their current pass. A pass begins when
// a cell's centre enters the footprint and is detected with detection_probability, drawn once
// for the pass (a sensor that misses a cell keeps missing it until the cell leaves the
// footprint).
void UavTeam::sense(bool advance, Rng& rng) {
  const UavTeamDef& d = model_->def();
  const std::size_t cells = seen_.size();
  if (advance) {
    ++tick_;
    if (age_of_steps_.size() <= static_cast<std::size_t>(tick_)) {
      age_of_steps_.push_back(age_of_steps_.back() + model_->physics_dt());
    }
  }
  const double r2 = d.sensor_radius * d.sensor_radius;
  const bool certain = d.detection_probability >= 1;
  for (int i = 0; i < world_.size(); ++i) {
    std::uint8_t* in_view = in_view_.data() + static_cast<std::size_t>(i) * cells;
    std::uint8_t* detected = detected_.data() + static_cast<std::size_t>(i) * cells;
    long long* belief = belief_seen_.data() + static_cast<std::size_t>(i) * cells;
    const auto ui = static_cast<std::size_t>(i);
    if (world_.crash(i) != Crash::None || !sensor_ok_[ui]) {
      end_passes_outside(i, kNoBox);
      sensed_valid_[ui] = 0;
      continue;
    }
    const Vec3& p = world_.body(i).position;
    std::vector<int>& sighted = sighted_[ui];
    double& refreshed = refreshed_[ui];
    const double moved_squared = (p.head<2>() - sensed_at_[ui].head<2>()).squaredNorm();
    if (sensed_valid_[ui] && moved_squared < sensed_margin_[ui] * sensed_margin_[ui]) {
      for (int c : sighted) {
        long long& seen = seen_[static_cast<std::size_t>(c)];
        refreshed += age_since(seen);
        seen = belief[c] = tick_;
      }
      continue;
    }
    sensed_at_[ui] = p;
    sensed_valid_[ui] = 1;
    sighted.clear();
    // Only the cells whose centres can fall in the footprint: those of its bounding box.
    const auto span = [&](double centre, int count) {
      const int lo = static_cast<int>(std::ceil((centre - d.sensor_radius) / d.cell_size - 0.5));
      const int hi = static_cast<int>(std::floor((centre + d.sensor_radius) / d.cell_size - 0.5));
      // One cell of slack either way: the distance test below decides, not the rounding here.
      return std::pair{std::max(lo - 1, 0), std::min(hi + 1, count - 1)};
    };
    const auto [row_lo, row_hi] = span(p.y(), d.rows);
    const auto [col_lo, col_hi] = span(p.x(), d.cols);
    // Cells that left the footprint end their pass.
    end_passes_outside(i, {row_lo, row_hi, col_lo, col_hi});
    // The cells outside the box are more than a cell beyond the footprint, so within a cell's
    // move only the box's cells can cross its edge, each no sooner than its centre's distance
    // from the edge. The guard, far above the rounding of the test below (about 1e-10 m here),
    // keeps every centre the far side of the edge it was on.
    double margin = d.cell_size;
    for (int row = row_lo; row <= row_hi; ++row) {
      for (int col = col_lo; col <= col_hi; ++col) {
        const std::size_t c = cell(row, col);
        const Vec3 centre = model_->cell_centre(row, col);
        const double dx = centre.x() - p.x(), dy = centre.y() - p.y();
        margin = std::min(margin, std::abs(std::sqrt(dx * dx + dy * dy) - d.sensor_radius));
        if (dx * dx + dy * dy > r2) {
          in_view[c] = 0;
          continue;
        }
        if (!in_view[c]) {
          in_view[c] = 1;
          detected[c] = certain || rng.bernoulli(d.detection_probability);
          ++passes_;
          detections_ += detected[c];
        }
        if (detected[c]) {
          refreshed += age_since(seen_[c]);
          seen_[c] = belief[c] = tick_;
          sighted.push_back(static_cast<int>(c));
        }
      }
    }
    sensed_margin_[ui] = std::max(0.0, margin - 1e-6);
  }
}

// One exchange: the graph of the vehicles and the base (node n) with an edge wherever two are
// in range (every pair with unlimited communication), each edge lost with comm_drop; every
// connected group's beliefs become their elementwise minimum, so relays pass maps on.
void UavTeam::exchange(Rng& rng) {
  const UavTeamDef& d = model_->def();
  const int n = world_.size();
  const bool unlimited = d.communication == Communication::Unlimited;
  std::vector<int> parent(static_cast<std::size_t>(n + 1));
  for (int k = 0; k <= n; ++k) parent[static_cast<std::size_t>(k)] = k;
  const auto root = [&](int k) {
    while (parent[static_cast<std::size_t>(k)] != k) {
      k = parent[static_cast<std::size_t>(k)] =
          parent[static_cast<std::size_t>(parent[static_cast<std::size_t>(k)])];
    }
    return k;
  };
  const Vec3 base = model_->team()->base;
  const auto alive = [&](int k) { return k == n || world_.crash(k) == Crash::None; };
  const auto position = [&](int k) { return k == n ? base : world_.body(k).position; };
  for (int a = 0; a <= n; ++a) {
    for (int b = a + 1; b <= n; ++b) {
      if (!alive(a) || !alive(b)) continue;
      if (!unlimited && (position(a) - position(b)).norm() > d.comm_range) continue;
      ++messages_sent_;
      if (d.comm_drop > 0 && rng.bernoulli(d.comm_drop)) {
        ++messages_lost_;
        continue;
      }
      parent[static_cast<std::size_t>(root(a))] = root(b);
    }
  }
  const std::size_t cells = seen_.size();
  std::vector<long long>& merged = merged_;
  merged.resize(cells);
  for (int i = 0; i < n; ++i) {
    const auto ui = static_cast<std::size_t>(i);
    component_[ui] = root(i);
    linked_[ui] = root(i) == root(n);
  }
  for (int g = 0; g <= n; ++g) {
    // The least age is the latest sighting.
    std::fill(merged.begin(), merged.end(), std::numeric_limits<long long>::min());
    int members = 0;
    for (int i = 0; i < n; ++i) {
      if (component_[static_cast<std::size_t>(i)] != g) continue;
      ++members;
      const long long* belief = belief_seen_.data() + static_cast<std::size_t>(i) * cells;
      for (std::size_t c = 0; c < cells; ++c) merged[c] = std::max(merged[c], belief[c]);
    }
    if (members < 2) continue;
    for (int i = 0; i < n; ++i) {
      if (component_[static_cast<std::size_t>(i)] != g) continue;
      std::copy(
          merged.begin(), merged.end(),
          belief_seen_.begin() + static_cast<std::ptrdiff_t>(static_cast<std::size_t>(i) * cells));
    }
  }
}

// Once per decision: each working part fails with its per-decision probability; then a vehicle
// at the base is repaired (both parts), so it leaves the base whole.
void UavTeam::fail_and_repair(Rng& rng) {
  if (!model_->def().has_failures()) return;
  for (int i = 0; i < world_.size(); ++i) {
    const auto ui = static_cast<std::size_t>(i);
    if (sensor_ok_[ui] && model_->sensor_failure_per_decision() > 0 &&
        rng.bernoulli(model_->sensor_failure_per_decision())) {
      sensor_ok_[ui] = 0;
    }
    if (actuator_ok_[ui] && model_->actuator_failure_per_decision() > 0 &&
        rng.bernoulli(model_->actuator_failure_per_decision())) {
      actuator_ok_[ui] = 0;
    }
    if (world_.at_base(i)) sensor_ok_[ui] = actuator_ok_[ui] = 1;
  }
}

void UavTeam::action_mask(int agent, std::span<std::uint8_t> mask) const {
  if (actuator_ok(agent)) {
    std::fill(mask.begin(), mask.end(), std::uint8_t{1});
    return;
  }
  std::fill(mask.begin(), mask.end(), std::uint8_t{0});
  mask[kBase] = 1;
  if (world_.at_base(agent)) mask[kLoiter] = 1;
}

StepStatus UavTeam::step(std::span<const int> joint_action, std::span<double> rewards, Rng& rng) {
  if (done_) throw std::logic_error("UavTeam::step called on a finished episode; call reset()");
  const UavTeamDef& d = model_->def();
  const int n = world_.size();
  for (int i = 0; i < n; ++i) {
    int a = joint_action[static_cast<std::size_t>(i)];
    if (a < 0 || a >= kNumActions) {
      throw std::out_of_range("UavTeam action " + std::to_string(a) + " out of range");
    }
    // A failed actuator flies home whatever is asked of it.
    if (!actuator_ok(i) && !(a == kLoiter && world_.at_base(i))) a = kBase;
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
  std::fill(refreshed_.begin(), refreshed_.end(), 0.0);
  std::vector<double> used_before(static_cast<std::size_t>(n));
  for (int i = 0; i < n; ++i) used_before[static_cast<std::size_t>(i)] = world_.energy_used(i);
  const double dt = model_->physics_dt();
  const bool windy = d.wind.speed > 0 || d.wind.has_gusts();
  for (int k = 0; k < model_->physics_steps_per_decision() && !world_.any_crash(); ++k) {
    if (windy) {
      for (int i = 0; i < n; ++i) air_[static_cast<std::size_t>(i)] = gusts_.wind(i);
      world_.step(goals_, air_);
      gusts_.step(dt, rng);
    } else {
      world_.step(goals_);
    }
    sense(true, rng);
    if ((k + 1) % model_->physics_steps_per_exchange() == 0) exchange(rng);
    // fmod(t, 1) for t >= 0 is exactly t - floor(t), and a fraction of the libm call's cost.
    const double t = world_.time() + 0.5 * dt;
    if (t - std::floor(t) < dt) {
      for (int i = 0; i < n; ++i) {
        auto& trail = trails_[static_cast<std::size_t>(i)];
        trail.push_back(world_.body(i).position);
        if (trail.size() > 60) trail.pop_front();
      }
    }
    if (observer_) observer_(*this);
  }
  fail_and_repair(rng);
  ++decisions_;

  double age_sum = 0, age_max = 0;
  for (long long t : seen_) {
    const double age = age_since(t);
    age_sum += age;
    age_max = std::max(age_max, age);
  }
  const double mean_age = age_sum / (static_cast<double>(seen_.size()) * d.decision_seconds);
  episode_mean_age_sum_ += age_sum / static_cast<double>(seen_.size());
  episode_max_age_ = std::max(episode_max_age_, age_max);
  for (int i = 0; i < n; ++i)
    linked_decisions_[static_cast<std::size_t>(i)] += linked_[static_cast<std::size_t>(i)];
  // Each vehicle's energy drawn, as a fraction of its capacity (the reward's and the credit's).
  std::vector<double> drawn(static_cast<std::size_t>(n));
  double energy = 0;
  int unlinked = 0, crashes = 0;
  for (int i = 0; i < n; ++i) {
    const auto ui = static_cast<std::size_t>(i);
    drawn[ui] =
        (world_.energy_used(i) - used_before[ui]) / model_->team()->vehicles[ui]->energy_capacity;
    energy += drawn[ui];
    unlinked += linked_[ui] ? 0 : 1;
    crashes += world_.crash(i) != Crash::None ? 1 : 0;
  }
  const bool crashed = world_.any_crash();
  const double comm_penalty = d.communication == Communication::Range ? d.comm_penalty : 0.0;
  const double team = -d.age_weight * mean_age - d.energy_weight * energy -
                      comm_penalty * unlinked - (crashed ? d.crash_penalty : 0.0);
  for (double& r : rewards) r = team / n;

  // Each vehicle's credit: a second of age reset now lowers this reward and every later one
  // (until the cell is next seen, when that sighting is credited with less).
  const double horizon = d.credit_horizon > 0
                             ? d.credit_horizon
                             : static_cast<double>(d.max_decisions - decisions_ + 1);
  const double per_second =
      d.age_weight * horizon / (static_cast<double>(seen_.size()) * d.decision_seconds);
  for (int i = 0; i < n; ++i) {
    const auto ui = static_cast<std::size_t>(i);
    credit_[ui] = per_second * refreshed_[ui] - d.energy_weight * drawn[ui] -
                  (linked_[ui] ? 0.0 : comm_penalty) -
                  (world_.crash(i) != Crash::None ? d.crash_penalty / crashes : 0.0);
  }
  StepStatus status;
  status.terminated = crashed;
  status.truncated = !crashed && decisions_ >= d.max_decisions;
  done_ = status.terminated || status.truncated;
  return status;
}

std::vector<std::string> UavTeam::episode_metric_names() const {
  std::vector<std::string> names = {"mean_age", "max_age", "coverage", "crashes"};
  for (int i = 0; i < num_agents(); ++i) names.push_back("energy_agent" + std::to_string(i));
  for (int i = 0; i < num_agents(); ++i) names.push_back("linked_agent" + std::to_string(i));
  return names;
}

void UavTeam::episode_metrics(std::span<double> out) const {
  const double decisions =
      decisions_ > 0 ? static_cast<double>(decisions_) : std::numeric_limits<double>::quiet_NaN();
  std::size_t k = 0;
  out[k++] = episode_mean_age_sum_ / decisions;
  out[k++] = episode_max_age_;
  // A cell last seen at tick 0 was only under a vehicle at the start.
  out[k++] = static_cast<double>(
                 std::count_if(seen_.begin(), seen_.end(), [](long long t) { return t > 0; })) /
             static_cast<double>(seen_.size());
  int crashes = 0;
  for (int i = 0; i < num_agents(); ++i) crashes += world_.crash(i) != Crash::None ? 1 : 0;
  out[k++] = crashes;
  for (int i = 0; i < num_agents(); ++i) {
    out[k++] = world_.energy_used(i) /
               model_->team()->vehicles[static_cast<std::size_t>(i)]->energy_capacity;
  }
  for (int i = 0; i < num_agents(); ++i) {
    out[k++] = linked_decisions_[static_cast<std::size_t>(i)] / decisions;
  }
}

void UavTeam::credit(std::span<double> out) const {
  std::copy(credit_.begin(), credit_.end(), out.begin());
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
  const UavTeamDef& d = model_->def();
  if (d.observation == ObservationKind::Map) {
    const auto size = d.map_channels.size() * static_cast<std::size_t>(d.map_height * d.map_width);
    for (int i = 0; i < n; ++i)
      observe_map(i, true, out.subspan(static_cast<std::size_t>(i) * size, size));
    return;
  }
  for (int i = 0; i < n; ++i) vehicle_features(i, out.data() + i * kVehicleFeatures);
  const double scale = age_scale();
  std::size_t k = static_cast<std::size_t>(n * kVehicleFeatures);
  for (long long t : seen_) out[k++] = static_cast<float>(age_since(t) / scale);
  if (!model_->def().has_failures()) return;
  for (int i = 0; i < n; ++i) {
    out[k++] = actuator_ok(i) ? 1.0f : 0.0f;
    out[k++] = sensor_ok(i) ? 1.0f : 0.0f;
  }
}

void UavTeam::observe(int agent, std::span<float> out) const {
  const UavTeamDef& d = model_->def();
  if (d.observation == ObservationKind::Map) {
    observe_map(agent, false, out);
    return;
  }
  vehicle_features(agent, out.data());
  std::size_t k = kVehicleFeatures;
  const double extent = d.cell_size * std::max(d.rows, d.cols);
  const Vec3& own = world_.body(agent).position;
  for (int j = 0; j < world_.size(); ++j) {
    if (j == agent) continue;
    const Vec3 rel = world_.body(j).position - own;
    const bool heard = hears(agent, j);
    out[k++] = heard ? 1.0f : 0.0f;
    out[k++] = heard ? static_cast<float>(rel.x() / extent) : 0.0f;
    out[k++] = heard ? static_cast<float>(rel.y() / extent) : 0.0f;
    out[k++] = heard ? static_cast<float>(world_.energy_fraction(j)) : 0.0f;
  }
  const auto [row, col] = model_->cell_of(own);
  const double scale = age_scale();
  for (int dr = -1; dr <= 1; ++dr) {
    for (int dc = -1; dc <= 1; ++dc) {
      const int r = row + dr, c = col + dc;
      out[k++] = r < 0 || r >= d.rows || c < 0 || c >= d.cols
                     ? -1.0f
                     : static_cast<float>(belief(agent, r, c) / scale);
    }
  }
  if (d.has_failures()) {
    out[k++] = actuator_ok(agent) ? 1.0f : 0.0f;
    out[k++] = sensor_ok(agent) ? 1.0f : 0.0f;
  }
}

// The egocentric map, straight from the state: pixel (h, w) covers the square of side
// 2 map_radius / map_width (by 2 map_radius / map_height) whose centre is
// (x + (w + 1/2 - W/2) s_x, y + (h + 1/2 - H/2) s_y) for the vehicle at (x, y).
void UavTeam::observe_map(int agent, bool truth, std::span<float> out) const {
  const UavTeamDef& d = model_->def();
  const int height = d.map_height, width = d.map_width;
  const auto plane_size = static_cast<std::size_t>(height * width);
  const Vec3& own = world_.body(agent).position;
  const double sx = 2 * d.map_radius / width, sy = 2 * d.map_radius / height;
  const double x0 = own.x() + (0.5 - 0.5 * width) * sx, y0 = own.y() + (0.5 - 0.5 * height) * sy;
  // The cell column under each pixel column and the cell row under each pixel row (-1 outside).
  std::array<int, UavTeamModel::kMaxMapSide> col_of{}, row_of{};
  for (int w = 0; w < width; ++w) {
    const double x = x0 + w * sx;
    const int c = static_cast<int>(std::floor(x / d.cell_size));
    col_of[static_cast<std::size_t>(w)] = x < 0 || c >= d.cols ? -1 : c;
  }
  for (int h = 0; h < height; ++h) {
    const double y = y0 + h * sy;
    const int r = static_cast<int>(std::floor(y / d.cell_size));
    row_of[static_cast<std::size_t>(h)] = y < 0 || r >= d.rows ? -1 : r;
  }
  const double scale = age_scale();
  const Vec3 base = model_->team()->base;
  const double base_r2 = model_->team()->base_radius * model_->team()->base_radius;
  float* plane = out.data();
  for (MapChannel channel : d.map_channels) {
    switch (channel) {
      case MapChannel::Ages:
        for (int h = 0; h < height; ++h) {
          const int r = row_of[static_cast<std::size_t>(h)];
          for (int w = 0; w < width; ++w) {
            const int c = col_of[static_cast<std::size_t>(w)];
            const double a = r < 0 || c < 0 ? 0.0 : truth ? age(r, c) : belief(agent, r, c);
            plane[h * width + w] = static_cast<float>(a / scale);
          }
        }
        break;
      case MapChannel::Outside:
        for (int h = 0; h < height; ++h) {
          for (int w = 0; w < width; ++w) {
            plane[h * width + w] =
                row_of[static_cast<std::size_t>(h)] < 0 || col_of[static_cast<std::size_t>(w)] < 0
                    ? 1.0f
                    : 0.0f;
          }
        }
        break;
      case MapChannel::Base:
        for (int h = 0; h < height; ++h) {
          const double dy = y0 + h * sy - base.y();
          for (int w = 0; w < width; ++w) {
            const double dx = x0 + w * sx - base.x();
            plane[h * width + w] = dx * dx + dy * dy <= base_r2 ? 1.0f : 0.0f;
          }
        }
        break;
      case MapChannel::Teammates:
        std::fill(plane, plane + plane_size, 0.0f);
        for (int j = 0; j < world_.size(); ++j) {
          if (j == agent || !(truth || hears(agent, j))) continue;
          const Vec3& p = world_.body(j).position;
          const int w = static_cast<int>(std::floor((p.x() - own.x()) / sx + 0.5 * width));
          const int h = static_cast<int>(std::floor((p.y() - own.y()) / sy + 0.5 * height));
          if (w >= 0 && w < width && h >= 0 && h < height) plane[h * width + w] = 1.0f;
        }
        break;
      case MapChannel::Energy:
        std::fill(plane, plane + plane_size, static_cast<float>(world_.energy_fraction(agent)));
        break;
      case MapChannel::Health:
        std::fill(plane, plane + plane_size,
                  0.5f * static_cast<float>(actuator_ok(agent) + sensor_ok(agent)));
        break;
    }
    plane += plane_size;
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
    if (refuelling_[ui] || !sensor_ok(i) || !actuator_ok(i)) {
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
  std::string map_channels = "ages,teammates,base,outside,energy";
  UavTeamDef def;
};

const ChoiceNames<MapChannel>& map_channel_names() {
  static const ChoiceNames<MapChannel> names = {
      {"ages", MapChannel::Ages},     {"teammates", MapChannel::Teammates},
      {"base", MapChannel::Base},     {"outside", MapChannel::Outside},
      {"energy", MapChannel::Energy}, {"health", MapChannel::Health}};
  return names;
}

// The names of a comma-separated list, spaces around each trimmed.
std::vector<std::string> split_list(const std::string& text) {
  std::vector<std::string> names;
  std::size_t start = 0;
  while (start <= text.size()) {
    const std::size_t end = std::min(text.find(',', start), text.size());
    std::string name = text.substr(start, end - start);
    name.erase(0, name.find_first_not_of(' '));
    name.erase(name.find_last_not_of(' ') + 1);
    names.push_back(name);
    start = end + 1;
  }
  return names;
}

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
    f.add("physics_dt", nested(&UavTeamConfig::def, &UavTeamDef::physics_dt),
          "s, every vehicle's physics step; 0: each kind's own (physics_dt in the vehicle file: "
          "0.05 for the rotorcraft, 0.01 for the fixed-wing)")
        .in_range(0, 0.05);
    f.add("age_weight", nested(&UavTeamConfig::def, &UavTeamDef::age_weight),
          "reward weight of the mean cell age")
        .at_least(0);
    f.add("energy_weight", nested(&UavTeamConfig::def, &UavTeamDef::energy_weight),
          "reward weight of the energy drawn")
        .at_least(0);
    f.add("crash_penalty", nested(&UavTeamConfig::def, &UavTeamDef::crash_penalty),
          "paid once when a crash ends the episode")
        .at_least(0);
    f.add("credit_horizon", nested(&UavTeamConfig::def, &UavTeamDef::credit_horizon),
          "decisions a vehicle's credit counts each second of age it reset for (learners with "
          "credit: true); 0: the decisions left, so the credits sum to the team return plus a "
          "constant")
        .in_range(0, 1e6);
    f.choice("communication", nested(&UavTeamConfig::def, &UavTeamDef::communication),
             {{"unlimited", Communication::Unlimited}, {"range", Communication::Range}},
             "unlimited: all hear all; range: links within comm_range, relayed");
    f.add("comm_range", nested(&UavTeamConfig::def, &UavTeamDef::comm_range),
          "m, link range with communication: range (0: no links)")
        .at_least(0);
    f.add("comm_drop", nested(&UavTeamConfig::def, &UavTeamDef::comm_drop),
          "probability one exchange over one link is lost")
        .in_range(0, 1);
    f.add("comm_period", nested(&UavTeamConfig::def, &UavTeamDef::comm_period),
          "s between exchanges of age maps")
        .greater_than(0);
    f.add("comm_penalty", nested(&UavTeamConfig::def, &UavTeamDef::comm_penalty),
          "per decision and vehicle without a link to base (range)")
        .at_least(0);
    f.add("detection_probability", nested(&UavTeamConfig::def, &UavTeamDef::detection_probability),
          "per pass of a cell through a working footprint")
        .in_range(0, 1);
    f.add("sensor_failure_rate", nested(&UavTeamConfig::def, &UavTeamDef::sensor_failure_rate),
          "per hour of flight; repaired at base")
        .in_range(0, 3.6e6);
    f.add("actuator_failure_rate", nested(&UavTeamConfig::def, &UavTeamDef::actuator_failure_rate),
          "per hour; a failed vehicle can only fly to base")
        .in_range(0, 3.6e6);
    const auto wind = [](double WindDef::*member) {
      return [member](UavTeamConfig& c) -> double& { return c.def.wind.*member; };
    };
    f.add("wind_speed", wind(&WindDef::speed), "m/s, mean wind").in_range(0, 30);
    f.add("wind_direction", wind(&WindDef::direction), "deg clockwise from north, blowing from")
        .in_range(-360, 360);
    f.add("gust_intensity", wind(&WindDef::gust_intensity), "m/s, sd of each horizontal gust axis")
        .in_range(0, 15);
    f.add("gust_vertical_intensity", wind(&WindDef::gust_vertical_intensity),
          "m/s, sd of the vertical gust")
        .in_range(0, 10);
    f.add("gust_time_constant", wind(&WindDef::gust_time_constant),
          "s, correlation time of the gusts")
        .in_range(0.01, 1e4);
    f.choice("observation", nested(&UavTeamConfig::def, &UavTeamDef::observation),
             {{"features", ObservationKind::Features}, {"map", ObservationKind::Map}},
             "features: a vector; map: channels x height x width around the vehicle");
    f.add("map_height", nested(&UavTeamConfig::def, &UavTeamDef::map_height), "pixels")
        .in_range(1, UavTeamModel::kMaxMapSide);
    f.add("map_width", nested(&UavTeamConfig::def, &UavTeamDef::map_width), "pixels")
        .in_range(1, UavTeamModel::kMaxMapSide);
    f.add("map_radius", nested(&UavTeamConfig::def, &UavTeamDef::map_radius),
          "m from the vehicle to each edge of its map")
        .greater_than(0);
    f.add("map_channels", &UavTeamConfig::map_channels,
          "comma-separated planes: ages, teammates, base, outside, energy, health");
    f.choice("patrol", nested(&UavTeamConfig::def, &UavTeamDef::patrol),
             {{"boustrophedon", PatrolRoute::Boustrophedon}, {"cycle", PatrolRoute::Cycle}},
             "the scripted patrol's route: the rows in turn and straight back, or a closed "
             "route through every cell once (needs an even number of rows or columns)");
    f.add("start_jitter", nested(&UavTeamConfig::def, &UavTeamDef::start_jitter),
          "m, uniform offset of the starts")
        .at_least(0);
    f.check([](const UavTeamConfig& c, const Params& p) {
      const UavTeamDef& d = c.def;
      if (d.base_row >= d.rows) p.fail("base_row", "outside the area's rows");
      if (d.base_col >= d.cols) p.fail("base_col", "outside the area's columns");
      if (d.patrol == PatrolRoute::Cycle && !closed_route_fits(d.rows, d.cols)) {
        p.fail("patrol",
               "a closed route through every cell once needs at least 2 x 2 cells and "
               "an even number of rows or columns");
      }
      if (d.communication == Communication::Unlimited && d.comm_range > 0) {
        p.fail("comm_range", "applies only with communication: range");
      }
      const double exchanges = d.decision_seconds / d.comm_period;
      if (std::abs(exchanges - std::round(exchanges)) > 1e-9 * exchanges || exchanges < 1) {
        p.fail("comm_period", "decision_seconds must be a whole number of comm periods");
      }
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
  for (const std::string& name : split_list(config.team)) {
    if (!VehicleKindRegistry::global().find(name)) {
      p.fail("team", "unknown vehicle type '" + name + "'; expected " +
                         join_alternatives(VehicleKindRegistry::global().names()));
    }
    d.team.push_back(name);
  }
  d.map_channels.clear();
  for (const std::string& name : split_list(config.map_channels)) {
    const auto& names = map_channel_names();
    const auto it = std::find_if(names.begin(), names.end(),
                                 [&](const auto& entry) { return entry.first == name; });
    if (it == names.end()) {
      std::vector<std::string> known;
      for (const auto& entry : names) known.push_back(entry.first);
      p.fail("map_channels",
             "unknown channel '" + name + "'; expected " + join_alternatives(known));
    }
    if (std::find(d.map_channels.begin(), d.map_channels.end(), it->second) !=
        d.map_channels.end()) {
      p.fail("map_channels", "channel '" + name + "' listed twice");
    }
    d.map_channels.push_back(it->second);
  }
  if (d.team.size() > 8) p.fail("team", "at most 8 vehicles");
  if (d.team.size() > 1 && d.altitude_step < 5) {
    p.fail("altitude_step", "vehicles closer than 5 m in altitude would collide at the base");
  }
  return environment_on_model<UavTeam, UavTeamModel>(p, "decision_seconds", d);
}

[[maybe_unused]] const bool registered = EnvironmentRegistry::global().add(
    EnvironmentRegistry::component(
        "uav_team", "persistent surveillance by a UAV team in the ODE rigid-body world",
        uav_team_fields(), &build_uav_team)
        .with_traits({{traits::kHeuristicPolicy, ""}}));

}  // namespace
}  // namespace marl::sim
