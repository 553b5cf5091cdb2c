// The six-degree-of-freedom Aerosonde against flight mechanics: its trim zeroes every force and
// moment and holds in ODE for a minute, its longitudinal modes are stable and agree with the
// classical short-period and phugoid approximations built from the same coefficients, and a
// coordinated turn at a commanded bank flies the radius V^2 / (g tan phi).
#include "sim/fixed_wing.hpp"

#include <gtest/gtest.h>

#include <cmath>
#include <complex>
#include <iostream>
#include <numbers>

#include "sim/world.hpp"

namespace marl::sim {
namespace {

FixedWingParams aerosonde() {
  return params_of<FixedWingParams>(default_vehicle("fixed_wing"));
}

TEST(FixedWing, TrimZeroesEveryForceAndMoment) {
  const FixedWingParams p = aerosonde();
  for (double va : {19.0, 25.0, 32.0}) {
    const FixedWingTrim t = trim_level(p, va);
    FixedWingControls c;
    c.elevator = t.elevator;
    c.throttle = t.throttle;
    const Vec3 v(va * std::cos(t.alpha), 0, va * std::sin(t.alpha));
    const BodyWrench w = fixed_wing_forces(p, v, Vec3::Zero(), c);
    // Gravity in the body frame at pitch = alpha, wings level.
    const Vec3 weight = p.mass * kGravity * Vec3(-std::sin(t.alpha), 0, std::cos(t.alpha));
    EXPECT_LT((w.force + weight).norm(), 1e-8) << va;
    EXPECT_LT(w.moment.norm(), 1e-9) << va;
    EXPECT_GT(t.throttle, 0);
    EXPECT_LT(t.throttle, 1);
  }
  // At cruise: the lift coefficient of the weight, C_L = 2 m g / (rho V^2 S) = 0.607, needs
  // 4.8 degrees with the trim elevator's lift (by hand from Table E.2: alpha = 0.0834 rad).
  const FixedWingTrim cruise = trim_level(p, 25);
  EXPECT_NEAR(cruise.alpha, 0.0834, 0.002);
  EXPECT_LT(cruise.elevator, 0);  // trailing edge up
  EXPECT_THROW(trim_level(p, 12), std::invalid_argument) << "below the 15.5 m/s stall speed";
}

// The airframe with its surfaces and throttle held where the trim put them (no autopilot).
struct HeldControls final : VehicleParams {
  FixedWingParams airframe = aerosonde();
  FixedWingControls controls;
  std::string kind() const override { return "held_fixed_wing"; }
  std::unique_ptr<VehicleDynamics> make_dynamics() const override {
    struct Dynamics final : VehicleDynamics {
      const HeldControls* h;
      explicit Dynamics(const HeldControls* held) : h(held) {}
      Wrench step(const BodyState& body, const Vec3&, const Goal&, double) override {
        const Vec3 v = body.rotation.transpose() * body.velocity;
        const BodyWrench bw =
            fixed_wing_forces(h->airframe, Vec3(v.x(), -v.y(), -v.z()),
                              Vec3(body.rates.x(), -body.rates.y(), -body.rates.z()), h->controls);
        Wrench w;
        w.force = body.rotation * Vec3(bw.force.x(), -bw.force.y(), -bw.force.z());
        w.torque = Vec3(bw.moment.x(), -bw.moment.y(), -bw.moment.z());
        return w;
      }
    };
    return std::make_unique<Dynamics>(this);
  }
};

std::shared_ptr<const TeamModel> one(VehicleModel v) {
  auto m = std::make_shared<TeamModel>();
  m->vehicles.push_back(std::move(v));
  m->base = Vec3(-1e5, -1e5, 0);
  return m;
}

TEST(FixedWing, ATrimmedCruiseHoldsAirspeedAndAltitudeForAMinute) {
  const FixedWingParams p = aerosonde();
  const FixedWingTrim t = trim_level(p, p.cruise_speed);
  auto held = std::make_shared<HeldControls>();
  held->inertia = p.inertia;
  held->inertia_xz = p.inertia_xz;
  held->mass = p.mass;
  held->energy_capacity = 1e9;
  held->controls.elevator = t.elevator;
  held->controls.throttle = t.throttle;
  // Open loop, then under the autopilot flying to a point far ahead at the same altitude.
  for (const VehicleModel& v : {VehicleModel(held), default_vehicle("fixed_wing")}) {
    World w(one(v));
    const BodyState start = level_cruise(p, Vec3(0, 0, 100), 0.3);
    w.reset({&start, 1});
    const Goal ahead{Vec3(1e5 * std::cos(0.3), 1e5 * std::sin(0.3), 100), 0};
    double worst_speed = 0, worst_height = 0;
    for (int k = 0; k < 6000; ++k) {
      w.step({&ahead, 1});
      worst_speed = std::max(worst_speed, std::abs(w.body(0).velocity.norm() - p.cruise_speed));
      worst_height = std::max(worst_height, std::abs(w.body(0).position.z() - 100));
    }
    EXPECT_LT(worst_speed, 0.5) << v->kind();
    EXPECT_LT(worst_height, 1.0) << v->kind();
    EXPECT_EQ(w.crash(0), Crash::None);
  }
}

// The eigenvalues of the longitudinal model: two complex pairs, both stable. The fast pair is
// the short period, judged against the classical two-state approximation from the airframe's
// derivatives (Nelson, Flight Stability and Automatic Control, 2nd ed., eq. 4.90:
// omega^2 = Z_a M_q / u0 - M_a, 2 zeta omega = -(M_q + M_adot + Z_a / u0), M_adot = 0 here);
// the slow pair is the phugoid, against the two-state approximation omega^2 = -Z_u g / u0
// (Lanchester's sqrt(2) g / u0) and 2 zeta omega = -X_u (Nelson eq. 4.104), where X_u holds the
// drag's 2 q S C_D / (m u0) and the propeller's: its thrust of eq. 4.15 falls by
// rho S_prop C_prop u0 per m/s of airspeed, which damps this phugoid far more than drag alone.
TEST(FixedWing, TheLongitudinalModesAreStableAndMatchTheirApproximations) {
  const FixedWingParams p = aerosonde();
  const double u0 = p.cruise_speed;
  const Eigen::Matrix4d a = longitudinal_model(p, u0);
  const Eigen::MatrixXd dynamic = a;
  const Eigen::EigenSolver<Eigen::MatrixXd> solver(dynamic);
  std::vector<std::complex<double>> poles;
  for (int k = 0; k < 4; ++k) {
    if (solver.eigenvalues()[k].imag() > 0) poles.push_back(solver.eigenvalues()[k]);
  }
  ASSERT_EQ(poles.size(), 2u) << "two oscillatory modes";
  for (int k = 0; k < 4; ++k) EXPECT_LT(solver.eigenvalues()[k].real(), 0) << "stable";
  if (std::abs(poles[0]) < std::abs(poles[1])) std::swap(poles[0], poles[1]);
  const auto frequency = [](std::complex<double> z) { return std::abs(z); };
  const auto damping = [](std::complex<double> z) { return -z.real() / std::abs(z); };

  const FixedWingTrim t = trim_level(p, u0);
  const double q_bar = 0.5 * p.air_density * u0 * u0;
  const double cl = 2 * p.mass * kGravity / (p.air_density * u0 * u0 * p.wing_area);
  const double cl_lin = p.c_lift_0 + p.c_lift_alpha * t.alpha;
  const double cd = p.c_drag_p + cl_lin * cl_lin / (std::numbers::pi * p.oswald * p.aspect_ratio());
  const double z_a = -q_bar * p.wing_area * (p.c_lift_alpha + cd) / p.mass;
  const double m_a = q_bar * p.wing_area * p.chord * p.c_m_alpha / p.inertia.y();
  const double m_q = q_bar * p.wing_area * p.chord * p.c_m_q * p.chord / (2 * u0) / p.inertia.y();
  const double w_sp = std::sqrt(z_a * m_q / u0 - m_a);
  const double zeta_sp = -(m_q + z_a / u0) / (2 * w_sp);
  EXPECT_NEAR(frequency(poles[0]), w_sp, 0.10 * w_sp) << "short period";
  EXPECT_NEAR(damping(poles[0]), zeta_sp, 0.15 * zeta_sp) << "short period";
  const double w_ph = std::sqrt(2.0) * kGravity / u0;
  const double x_u = -2 * q_bar * p.wing_area * cd / (p.mass * u0) -
                     p.air_density * p.prop_area * p.c_prop * u0 / p.mass;
  const double zeta_ph = -x_u / (2 * w_ph);
  (void)cl;
  EXPECT_NEAR(frequency(poles[1]), w_ph, 0.15 * w_ph) << "phugoid";
  EXPECT_NEAR(damping(poles[1]), zeta_ph, 0.15 * zeta_ph) << "phugoid";
  // Qualitatively: a fast, well-damped short period (a period of 1.6 s) and a slow phugoid
  // (about 12 s), well apart.
  EXPECT_GT(damping(poles[0]), 0.3);
  EXPECT_LT(2 * std::numbers::pi / frequency(poles[0]), 2.0);
  EXPECT_GT(frequency(poles[0]), 5 * frequency(poles[1]));
  EXPECT_NEAR(2 * std::numbers::pi / frequency(poles[1]), 11.3, 2.0);
  std::cout << "short period " << frequency(poles[0]) << " rad/s, zeta " << damping(poles[0])
            << " (approximation " << w_sp << ", " << zeta_sp << "); phugoid " << frequency(poles[1])
            << " rad/s, zeta " << damping(poles[1]) << " (approximation " << w_ph << ", " << zeta_ph
            << ")\n";
}

// The autopilot holding a commanded bank at cruise speed and altitude.
struct BankHold final : VehicleParams {
  FixedWingParams airframe = aerosonde();
  double bank = 0.5;
  std::string kind() const override { return "bank_hold"; }
  std::unique_ptr<VehicleDynamics> make_dynamics() const override {
    struct Dynamics final : VehicleDynamics {
      const BankHold* h;
      FixedWingAutopilot autopilot;
      explicit Dynamics(const BankHold* held) : h(held), autopilot(held->airframe) {}
      Wrench step(const BodyState& body, const Vec3& wind, const Goal& goal, double dt) override {
        FixedWingCommand command{h->bank, goal.target.z(), h->airframe.cruise_speed};
        const FixedWingControls c = autopilot.step(h->airframe, body, wind, command, dt);
        const Vec3 v = body.rotation.transpose() * body.velocity;
        const BodyWrench bw =
            fixed_wing_forces(h->airframe, Vec3(v.x(), -v.y(), -v.z()),
                              Vec3(body.rates.x(), -body.rates.y(), -body.rates.z()), c);
        Wrench w;
        w.force = body.rotation * Vec3(bw.force.x(), -bw.force.y(), -bw.force.z());
        w.torque = Vec3(bw.moment.x(), -bw.moment.y(), -bw.moment.z());
        return w;
      }
    };
    return std::make_unique<Dynamics>(this);
  }
};

TEST(FixedWing, ACoordinatedTurnHoldsTheRadiusOfItsBank) {
  const FixedWingParams p = aerosonde();
  for (double bank : {0.35, 0.5}) {
    auto hold = std::make_shared<BankHold>();
    hold->bank = bank;
    hold->mass = p.mass;
    hold->inertia = p.inertia;
    hold->inertia_xz = p.inertia_xz;
    hold->energy_capacity = 1e9;
    World w(one(hold));
    const BodyState start = level_cruise(p, Vec3(0, 0, 100), 0);
    w.reset({&start, 1});
    const Goal altitude{Vec3(0, 0, 100), 0};
    for (int k = 0; k < 3000; ++k) w.step({&altitude, 1});  // 30 s to settle into the turn
    // One more minute: the centre of the circle is the mean position over whole turns, the
    // radius the mean distance from it.
    std::vector<Vec3> track;
    double worst_bank = 0, worst_beta = 0, speed = 0;
    for (int k = 0; k < 6000; ++k) {
      w.step({&altitude, 1});
      track.push_back(w.body(0).position);
      const Mat3& r = w.body(0).rotation;
      worst_bank = std::max(worst_bank, std::abs(std::atan2(r(2, 1), r(2, 2)) - bank));
      worst_beta = std::max(worst_beta, std::abs(air_data(w.body(0)).beta));
      speed += w.body(0).velocity.norm() / 6000;
    }
    const double radius = speed * speed / (kGravity * std::tan(bank));
    const double period = 2 * std::numbers::pi * radius / speed;
    const auto whole = static_cast<std::size_t>(std::floor(60 / period) * period * 100);
    Vec3 centre = Vec3::Zero();
    for (std::size_t k = 0; k < whole; ++k) centre += track[k] / static_cast<double>(whole);
    double flown = 0;
    for (std::size_t k = 0; k < whole; ++k) {
      flown += (track[k] - centre).head<2>().norm() / static_cast<double>(whole);
    }
    EXPECT_NEAR(flown, radius, 0.05 * radius) << "bank " << bank;
    EXPECT_NEAR(speed, p.cruise_speed, 0.5);
    EXPECT_LT(worst_bank, 0.02) << "bank held";
    EXPECT_LT(worst_beta, 0.02) << "coordinated: little sideslip";
    EXPECT_LT(std::abs(w.body(0).position.z() - 100), 2.0);
  }
}

}  // namespace
}  // namespace marl::sim
