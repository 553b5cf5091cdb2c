#pragma once

#include <Eigen/Dense>
#include <string>

namespace marl::sim {

using Vec3 = Eigen::Vector3d;
using Mat3 = Eigen::Matrix3d;

// World frame: x east, y north, z up (m). Body frames: x forward, y left, z up. SI units
// throughout: kg, m, s, N, N m, rad, W, J.

// The rigid body's state as the physics engine holds it.
struct BodyState {
  Vec3 position = Vec3::Zero();
  Vec3 velocity = Vec3::Zero();      // world frame
  Vec3 rates = Vec3::Zero();         // angular velocity, body frame
  Mat3 rotation = Mat3::Identity();  // body -> world
};

// What the vehicle's controller is asked to do during a decision step: fly to `target` and hold
// it (a multi-rotor or helicopter hovers there; a fixed-wing, which cannot hover, circles it at
// `loiter_radius`).
struct Goal {
  Vec3 target = Vec3::Zero();
  double yaw = 0;  // heading to hold while hovering (rotorcraft)
};

// Force (world frame) and torque (body frame) to apply for one physics step, and the power the
// vehicle draws meanwhile.
struct Wrench {
  Vec3 force = Vec3::Zero();
  Vec3 torque = Vec3::Zero();
  double power = 0;
};

// A quadrotor in X configuration, numbers of a 1.5 kg frame (F450 class, 10" props, 4S).
struct MultiRotorParams {
  double mass = 1.5;                  // kg
  Vec3 inertia{0.029, 0.029, 0.055};  // kg m^2 (principal)
  double arm = 0.225;                 // m, centre to rotor
  double k_thrust = 8.5e-6;           // N / (rad/s)^2: rotor thrust k_f w^2
  double k_torque = 1.4e-7;           // N m / (rad/s)^2: rotor drag torque k_m w^2
  double max_rotor_speed = 1100;      // rad/s
  double motor_time_constant = 0.03;  // s, first-order motor lag
  double linear_drag = 0.25;          // N / (m/s)
  double rotor_radius = 0.127;        // m, for the induced power
  double efficiency = 0.7;            // electrical power = induced power / efficiency
  // Controller: position -> velocity -> acceleration -> attitude -> body rates -> torques.
  double max_speed = 10;       // m/s
  double max_tilt = 0.5;       // rad
  double position_gain = 1.0;  // 1/s
  double velocity_gain = 2.5;  // 1/s
  double attitude_gain = 8.0;  // 1/s
  double rate_gain = 20.0;     // 1/s
};

// A single-rotor helicopter of 5 kg (700 class): main-rotor thrust along the tip-path plane,
// which tilts with a first-order flapping lag and moments through the hub offset and stiffness,
// tail-rotor yaw torque against the main rotor's reaction torque.
struct HelicopterParams {
  double mass = 5.0;                          // kg
  Vec3 inertia{0.18, 0.34, 0.28};             // kg m^2
  double hub_height = 0.25;                   // m above the centre of mass
  double hub_stiffness = 60;                  // N m / rad of tip-path-plane tilt
  double flapping_time_constant = 0.05;       // s
  double max_flapping = 0.2;                  // rad
  double thrust_time_constant = 0.05;         // s, collective lag
  double max_thrust = 110;                    // N (2.2 times the weight)
  double rotor_radius = 0.78;                 // m
  double reaction_torque_coefficient = 0.02;  // m: main-rotor drag torque per newton of thrust
  double tail_arm = 0.95;                     // m
  double max_tail_thrust = 15;                // N
  double linear_drag = 0.6;                   // N / (m/s)
  double efficiency = 0.6;
  double max_speed = 12;
  double max_tilt = 0.4;
  double position_gain = 0.9;
  double velocity_gain = 2.0;
  double attitude_gain = 6.0;
  double rate_gain = 14.0;
};

// A fixed-wing aircraft with the published Aerosonde parameters (Beard & McLain, Small Unmanned
// Aircraft, 2012, appendix E): lift and drag from angle of attack with a blended stall model,
// thrust along the body axis, side force from sideslip. Control surfaces are represented by an
// autopilot torque on the body that tracks roll, pitch and the coordinated-turn yaw rate.
struct FixedWingParams {
  double mass = 13.5;                  // kg
  Vec3 inertia{0.8244, 1.135, 1.759};  // kg m^2
  double wing_area = 0.55;             // m^2
  double wing_span = 2.8956;           // m
  double air_density = 1.2682;         // kg/m^3
  double cl0 = 0.28, cl_alpha = 3.45;  // lift coefficient: CL0 + CL_alpha alpha before stall
  double stall_angle = 0.4712;         // rad, alpha_0 of the stall blend
  double stall_sharpness = 50;         // M of the blend
  double cd0 = 0.03;                   // parasitic drag
  double oswald = 0.9;
  double cy_beta = -0.98;              // side force per rad of sideslip
  double max_thrust = 60;              // N at full throttle
  double propulsive_efficiency = 0.6;  // shaft power = thrust * airspeed / efficiency
  double cruise_speed = 25;            // m/s
  double min_speed = 19;               // m/s the controller never goes below (1.25 V_stall)
  double max_bank = 0.6;               // rad
  double max_pitch = 0.3;              // rad
  double loiter_radius = 120;          // m (the turn radius at cruise and max bank is 93 m)
  double heading_gain = 1.2;           // rad bank per rad of course error
  double altitude_gain = 0.03;         // rad pitch per m
  double climb_gain = 0.06;            // rad pitch per m/s of climb rate error
  double speed_gain = 0.15;            // throttle per m/s
  double attitude_gain = 4.0;
  double rate_gain = 12.0;

  // The stall speed in level flight at the maximum lift coefficient of the blended model.
  double stall_speed() const;
  double lift_coefficient(double alpha) const;
};

enum class VehicleType { MultiRotor, Helicopter, FixedWing };

std::string vehicle_type_name(VehicleType type);

// The constant description of one vehicle: its type, dynamics and controller parameters, and
// its energy store (a battery or a fuel tank, both counted in joules).
struct VehicleModel {
  VehicleType type = VehicleType::MultiRotor;
  MultiRotorParams multirotor;
  HelicopterParams helicopter;
  FixedWingParams fixed_wing;
  double energy_capacity = 2.6e5;  // J (multi-rotor: 5 Ah at 14.8 V)
  double refuel_power = 2000;      // J/s gained while at the base

  double mass() const;
  Vec3 inertia() const;
};

// The default model of a type (the parameters above, with a type-specific energy store).
VehicleModel default_vehicle(VehicleType type);

}  // namespace marl::sim
