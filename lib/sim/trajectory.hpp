#pragma once

#include <filesystem>
#include <fstream>
#include <string>
#include <vector>

#include "core/decorators.hpp"
#include "core/environment_wrapper.hpp"
#include "sim/uav_team.hpp"

namespace marl::sim {

/// The version of the trajectory format written by TrajectoryRecorder (docs/design.md,
/// "Trajectories and the 3-D viewer"); readers refuse other versions.
inline constexpr int kTrajectoryVersion = 1;

/// Records the flight of a UAV team episode by episode into a JSON Lines file: a header line
/// (the area, the base, the vehicles, the rate and the field names), then one line per sample:
/// ["frame", episode, t, [per vehicle: x, y, z, qw, qx, qy, qz, vx, vy, vz, energy, linked,
/// group, sensor_ok, actuator_ok, crashed]] every 1 / rate seconds of simulated flight (and at
/// each reset), ["decision", episode, k, t, actions, rewards, true ages, believed ages] after
/// every decision (and the ages at each reset as decision 0 with no actions), and
/// ["end", episode, t, team return, terminated] when an episode ends. Episodes after the first
/// `max_episodes` pass through unrecorded; the file is written under a temporary name and
/// renamed by close().
class TrajectoryRecorder final : public EnvironmentWrapper {
 public:
  /// Records `team`, which `outer` (the environment the policy sees: `team` itself or a
  /// decorator over it) wraps.
  TrajectoryRecorder(Environment& outer, UavTeam& team, const TrajectoryRequest& request);
  ~TrajectoryRecorder() override;

  void reset(Rng& rng) override;
  StepStatus step(std::span<const int> joint_action, std::span<double> rewards, Rng& rng) override;
  /// Finishes the file (an episode cut short is kept as far as it went).
  void close();
  int episodes_recorded() const { return episodes_; }
  /// Physics steps between two samples (the rate rounded to whole steps).
  int every() const { return every_; }

 private:
  void header(const TrajectoryRequest& request);
  void frame();
  void decision(std::span<const int> actions, std::span<const double> rewards);
  bool recording() const { return episode_open_; }

  UavTeam& team_;
  std::filesystem::path path_, temporary_;
  std::ofstream out_;
  int max_episodes_;
  int every_ = 1;
  int episodes_ = 0;
  bool episode_open_ = false;
  double return_ = 0;
  long long physics_steps_ = 0;
};

/// The UAV team under `env`'s decorators, or nullptr when `env` is another domain.
UavTeam* find_uav_team(Environment& env);

}  // namespace marl::sim
