#pragma once

#include <Eigen/Dense>

#include <functional>
#include <map>
#include <memory>
#include <stdexcept>
#include <string>
#include <string_view>
#include <utility>
#include <vector>

#include "core/fields.hpp"
#include "core/registry.hpp"

namespace marl::sim {

using Vec3 = Eigen::Vector3d;
using Mat3 = Eigen::Matrix3d;

// World frame: x east, y north, z up (m). Body frames: x forward, y left, z up. SI units
// throughout: kg, m, s, N, N m, rad, W, J.

/// The rigid body's state as the physics engine holds it.
struct BodyState {
  Vec3 position = Vec3::Zero();
  Vec3 velocity = Vec3::Zero();      ///< world frame
  Vec3 rates = Vec3::Zero();         ///< angular velocity, body frame
  Mat3 rotation = Mat3::Identity();  ///< body -> world
};

/// What the vehicle's controller is asked to do during a decision step: fly to `target` and hold
/// it (a multi-rotor or helicopter hovers there; a fixed-wing, which cannot hover, circles it at
/// `loiter_radius`).
struct Goal {
  Vec3 target = Vec3::Zero();
  double yaw = 0;  ///< heading to hold while hovering (rotorcraft)
};

/// Force (world frame) and torque (body frame) to apply for one physics step, and the power the
/// vehicle draws meanwhile.
struct Wrench {
  Vec3 force = Vec3::Zero();
  Vec3 torque = Vec3::Zero();
  double power = 0;
};

inline constexpr double kGravity = 9.81;  // m/s^2, the one value the world and models use

/// What a vehicle's controller and actuators carry from one physics step to the next (rotor
/// speeds, flapping, throttle), and the step from the goal to the forces.
class VehicleDynamics {
 public:
  virtual ~VehicleDynamics() = default;
  /// The wrench for one physics step in air moving at `wind` (world frame, m/s).
  virtual Wrench step(const BodyState& body, const Vec3& wind, const Goal& goal, double dt) = 0;
};

/// A kind's dynamics in one line of its make_dynamics(): the controller and actuator state
/// `state`, stepped by `step(params, state, body, wind, goal, dt)` (the kind's step function).
template <class P, class State, class Step>
std::unique_ptr<VehicleDynamics> stepped_dynamics(const P& params, State state, Step step) {
  struct Stepped final : VehicleDynamics {
    Stepped(const P& p, State s, Step f) : params(p), state(std::move(s)), f(std::move(f)) {}
    Wrench step(const BodyState& body, const Vec3& wind, const Goal& goal, double dt) override {
      return f(params, state, body, wind, goal, dt);
    }
    const P& params;
    State state;
    Step f;
  };
  return std::make_unique<Stepped>(params, std::move(state), std::move(step));
}

/// The constant description of one vehicle (MuJoCo's model): what every kind has, its rigid body
/// and energy store (a battery or a fuel tank, both counted in joules), and in each kind's
/// derived struct (multirotor.hpp, helicopter.hpp, fixed_wing.hpp) its own parameters.
struct VehicleParams {
  virtual ~VehicleParams() = default;

  double mass = 1;              ///< kg
  Vec3 inertia = Vec3::Ones();  ///< kg m^2, the diagonal of the inertia tensor (body axes)
  /// kg m^2, the product of inertia J_xz = integral of x z dm in a body frame with z down (the
  /// aircraft convention): the tensor holds -J_xz there, +J_xz in this project's z-up frame.
  double inertia_xz = 0;
  double energy_capacity = 1;  ///< J when full
  double refuel_power = 0;     ///< J/s gained while at the base
  /// s: the kind's physics step, the largest at which its flight stays within 2 m and 1% of
  /// energy of the same flight at 0.0025 s over a 100 s circuit (docs/benchmarks.md, "The
  /// physics step"); a mission takes it unless it sets physics_dt for the whole team.
  double physics_dt = 0.01;

  /// The kind's registered name ("multirotor").
  virtual std::string kind() const = 0;
  /// Controller and actuators trimmed for the start (rotorcraft hovering, fixed-wing at cruise
  /// throttle).
  virtual std::unique_ptr<VehicleDynamics> make_dynamics() const = 0;
  /// The start at `position`: at rest and level, except for kinds that cannot hover.
  virtual BodyState start_state(const Vec3& position) const;
  /// Whether any ground contact is a crash (a fixed-wing cannot land), not only a fast one.
  virtual bool crashes_on_ground_contact() const { return false; }
};

using VehicleModel = std::shared_ptr<const VehicleParams>;

/// The parameters of a model of a known kind (a logic error for another kind).
template <class P>
const P& params_of(const VehicleModel& model) {
  const auto* p = dynamic_cast<const P*>(model.get());
  if (!p) throw std::logic_error("vehicle of kind '" + model->kind() + "' read as another kind");
  return *p;
}

/// The vehicle kinds by name: the vehicle file's sections and the names `team:` takes. A kind is
/// one file: its parameter struct P, its dynamics and its key table, registered with
/// `VehicleKindRegistry::global().add(VehicleKindRegistry::component(name, summary, fields(),
/// &make_vehicle<P>))`.
using VehicleKindRegistry = Registry<VehicleParams>;

/// The build function of a kind's registry entry: the model read by its key table.
template <class P>
std::unique_ptr<VehicleParams> make_vehicle(const P& params, const Params&) {
  return std::make_unique<P>(params);
}

/// The keys every kind has in the vehicle file: mass, energy_capacity, refuel_power, physics_dt.
template <class P>
void add_common_vehicle_fields(Fields<P>& f) {
  f.add("mass", &P::mass, "kg").greater_than(0);
  f.add("energy_capacity", &P::energy_capacity, "J, battery or fuel when full").greater_than(0);
  f.add("refuel_power", &P::refuel_power, "J/s regained while within the base radius").at_least(0);
  f.add("physics_dt", &P::physics_dt,
        "s, this kind's physics step when the mission leaves physics_dt at 0")
      .in_range(1e-4, 0.05);
}

/// One model per registered kind, by kind name.
using VehicleSet = std::map<std::string, VehicleModel, std::less<>>;

/// The built-in model of a kind; throws std::invalid_argument naming the kinds for another name.
VehicleModel default_vehicle(std::string_view kind);
VehicleSet default_vehicles();

}  // namespace marl::sim
