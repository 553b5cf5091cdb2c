#pragma once

#include "sim/vehicle.hpp"

namespace marl::examples {

// The parameters of the example kind; mass, inertia and the energy store come from
// VehicleParams, with this kind's defaults set in the constructor.
struct PointMassParams final : sim::VehicleParams {
  PointMassParams() {
    mass = 2.0;
    inertia = sim::Vec3(0.05, 0.05, 0.05);
    energy_capacity = 1e5;
    refuel_power = 1000;
  }
  double position_gain = 1.0;  // 1/s^2
  double velocity_gain = 2.0;  // 1/s
  double max_accel = 5.0;      // m/s^2
  double power_per_newton = 5.0;

  std::string kind() const override { return "example_point_mass"; }
  std::unique_ptr<sim::VehicleDynamics> make_dynamics() const override;
};

}  // namespace marl::examples
