#pragma once

#include <array>
#include <deque>
#include <functional>
#include <memory>
#include <vector>

#include "core/environment.hpp"
#include "sim/wind.hpp"
#include "sim/world.hpp"

namespace marl::sim {

/// How the team's messages travel. Unlimited: every vehicle hears every other and the base at
/// every exchange. Range: a link needs two nodes (vehicles or the base) within comm_range of
/// each other, and messages are relayed over any chain of links (multi-hop).
enum class Communication { Unlimited, Range };

/// The scripted patrol's route (UavTeam::heuristic_action). Boustrophedon: the rows in turn,
/// alternately east and west, then straight back from the last cell to the first (a deadhead
/// leg over cells just seen). Cycle: a closed route through every cell once (row 0 east, the
/// other rows alternately west and east over columns 1 on, and back south along column 0), so
/// no leg is wasted; it needs an even number of rows or columns (the columns' way round when
/// the rows are odd).
enum class PatrolRoute { Boustrophedon, Cycle };

/// What a vehicle observes (UavTeam::observation_shape).
enum class ObservationKind { Features, Map };

/// The planes of a map observation, in the order `map_channels` lists them.
enum class MapChannel { Ages, Teammates, Base, Outside, Energy, Health };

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
  /// s, every vehicle's physics step; 0: each kind's own (VehicleParams::physics_dt), the world
  /// stepping at the smallest of them.
  double physics_dt = 0;
  double age_weight = 1.0;     ///< per decision: - weight * mean cell age, in decisions
  double energy_weight = 1.0;  ///< per decision: - weight * sum of energy drawn / capacity
  double crash_penalty = 50;   ///< once, when a crash ends the episode
  /// Decisions over which a vehicle's credit counts the ages it reset (UavTeam::credit); 0: the
  /// decisions left in the episode, which makes the credits add up to the team return plus a
  /// constant.
  double credit_horizon = 0;
  double start_jitter = 0;                          ///< m, uniform horizontal offset of each start
  PatrolRoute patrol = PatrolRoute::Boustrophedon;  ///< the scripted patrol's route

  Communication communication = Communication::Unlimited;
  double comm_range = 0;      ///< m, with Communication::Range (0: no links at all)
  double comm_drop = 0;       ///< probability that one exchange over one link is lost
  double comm_period = 1;     ///< s between exchanges; decision_seconds is a whole number of them
  double comm_penalty = 0.5;  ///< per decision and vehicle without a link to the base (Range)

  double detection_probability = 1;  ///< per pass of a cell through a working sensor's footprint
  double sensor_failure_rate = 0;    ///< per hour of flight; a failed sensor sees nothing
  double actuator_failure_rate = 0;  ///< per hour; a failed actuator can only fly to base
  WindDef wind;                      ///< mean wind and gusts (sim/wind.hpp)

  ObservationKind observation = ObservationKind::Features;
  int map_height = 16, map_width = 16;  ///< pixels of a map observation
  double map_radius = 300;              ///< m from the vehicle to the map's edges
  std::vector<MapChannel> map_channels = {MapChannel::Ages, MapChannel::Teammates, MapChannel::Base,
                                          MapChannel::Outside, MapChannel::Energy};

  bool has_failures() const { return sensor_failure_rate > 0 || actuator_failure_rate > 0; }
};

/// Whether a closed route through every cell once exists on rows x cols cells (PatrolRoute::Cycle).
bool closed_route_fits(int rows, int cols);
/// The cells of the scripted patrol's route (row * cols + col), in order: every cell once.
std::vector<int> patrol_route(const UavTeamDef& def);

/// The constant mission model: the definition and the team world's model built from it.
class UavTeamModel {
 public:
  static constexpr int kMaxMapSide = 256;  ///< pixels
  explicit UavTeamModel(UavTeamDef def);   ///< throws std::invalid_argument for a bad definition

  const UavTeamDef& def() const { return def_; }
  std::shared_ptr<const TeamModel> team() const { return team_; }
  int num_cells() const { return def_.rows * def_.cols; }
  /// s, the world's physics step: physics_dt, or with 0 the smallest of the team's kinds' steps.
  double physics_dt() const { return team_->physics_dt; }
  int physics_steps_per_decision() const { return steps_per_decision_; }
  Vec3 cell_centre(int row, int col) const;
  /// The cell under a horizontal position (clamped into the area).
  std::pair<int, int> cell_of(const Vec3& position) const;
  double flight_altitude(int agent) const;
  int physics_steps_per_exchange() const { return steps_per_exchange_; }
  /// Probability that a working part fails during one decision, from its rate per hour.
  double sensor_failure_per_decision() const { return sensor_failure_; }
  double actuator_failure_per_decision() const { return actuator_failure_; }

 private:
  UavTeamDef def_;
  std::shared_ptr<TeamModel> team_;
  int steps_per_decision_ = 1;
  int steps_per_exchange_ = 1;
  double sensor_failure_ = 0, actuator_failure_ = 0;
};

/// Persistent surveillance by a UAV team over the ODE world (report section 1): every cell's age
/// since it was last seen grows; a vehicle sees the cells within its sensor footprint; the team
/// is rewarded for low ages and pays for energy and crashes. Each agent picks a high-level action
/// per decision (loiter where it is going, fly to the north/south/east/west neighbour of the
/// cell under it, return to base), and its controller flies that for decision_seconds of
/// physics. Energy refills at the base; a crash (ground, collision, empty tank away from base)
/// ends the episode.
///
/// The Dec-POMDP part: each vehicle keeps its own map of cell ages (its belief), reset by its own
/// sensor and merged (elementwise minimum) with the maps of every vehicle it can reach over the
/// links of an exchange, once per comm_period; relays pass maps on within one exchange, and each
/// link of an exchange is lost with probability comm_drop. The reward uses the true ages; the
/// observations use the vehicle's belief and the team-mates it heard at the last exchange. With
/// unlimited communication and no loss the exchange at the end of each decision makes every
/// belief equal to the truth.
///
/// Uncertainty: a cell entering a working sensor's footprint is detected for that pass with
/// detection_probability; sensors and actuators fail at their rates (drawn once per decision);
/// a vehicle with a failed actuator can only fly to base, and a vehicle at base at the end of a
/// decision is repaired; wind and gusts act through the aerodynamic forces. Every draw (start
/// jitter, gusts, detections, message losses, failures) comes from the Rng passed; a model
/// without them draws nothing.
class UavTeam final : public Environment {
 public:
  enum Action { kLoiter = 0, kNorth, kSouth, kEast, kWest, kBase, kNumActions };
  static constexpr int kVehicleFeatures = 9;

  explicit UavTeam(std::shared_ptr<const UavTeamModel> model);

  const UavTeamModel& model() const { return *model_; }
  const World& world() const { return world_; }
  /// Age of cell (row, col) in seconds since any vehicle last saw it (the truth).
  double age(int row, int col) const { return age_since(seen_[cell(row, col)]); }
  /// Age of cell (row, col) in vehicle `agent`'s belief.
  double belief(int agent, int row, int col) const {
    return age_since(belief_seen_[static_cast<std::size_t>(agent) * seen_.size() + cell(row, col)]);
  }
  const Vec3& waypoint(int agent) const { return goals_[static_cast<std::size_t>(agent)].target; }
  int decisions() const { return decisions_; }
  /// Where vehicle i was over the last minute, one point per second, oldest first (for drawing).
  const std::deque<Vec3>& trail(int agent) const {
    return trails_[static_cast<std::size_t>(agent)];
  }
  /// Whether vehicle i reached the base at the last exchange, directly or relayed (always with
  /// unlimited communication and no loss).
  bool linked(int agent) const { return linked_[static_cast<std::size_t>(agent)] != 0; }
  /// Whether vehicle i heard vehicle j at the last exchange (directly or relayed).
  bool hears(int i, int j) const {
    return component_[static_cast<std::size_t>(i)] == component_[static_cast<std::size_t>(j)];
  }
  bool sensor_ok(int agent) const { return sensor_ok_[static_cast<std::size_t>(agent)] != 0; }
  bool actuator_ok(int agent) const { return actuator_ok_[static_cast<std::size_t>(agent)] != 0; }
  /// The air velocity at vehicle i during the last physics step (world frame).
  const Vec3& wind(int agent) const { return air_[static_cast<std::size_t>(agent)]; }
  /// Counts since reset: link exchanges tried and lost, sensor passes begun and detected.
  long long messages_sent() const { return messages_sent_; }
  long long messages_lost() const { return messages_lost_; }
  long long passes() const { return passes_; }
  long long detections() const { return detections_; }
  /// Called after every physics step while set (a recorder's view of the flight between two
  /// decisions); not part of the episode's state, so resets keep it.
  void set_physics_observer(std::function<void(const UavTeam&)> observer) {
    observer_ = std::move(observer);
  }

  int num_agents() const override { return world_.size(); }
  int num_actions(int) const override { return kNumActions; }
  /// Features: own state (position, velocity, heading, energy, at base), then per other vehicle:
  /// heard at the last exchange, relative position, energy; then the believed ages of the 3 x 3
  /// cells around its own (-1 outside the area); with failures on, its actuator and sensor
  /// health last. Map: map_channels x map_height x map_width, centred on the vehicle, north-up
  /// (row 0 is the southern edge), map_radius metres to each edge.
  std::vector<int> observation_shape(int) const override;
  /// Features: every vehicle's state, then every cell's age, then (with failures on) every
  /// vehicle's actuator and sensor health. Map: every vehicle's map stacked along the channels
  /// (vehicle-major), drawn from the true ages and showing every team-mate: what a centralized
  /// learner's convolutional network takes.
  std::vector<int> state_shape() const override;
  void reset(Rng& rng) override;
  StepStatus step(std::span<const int> joint_action, std::span<double> rewards, Rng& rng) override;
  void observe(int agent, std::span<float> out) const override;
  void state(std::span<float> out) const override;
  /// A vehicle with a failed actuator may only fly to base (every other action does the same),
  /// or loiter once there.
  void action_mask(int agent, std::span<std::uint8_t> mask) const override;
  int step_limit() const override { return model_->def().max_decisions; }
  bool has_credit() const override { return true; }
  /// mean_age (s: the mean over the episode's decisions of the mean true cell age at each
  /// decision's end), max_age (s: the largest true cell age at a decision's end), coverage (the
  /// fraction of cells seen after the start), crashes (vehicles), then each vehicle's
  /// energy_agent<i> (energy drawn over the episode, as a fraction of its capacity, refuelling
  /// not subtracted) and linked_agent<i> (the fraction of decisions that ended with it linked
  /// to the base).
  std::vector<std::string> episode_metric_names() const override;
  void episode_metrics(std::span<double> out) const override;
  /// Vehicle i's own part of the step's reward: the seconds of age it reset (every sighting
  /// credited with the age of the cell it found, so the team's sightings add up to the fall in
  /// the mean age they caused), at age_weight / (cells x decision_seconds) per second and
  /// weighted by credit_horizon (by default the decisions left, rewards that a lower age still
  /// raises: summed over the agents and the episode, the credits are the team return plus
  /// age_weight x T (T + 1) / 2, T = max_decisions, when no crash ends it early); less its own
  /// energy, its comm_penalty, and the crash penalty shared by the vehicles that crashed.
  void credit(std::span<double> out) const override;
  bool has_heuristic() const override { return true; }
  /// A scripted patrol: each agent follows the route (UavTeamDef::patrol) over the cells from
  /// its own offset, evenly spaced along it, and returns to base to refuel below 30% energy until
  /// it is full again, or to be repaired after a failure.
  void heuristic_action(std::span<int> joint_action) override;

 private:
  std::size_t cell(int row, int col) const {
    return static_cast<std::size_t>(row * model_->def().cols + col);
  }
  void vehicle_features(int agent, float* out) const;
  /// Vehicle `agent`'s map from its belief and the team-mates it heard, or (truth) from the true
  /// ages and the whole team.
  void observe_map(int agent, bool truth, std::span<float> out) const;
  double age_scale() const;
  /// The age of a cell last seen at physics step `tick`: physics_dt added to 0 once per step
  /// since, as ages grew when they were kept per cell, so every age is the same double.
  double age_since(long long tick) const {
    return age_of_steps_[static_cast<std::size_t>(tick_ - tick)];
  }
  /// One physics step of ageing (advance) and each working sensor's footprint.
  void sense(bool advance, Rng& rng);
  /// Ends the passes of vehicle i's cells outside the rows and columns [lo, hi] (none: lo > hi).
  void end_passes_outside(int i, std::array<int, 4> box);
  void exchange(Rng& rng);
  void fail_and_repair(Rng& rng);

  std::shared_ptr<const UavTeamModel> model_;
  World world_;
  Gusts gusts_;
  std::vector<Vec3> air_;  ///< per vehicle, the wind of the current physics step
  std::vector<Goal> goals_;
  // Ages as the physics step at which a cell was last seen: a step ages every cell by counting
  // one, not by adding to each (the sensing's cost was in those additions).
  long long tick_ = 0;                  ///< physics steps since reset
  std::vector<long long> seen_;         ///< the truth, per cell
  std::vector<long long> belief_seen_;  ///< per vehicle, per cell
  std::vector<double> age_of_steps_;    ///< [k]: physics_dt added to 0 k times; grows as needed
  std::vector<std::uint8_t> in_view_, detected_;  ///< per vehicle and cell: the current pass
  std::vector<double> refreshed_;  ///< per vehicle, s of age reset in the current decision
  std::vector<double> credit_;     ///< per vehicle, its credit for the last decision
  /// Per vehicle, the rows and columns (row_lo, row_hi, col_lo, col_hi) of the last footprint's
  /// bounding box: no cell outside it is in view.
  std::vector<std::array<int, 4>> view_box_;
  // Per vehicle, where its footprint was last computed, how far it may move horizontally from
  // there before some cell centre could cross the footprint's edge, and the cells it then saw (in
  // view and detected): a vehicle that has moved less than that (a rotorcraft between its own
  // physics steps has not moved at all) sees the same cells and draws nothing, so sense() only
  // marks them again.
  std::vector<Vec3> sensed_at_;
  std::vector<double> sensed_margin_;
  std::vector<std::uint8_t> sensed_valid_;
  std::vector<std::vector<int>> sighted_;
  std::vector<long long> merged_;  ///< exchange(): one group's beliefs
  std::vector<std::uint8_t> linked_, sensor_ok_, actuator_ok_;
  std::vector<int> component_;            ///< per vehicle, its group of the last exchange
  std::vector<int> route_;                ///< cell indices of the patrol route
  std::vector<std::size_t> route_index_;  ///< per agent
  std::vector<std::uint8_t> refuelling_;  ///< per agent, heuristic state
  std::vector<std::deque<Vec3>> trails_;
  long long messages_sent_ = 0, messages_lost_ = 0, passes_ = 0, detections_ = 0;
  int decisions_ = 0;
  // The episode so far (episode_metrics): the decisions' mean cell ages summed, the largest
  // cell age at a decision's end, and per vehicle the decisions that ended with it linked.
  double episode_mean_age_sum_ = 0, episode_max_age_ = 0;
  std::vector<int> linked_decisions_;
  bool done_ = true;
  std::function<void(const UavTeam&)> observer_;
};

}  // namespace marl::sim
