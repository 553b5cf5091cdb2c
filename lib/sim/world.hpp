#pragma once

#include <cstdint>
#include <memory>
#include <span>
#include <vector>

#include "sim/free_body.hpp"
#include "sim/vehicle.hpp"

namespace marl::sim {

/// The constant part of a UAV team world (MuJoCo's mjModel): the vehicles and the rules.
struct TeamModel {
  std::vector<VehicleModel> vehicles;
  double physics_dt = 0.01;  ///< s (100 Hz): the world's step
  /// Per vehicle, how many of the world's steps its own physics step spans (its controller and
  /// its body advance once per span, by span x physics_dt); empty: every vehicle every step.
  std::vector<int> vehicle_steps;
  double safety_radius = 3.0;  ///< m: two vehicles closer than this collide
  double crash_speed = 2.0;    ///< m/s: touching the ground faster is a crash (always, fixed-wing)
  Vec3 base = Vec3::Zero();    ///< refuelling point on the ground
  double base_radius = 20.0;   ///< m, horizontal: within it a vehicle refuels
};

enum class Crash { None, Ground, Collision, Energy };
const char* crash_name(Crash crash);

/// The mutable state of one team world (mjData): one rigid body per vehicle, the actuator
/// states, energy and crash flags. Forces and torques are re-applied before every physics step
/// (a step clears them), and each body is advanced as ODE's dWorldStep advances it (FreeBody:
/// the same bits, without ODE's per-call island machinery), which draws no random numbers, so the
/// same starts and goals give the same trajectory bit for bit.
///
/// Vehicles may have different physics steps (TeamModel::vehicle_steps): a vehicle whose step
/// spans k of the world's steps advances on every k-th world step, over its whole span at once,
/// from the state it had at the span's start, so between its steps it stands where its last step
/// left it. Bodies do not touch, so each vehicle's trajectory is bit for bit the one it flies
/// alone at its own step.
class World {
 public:
  explicit World(std::shared_ptr<const TeamModel> model);
  ~World();
  World(const World&) = delete;
  World& operator=(const World&) = delete;

  const TeamModel& model() const { return *model_; }
  int size() const { return static_cast<int>(model_->vehicles.size()); }

  /// Places vehicle i at starts[i] with its actuators trimmed (rotorcraft hovering, fixed-wing
  /// at cruise throttle), full energy, no crash, time 0.
  void reset(std::span<const BodyState> starts);
  /// One physics step with goal i for vehicle i, in the air velocity wind[i] (world frame; an
  /// empty span is still air): the vehicles' aerodynamic forces follow their velocity relative
  /// to the air, their controllers see only the body state. Crashed vehicles are frozen.
  void step(std::span<const Goal> goals, std::span<const Vec3> wind = {});

  const BodyState& body(int i) const { return bodies_[static_cast<std::size_t>(i)]; }
  double energy(int i) const { return energy_[static_cast<std::size_t>(i)]; }
  double energy_fraction(int i) const;
  Crash crash(int i) const { return crash_[static_cast<std::size_t>(i)]; }
  bool any_crash() const;
  bool at_base(int i) const;
  double time() const { return time_; }
  /// Energy drawn by vehicle i since reset (J), refuelling not subtracted.
  double energy_used(int i) const { return used_[static_cast<std::size_t>(i)]; }

 private:
  /// The bodies' states as BodyState: every vehicle's, or those that stepped at the last step.
  void read_bodies(bool all);
  /// How many world steps vehicle i's own step spans.
  int span(std::size_t i) const {
    return model_->vehicle_steps.empty() ? 1 : model_->vehicle_steps[i];
  }

  std::shared_ptr<const TeamModel> model_;
  std::vector<FreeBody> free_bodies_;  ///< per vehicle
  std::vector<BodyState> bodies_;
  std::vector<std::unique_ptr<VehicleDynamics>> dynamics_;  ///< per vehicle, made by its kind
  std::vector<double> energy_, used_;
  std::vector<Crash> crash_;
  double time_ = 0;
  // Per vehicle, the world steps left until its span ends, and whether it ended at the last
  // step: (steps + 1) % span == 0 without a division per vehicle, step and use.
  std::vector<int> steps_left_;
  std::vector<std::uint8_t> due_;
};

}  // namespace marl::sim
