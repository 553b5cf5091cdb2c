#pragma once

#include "sim/vehicle.hpp"

namespace marl::sim {

/// A fixed-wing aircraft with the published Aerosonde parameters (Beard & McLain, Small Unmanned
/// Aircraft, 2012, appendix E): lift and drag from angle of attack with a blended stall model,
/// thrust along the body axis, side force from sideslip. Control surfaces are represented by an
/// autopilot torque on the body that tracks roll, pitch and the coordinated-turn yaw rate.
struct FixedWingParams final : VehicleParams {
  FixedWingParams() {
    mass = 13.5;                           ///< kg
    inertia = Vec3(0.8244, 1.135, 1.759);  ///< kg m^2
    energy_capacity = 4.0 * 0.25 * 43e6;   ///< 4 kg of fuel at 43 MJ/kg, 25% engine efficiency
    refuel_power = 40000;
  }

  double wing_area = 0.55;             ///< m^2
  double wing_span = 2.8956;           ///< m
  double air_density = 1.2682;         ///< kg/m^3
  double cl0 = 0.28, cl_alpha = 3.45;  ///< lift coefficient: CL0 + CL_alpha alpha before stall
  double stall_angle = 0.4712;         ///< rad, alpha_0 of the stall blend
  double stall_sharpness = 50;         ///< M of the blend
  double cd0 = 0.03;                   ///< parasitic drag
  double oswald = 0.9;
  double cy_beta = -0.98;              ///< side force per rad of sideslip
  double max_thrust = 60;              ///< N at full throttle
  double propulsive_efficiency = 0.6;  ///< shaft power = thrust * airspeed / efficiency
  double cruise_speed = 25;            ///< m/s
  double min_speed = 19;               ///< m/s the controller never goes below (1.25 V_stall)
  double max_bank = 0.6;               ///< rad
  double max_pitch = 0.3;              ///< rad
  double loiter_radius = 120;          ///< m (the turn radius at cruise and max bank is 93 m)
  double heading_gain = 1.2;           ///< rad bank per rad of course error
  double altitude_gain = 0.03;         ///< rad pitch per m
  double climb_gain = 0.06;            ///< rad pitch per m/s of climb rate error
  double speed_gain = 0.15;            ///< throttle per m/s
  double attitude_gain = 4.0;
  double rate_gain = 12.0;

  /// The stall speed in level flight at the maximum lift coefficient of the blended model.
  double stall_speed() const;
  double lift_coefficient(double alpha) const;
  std::string kind() const override { return "fixed_wing"; }
  std::unique_ptr<VehicleDynamics> make_dynamics() const override;
  /// Level flight at cruise speed, heading east: a fixed-wing cannot start at rest.
  BodyState start_state(const Vec3& position) const override;
  bool crashes_on_ground_contact() const override { return true; }
};

/// The fixed-wing's actuator and guidance state.
struct FixedWingActuators {
  double throttle = 0.5;  ///< 0..1
};

/// Airspeed, angle of attack and sideslip of a body moving with `velocity` (still air).
struct AirData {
  double airspeed = 0;
  double alpha = 0;  ///< rad, positive nose above the velocity
  double beta = 0;   ///< rad, positive with the air coming from the left
};
AirData air_data(const BodyState& body);

/// Level flight at cruise speed along `course` (rad from east), pitched up by the angle of
/// attack whose lift carries the weight: the state a fixed-wing starts an episode in.
BodyState level_cruise(const FixedWingParams& p, const Vec3& position, double course);

/// One physics step: guidance (straight to the target when far, a counter-clockwise orbit of
/// loiter_radius around it when near: it cannot hover), bank-limited coordinated turns, altitude
/// by pitch, airspeed by throttle with a floor at min_speed that takes priority over climbing;
/// then the aerodynamic forces (lift and drag from alpha with the blended stall model, side
/// force from sideslip), thrust along body x and the autopilot's torque. Power is thrust times
/// airspeed over the propulsive efficiency.
Wrench fixed_wing_step(const FixedWingParams& p, FixedWingActuators& actuators,
                       const BodyState& body, const Goal& goal, double dt);

}  // namespace marl::sim
