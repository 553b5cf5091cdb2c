// docs/design.md, "How to add a vehicle kind": a kind is its parameter struct (derived from
// VehicleParams), its dynamics (controller and actuator state) and its vehicle-file keys, in
// one file with one registration. World, the vehicle file and uav_team's `team:` then know it.
#include "examples/example_vehicle.hpp"

namespace marl::examples {
namespace {

// A PD position controller that commands the force directly: m (kp e - kd v) + m g, capped. It
// has no drag, so the wind does not act on it.
class PointMassDynamics final : public sim::VehicleDynamics {
 public:
  explicit PointMassDynamics(const PointMassParams& p) : p_(p) {}
  sim::Wrench step(const sim::BodyState& body, const sim::Vec3&, const sim::Goal& goal,
                   double) override {
    sim::Vec3 accel =
        p_.position_gain * (goal.target - body.position) - p_.velocity_gain * body.velocity;
    if (accel.norm() > p_.max_accel) accel *= p_.max_accel / accel.norm();
    sim::Wrench w;
    w.force = p_.mass * (accel + sim::Vec3(0, 0, sim::kGravity));
    w.power = p_.power_per_newton * w.force.norm();
    return w;
  }

 private:
  const PointMassParams& p_;
};

const Fields<PointMassParams>& point_mass_fields() {
  static const Fields<PointMassParams> fields = [] {
    Fields<PointMassParams> f;
    sim::add_common_vehicle_fields(f);  // mass, energy_capacity, refuel_power
    f.add("position_gain", &PointMassParams::position_gain, "1/s^2").greater_than(0);
    f.add("velocity_gain", &PointMassParams::velocity_gain, "1/s").greater_than(0);
    f.add("max_accel", &PointMassParams::max_accel, "m/s^2").greater_than(0);
    return f;
  }();
  return fields;
}

[[maybe_unused]] const bool registered =
    sim::VehicleKindRegistry::global().add(sim::VehicleKindRegistry::component(
        "example_point_mass", "a force-controlled point mass (the how-to example)",
        point_mass_fields(), &sim::make_vehicle<PointMassParams>));

}  // namespace

std::unique_ptr<sim::VehicleDynamics> PointMassParams::make_dynamics() const {
  return std::make_unique<PointMassDynamics>(*this);
}

}  // namespace marl::examples
