#pragma once

#include <array>
#include <deque>
#include <memory>
#include <vector>

#include "core/environment.hpp"
#include "sim/world.hpp"

namespace marl::sim {

struct UavTeamDef {
  std::vector<std::string> team{"multirotor", "multirotor"};  // vehicle kinds, one per agent
  VehicleSet vehicles = default_vehicles();                   ///< the model of each kind
  int rows = 3, cols = 3;                                     ///< the surveilled area, in cells
  double cell_size = 150;                                     ///< m; waypoints are the cell centres
  double altitude = 40;       ///< m, agent 0; agent i flies altitude_step higher per index
  double altitude_step = 10;  ///< m: altitude separation keeps the team apart
  double sensor_radius = 80;  ///< m: a cell whose centre is this close (horizontally) is seen
  int base_row = 0, base_col = 0;
  double decision_seconds = 10;  ///< s of flight per decision
  int max_decisions = 60;
  double physics_dt = 0.01;    ///< s
  double age_weight = 1.0;     ///< per decision: - weight * mean cell age, in decisions
  double energy_weight = 1.0;  ///< per decision: - weight * sum of energy drawn / capacity
  double crash_penalty = 50;   ///< once, when a crash ends the episode
  double comm_range = 0;       ///< m; 0 turns the relay requirement off
  double comm_penalty = 0.5;   ///< per decision and vehicle without a link to the base
  double start_jitter = 0;     ///< m, uniform horizontal offset of each start
};

/// The constant mission model: the definition and the team world's model built from it.
class UavTeamModel {
 public:
  explicit UavTeamModel(UavTeamDef def);  ///< throws std::invalid_argument for a bad definition

  const UavTeamDef& def() const { return def_; }
  std::shared_ptr<const TeamModel> team() const { return team_; }
  int num_cells() const { return def_.rows * def_.cols; }
  int physics_steps_per_decision() const { return steps_per_decision_; }
  Vec3 cell_centre(int row, int col) const;
  /// The cell under a horizontal position (clamped into the area).
  std::pair<int, int> cell_of(const Vec3& position) const;
  double flight_altitude(int agent) const;

 private:
  UavTeamDef def_;
  std::shared_ptr<TeamModel> team_;
  int steps_per_decision_ = 1;
};

/// Persistent surveillance by a UAV team over the ODE world (report section 1): every cell's age
/// since it was last seen grows; a vehicle sees the cells within its sensor footprint; the team
/// is rewarded for low ages and pays for energy and crashes. Each agent picks a high-level action
/// per decision (loiter where it is going, fly to the north/south/east/west neighbour of the
/// cell under it, return to base), and its controller flies that for decision_seconds of
/// physics. Energy refills at the base; a crash (ground, collision, empty tank away from base)
/// ends the episode. The only randomness is the start jitter, drawn at reset from the Rng passed.
class UavTeam final : public Environment {
 public:
  enum Action { kLoiter = 0, kNorth, kSouth, kEast, kWest, kBase, kNumActions };
  static constexpr int kVehicleFeatures = 9;

  explicit UavTeam(std::shared_ptr<const UavTeamModel> model);

  const UavTeamModel& model() const { return *model_; }
  const World& world() const { return world_; }
  /// Age of cell (row, col) in seconds since it was last seen.
  double age(int row, int col) const {
    return ages_[static_cast<std::size_t>(row * model_->def().cols + col)];
  }
  const Vec3& waypoint(int agent) const { return goals_[static_cast<std::size_t>(agent)].target; }
  int decisions() const { return decisions_; }
  /// Where vehicle i was over the last minute, one point per second, oldest first (for drawing).
  const std::deque<Vec3>& trail(int agent) const {
    return trails_[static_cast<std::size_t>(agent)];
  }
  /// Whether vehicle i has a link to the base, directly or relayed (always, without comm_range).
  bool linked(int agent) const { return linked_[static_cast<std::size_t>(agent)] != 0; }

  int num_agents() const override { return world_.size(); }
  int num_actions(int) const override { return kNumActions; }
  /// Own state (position, velocity, heading, energy, at base), then per other vehicle: in
  /// communication range, relative position, energy; then the ages of the 3 x 3 cells around
  /// its own (-1 outside the area).
  std::vector<int> observation_shape(int) const override {
    return {kVehicleFeatures + 4 * (num_agents() - 1) + 9};
  }
  /// Every vehicle's state, then every cell's age.
  std::vector<int> state_shape() const override {
    return {kVehicleFeatures * num_agents() + model_->num_cells()};
  }
  void reset(Rng& rng) override;
  StepStatus step(std::span<const int> joint_action, std::span<double> rewards, Rng& rng) override;
  void observe(int agent, std::span<float> out) const override;
  void state(std::span<float> out) const override;
  bool has_heuristic() const override { return true; }
  /// A scripted patrol: each agent follows a boustrophedon route over the cells from its own
  /// offset, and returns to base to refuel below 30% energy until it is full again.
  void heuristic_action(std::span<int> joint_action) override;

 private:
  void vehicle_features(int agent, float* out) const;
  double age_scale() const;
  void observe_cells();
  void update_links();

  std::shared_ptr<const UavTeamModel> model_;
  World world_;
  std::vector<Goal> goals_;
  std::vector<double> ages_;
  std::vector<std::uint8_t> linked_;
  std::vector<int> route_;                ///< cell indices of the patrol route
  std::vector<std::size_t> route_index_;  ///< per agent
  std::vector<std::uint8_t> refuelling_;  ///< per agent, heuristic state
  std::vector<std::deque<Vec3>> trails_;
  int decisions_ = 0;
  bool done_ = true;
};

}  // namespace marl::sim
