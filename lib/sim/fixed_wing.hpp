#pragma once

#include <Eigen/Dense>

#include "sim/vehicle.hpp"

namespace marl::sim {

/// A six-degree-of-freedom fixed-wing aircraft: the Aerosonde small UAV of Beard & McLain, Small
/// Unmanned Aircraft: Theory and Practice (Princeton, 2012), appendix E (Table E.2), whose
/// every coefficient below is that table's. The forces and moments follow chapter 4: lift and
/// drag from angle of attack with the blended stall model (eqs. 4.9-4.11), pitch rate and
/// elevator terms, pitching moment; side force, rolling and yawing moments from sideslip, roll
/// and yaw rates, aileron and rudder (eq. 4.14); the propeller of eq. 4.15. Coefficients are
/// per radian in the body frame of the book (x forward, y right, z down); the world of this
/// project turns them into its own frames. The rigid body, with the product of inertia J_xz, is
/// ODE's; an inner-loop autopilot (FixedWingAutopilot) commands the surfaces and throttle.
struct FixedWingParams final : VehicleParams {
  FixedWingParams() {
    mass = 13.5;                           ///< kg
    inertia = Vec3(0.8244, 1.135, 1.759);  ///< kg m^2, J_x, J_y, J_z
    inertia_xz = 0.1204;                   ///< kg m^2, J_xz
    energy_capacity = 4.0 * 0.25 * 43e6;   ///< 4 kg of fuel at 43 MJ/kg, 25% engine efficiency
    refuel_power = 40000;
  }

  // Geometry, air and propulsion.
  double wing_area = 0.55;      ///< m^2, S
  double wing_span = 2.8956;    ///< m, b
  double chord = 0.18994;       ///< m, c
  double air_density = 1.2682;  ///< kg/m^3
  double prop_area = 0.2027;    ///< m^2, S_prop
  double k_motor = 80;          ///< m/s of propeller outflow at full throttle
  double c_prop = 1.0;
  double oswald = 0.9;  ///< e
  // Longitudinal coefficients.
  double c_lift_0 = 0.28, c_lift_alpha = 3.45, c_lift_q = 0, c_lift_elevator = -0.36;
  double c_drag_p = 0.0437, c_drag_q = 0, c_drag_elevator = 0;  ///< C_D = C_Dp + C_L^2/(pi e AR)
  double c_m_0 = -0.02338, c_m_alpha = -0.38, c_m_q = -3.6, c_m_elevator = -0.5;
  double stall_angle = 0.4712;  ///< rad, alpha_0 of the stall blend
  double stall_sharpness = 50;  ///< M of the blend
  // Lateral coefficients (side force Y, rolling moment l, yawing moment n).
  double c_y_0 = 0, c_y_beta = -0.98, c_y_p = 0, c_y_r = 0, c_y_aileron = 0, c_y_rudder = -0.17;
  double c_roll_0 = 0, c_roll_beta = -0.12, c_roll_p = -0.26, c_roll_r = 0.14,
         c_roll_aileron = 0.08, c_roll_rudder = 0.105;
  double c_yaw_0 = 0, c_yaw_beta = 0.25, c_yaw_p = 0.022, c_yaw_r = -0.35, c_yaw_aileron = 0.06,
         c_yaw_rudder = -0.032;

  // Operation and guidance (this project's choices, not the book's).
  double surface_limit = 0.5;          ///< rad, aileron, elevator and rudder deflection
  double propulsive_efficiency = 0.6;  ///< shaft power = thrust * airspeed / efficiency
  double cruise_speed = 25;            ///< m/s
  double min_speed = 19;               ///< m/s the autopilot never goes below (1.25 V_stall)
  double max_bank = 0.6;               ///< rad
  double max_pitch = 0.3;              ///< rad
  double loiter_radius = 120;          ///< m (the turn radius at cruise and max bank is 93 m)
  double heading_gain = 1.2;           ///< rad bank per rad of course error

  double aspect_ratio() const { return wing_span * wing_span / wing_area; }
  /// C_L(alpha) of the blended model (Beard & McLain eq. 4.9), without rate or surface terms.
  double lift_coefficient(double alpha) const;
  /// The same with sin(alpha) and cos(alpha) given (the force model has them already).
  double lift_coefficient(double alpha, double sin_alpha, double cos_alpha) const;
  /// The stall speed in level flight at the largest lift coefficient of the blended model.
  double stall_speed() const;
  std::string kind() const override { return "fixed_wing"; }
  std::unique_ptr<VehicleDynamics> make_dynamics() const override;
  /// Trimmed level flight at cruise speed, heading east: a fixed-wing cannot start at rest.
  BodyState start_state(const Vec3& position) const override;
  bool crashes_on_ground_contact() const override { return true; }
};

/// Control surface deflections (rad, the book's signs: positive aileron rolls right, positive
/// elevator pitches down, positive rudder yaws left) and throttle (0..1).
struct FixedWingControls {
  double aileron = 0, elevator = 0, rudder = 0, throttle = 0;
};

/// Airspeed, angle of attack and sideslip of a body moving with `velocity` through air that moves
/// with `wind` (world frame). Computed once per physics step and shared by the autopilot and the
/// force model (the same values either would compute, without a second atan2 and asin).
struct AirData {
  Vec3 velocity = Vec3::Zero();  ///< air-relative, the book's body frame (x forward, z down)
  double airspeed = 0;
  double alpha = 0;  ///< rad, positive nose above the velocity
  double beta = 0;   ///< rad, positive with the air coming from the right
};
AirData air_data(const BodyState& body, const Vec3& wind = Vec3::Zero());
/// The same from the air-relative velocity in the book's body frame.
AirData air_data(const Vec3& v);

/// Aerodynamic and propeller force and moment in the book's body frame (x forward, y right,
/// z down), gravity excluded, for the air-relative velocity `v` and body rates `rates` (p, q, r)
/// in that frame.
struct BodyWrench {
  Vec3 force = Vec3::Zero();
  Vec3 moment = Vec3::Zero();
  double thrust = 0;  ///< N along body x, from the propeller alone
};
BodyWrench fixed_wing_forces(const FixedWingParams& p, const AirData& air, const Vec3& rates,
                             const FixedWingControls& controls);
inline BodyWrench fixed_wing_forces(const FixedWingParams& p, const Vec3& v, const Vec3& rates,
                                    const FixedWingControls& controls) {
  return fixed_wing_forces(p, air_data(v), rates, controls);
}

/// Straight and level flight at `airspeed`: the angle of attack (= pitch), elevator and throttle
/// that zero every force and moment with gravity; throws std::invalid_argument where none exists
/// (below the stall speed or beyond full throttle).
struct FixedWingTrim {
  double alpha = 0, elevator = 0, throttle = 0;
};
FixedWingTrim trim_level(const FixedWingParams& p, double airspeed);

/// The longitudinal small-perturbation model about trimmed level flight at `airspeed`, controls
/// fixed: d/dt (u, w, q, theta) = A (u, w, q, theta), the book's frame, from central differences
/// of the nonlinear equations of motion (Beard & McLain eq. 3.14-3.17) with fixed_wing_forces.
Eigen::Matrix4d longitudinal_model(const FixedWingParams& p, double airspeed);

/// Trimmed level flight at `airspeed` along `course` (rad from east).
BodyState trimmed_flight(const FixedWingParams& p, const Vec3& position, double course,
                         double airspeed);
/// Trimmed level flight at cruise speed along `course`: the state an episode starts in.
BodyState level_cruise(const FixedWingParams& p, const Vec3& position, double course);

/// What the autopilot is asked to hold.
struct FixedWingCommand {
  double bank = 0;      ///< rad, positive right wing down (a clockwise turn seen from above)
  double altitude = 0;  ///< m
  double airspeed = 0;  ///< m/s
};

/// The inner loops of Beard & McLain chapter 6, their gains designed from the airframe at
/// cruise by the book's successive loop closure (sections 6.3-6.5): roll by aileron with roll
/// rate damping and a slow integral (a steady turn needs aileron against the roll moment of its
/// own yaw rate, C_l_r, which a proportional loop would pay for in bank); a yaw damper about the
/// turn's yaw rate and a PI sideslip loop by rudder (a coordinated turn: the side force of even 1
/// degree of sideslip moves a 30 degree turn's radius by 3%); pitch by elevator with pitch rate
/// damping, fed by a PI altitude hold and a pitch feed-forward for the load factor of a banked
/// turn; airspeed by a PI throttle loop about the trim throttle. Below min_speed the altitude
/// command gives way to speed (nose down, full throttle).
class FixedWingAutopilot {
 public:
  explicit FixedWingAutopilot(const FixedWingParams& p);

  FixedWingControls step(const FixedWingParams& p, const BodyState& body, const AirData& air,
                         const FixedWingCommand& command, double dt);
  FixedWingControls step(const FixedWingParams& p, const BodyState& body, const Vec3& wind,
                         const FixedWingCommand& command, double dt) {
    return step(p, body, air_data(body, wind), command, dt);
  }
  const FixedWingTrim& trim() const { return trim_; }

  // Gains, for the tests of the design (set by the constructor, as are the limits below).
  double kp_roll = 0, kd_roll = 0, ki_roll = 0, kp_pitch = 0, kd_pitch = 0, kp_altitude = 0,
         ki_altitude = 0, kp_speed = 0, ki_speed = 0, kd_yaw = 0, kp_sideslip = 0, ki_sideslip = 0;

 private:
  FixedWingTrim trim_;
  // The integrators' anti-windup bounds and the trim's lift coefficient, constants of the
  // airframe and gains: once here, not five divisions at every physics step.
  double roll_integral_limit_ = 0, sideslip_integral_limit_ = 0, altitude_integral_limit_ = 0;
  double cl_trim_ = 0;
  double roll_integral_ = 0, altitude_integral_ = 0, speed_integral_ = 0, sideslip_integral_ = 0;
};

/// The world-frame force, body-frame (z up) torque and power of the airframe with `controls` in
/// air moving at `wind`: fixed_wing_forces in this project's frames.
Wrench fixed_wing_wrench(const FixedWingParams& p, const BodyState& body, const AirData& air,
                         const FixedWingControls& controls);
inline Wrench fixed_wing_wrench(const FixedWingParams& p, const BodyState& body, const Vec3& wind,
                                const FixedWingControls& controls) {
  return fixed_wing_wrench(p, body, air_data(body, wind), controls);
}

/// One physics step: guidance (straight to the target when far, a counter-clockwise orbit of
/// loiter_radius around it when near: it cannot hover) gives the bank, the target's altitude and
/// cruise speed go to the autopilot, whose surfaces and throttle give the aerodynamic force
/// (world frame) and moment (body frame). Power is thrust times airspeed over the propulsive
/// efficiency.
Wrench fixed_wing_step(const FixedWingParams& p, FixedWingAutopilot& autopilot,
                       const BodyState& body, const Vec3& wind, const Goal& goal, double dt);

}  // namespace marl::sim
