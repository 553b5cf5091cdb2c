// The ODE rigid-body UAV world: physics against closed forms, each vehicle's controller, energy
// and crash rules.
#include "sim/world.hpp"

#include <gtest/gtest.h>

#include <cmath>
#include <cstring>
#include <numbers>
#include <vector>

#include "core/rng.hpp"

#include "sim/attitude.hpp"
#include "sim/fixed_wing.hpp"
#include "sim/multirotor.hpp"

namespace marl::sim {
namespace {

std::shared_ptr<const TeamModel> team(std::vector<std::string> kinds) {
  auto m = std::make_shared<TeamModel>();
  for (const auto& kind : kinds) m->vehicles.push_back(default_vehicle(kind));
  m->base = Vec3(-1000, -1000, 0);  // out of the way unless a test needs it
  return m;
}

BodyState at(Vec3 p, Vec3 v = Vec3::Zero(), double yaw = 0) {
  BodyState s;
  s.position = p;
  s.velocity = v;
  s.rotation = Eigen::AngleAxisd(yaw, Vec3::UnitZ()).toRotationMatrix();
  return s;
}

BodyState cruising(const FixedWingParams& p, Vec3 position, double course) {
  return level_cruise(p, position, course);
}

TEST(World, FreeFallMatchesGravity) {
  // With an empty tank the vehicle produces no force: z(t) = z0 - g t^2 / 2 under ODE's
  // semi-implicit Euler, which is exact in velocity and off by g dt t / 2 in position.
  auto m = std::make_shared<TeamModel>(*team({"multirotor"}));
  auto model = std::const_pointer_cast<TeamModel>(m);
  auto empty = std::make_shared<MultiRotorParams>();
  empty->energy_capacity = 0;
  empty->refuel_power = 0;
  model->vehicles[0] = empty;
  model->base = Vec3(0, 0, 0);  // at base: an empty tank here is not a crash
  model->base_radius = 1e9;
  World w(model);
  const BodyState start = at(Vec3(0, 0, 100));
  w.reset({&start, 1});
  const Goal g{Vec3(0, 0, 100), 0};
  for (int k = 0; k < 200; ++k) w.step({&g, 1});
  const double t = 2.0, dt = model->physics_dt;
  EXPECT_NEAR(w.body(0).velocity.z(), -kGravity * t, 1e-9);
  EXPECT_NEAR(w.body(0).position.z(), 100 - kGravity * t * t / 2 - kGravity * dt * t / 2, 1e-9);
  EXPECT_NEAR(w.body(0).position.x(), 0, 1e-12);
}

TEST(World, MultiRotorHoldsHoverWithinTwoCentimetres) {
  World w(team({"multirotor"}));
  const Vec3 hover(0, 0, 30);
  const BodyState start = at(hover);
  w.reset({&start, 1});
  const Goal g{hover, 0};
  double worst = 0;
  for (int k = 0; k < 1000; ++k) {  // 10 s at 100 Hz
    w.step({&g, 1});
    worst = std::max(worst, (w.body(0).position - hover).norm());
  }
  EXPECT_LT(worst, 0.02);
  EXPECT_EQ(w.crash(0), Crash::None);
}

TEST(World, MultiRotorRecoversFromAKick) {
  World w(team({"multirotor"}));
  const Vec3 hover(0, 0, 30);
  BodyState start = at(hover, Vec3(2, -1, 0.5));
  start.rates = Vec3(1.0, -0.5, 0.3);
  w.reset({&start, 1});
  const Goal g{hover, 0};
  for (int k = 0; k < 1000; ++k) w.step({&g, 1});
  EXPECT_LT((w.body(0).position - hover).norm(), 0.05);
  EXPECT_LT(w.body(0).velocity.norm(), 0.05);
}

// Each type reaches a waypoint 50 m away at its altitude without crashing, within a stated time:
// multi-rotor and helicopter come within 1 m, the fixed-wing passes within its loiter circle
// (it cannot stop there).
struct WaypointCase {
  std::string type;
  double seconds;  // stated time
  double radius;   // how close counts as reached
};

void PrintTo(const WaypointCase& c, std::ostream* os) {
  *os << c.type << " within " << c.radius << " m in " << c.seconds << " s";
}

class Waypoint : public ::testing::TestWithParam<WaypointCase> {};

TEST_P(Waypoint, ReachesAWaypointFiftyMetresAway) {
  const WaypointCase c = GetParam();
  auto model = team({c.type});
  World w(model);
  const Vec3 start_position(0, 0, 40);
  const BodyState start =
      c.type == "fixed_wing"
          ? cruising(params_of<FixedWingParams>(model->vehicles[0]), start_position, 0)
          : at(start_position);
  w.reset({&start, 1});
  // The fixed-wing's waypoint is 50 m ahead and to the side; it must turn to it.
  const Vec3 target = start_position + Vec3(30, 40, 0);
  const Goal g{target, 0};
  double reached_at = -1;
  for (int k = 0; k < static_cast<int>(c.seconds * 100); ++k) {
    w.step({&g, 1});
    ASSERT_EQ(w.crash(0), Crash::None) << "at " << w.time() << " s";
    if (reached_at < 0 && (w.body(0).position - target).norm() < c.radius) reached_at = w.time();
  }
  EXPECT_GT(reached_at, 0) << c.type << " never came within " << c.radius;
  if (c.type != "fixed_wing") {
    EXPECT_LT((w.body(0).position - target).norm(), 0.1) << "holds the waypoint at the end";
  }
}

INSTANTIATE_TEST_SUITE_P(EveryType, Waypoint,
                         ::testing::Values(WaypointCase{"multirotor", 15.0, 1.0},
                                           WaypointCase{"helicopter", 15.0, 1.0},
                                           WaypointCase{"fixed_wing", 30.0, 125.0}),
                         [](const auto& info) { return info.param.type; });

TEST(World, FixedWingNeverDropsBelowStallSpeed) {
  auto model = team({"fixed_wing"});
  const FixedWingParams& p = params_of<FixedWingParams>(model->vehicles[0]);
  const double stall = p.stall_speed();
  EXPECT_GT(stall, 12);
  EXPECT_LT(stall, p.min_speed);
  World w(model);
  const BodyState start = cruising(p, Vec3(0, 0, 60), 0);
  w.reset({&start, 1});
  // A hard sequence: a climb of 40 m, a reversal and a loiter, three minutes.
  const Goal goals[] = {{Vec3(300, 0, 100), 0}, {Vec3(-200, 50, 100), 0}, {Vec3(0, 0, 60), 0}};
  double slowest = 1e9, lowest = 1e9;
  for (int k = 0; k < 18000; ++k) {
    const Goal& g = goals[std::min(2, k / 4000)];
    w.step({&g, 1});
    ASSERT_EQ(w.crash(0), Crash::None) << "at " << w.time() << " s";
    slowest = std::min(slowest, air_data(w.body(0)).airspeed);
    lowest = std::min(lowest, w.body(0).position.z());
  }
  EXPECT_GT(slowest, stall);
  EXPECT_GT(lowest, 40);
  // It ends on the loiter circle.
  const double r = (w.body(0).position.head<2>() - Eigen::Vector2d(0, 0)).norm();
  EXPECT_NEAR(r, p.loiter_radius, 10);
}

TEST(World, EnergyDecreasesWhileFlyingAndRefillsAtBase) {
  auto m = std::make_shared<TeamModel>(*team({"multirotor"}));
  m->base = Vec3(0, 0, 0);
  m->base_radius = 10;
  World w(m);
  const BodyState start = at(Vec3(100, 0, 20));
  w.reset({&start, 1});
  const Goal away{Vec3(100, 0, 20), 0};
  for (int k = 0; k < 1000; ++k) w.step({&away, 1});
  const double full = m->vehicles[0]->energy_capacity;
  const double drawn = full - w.energy(0);
  // Hover power of the 1.5 kg frame by momentum theory: 4 (mg/4)^1.5 / sqrt(2 rho A) / eta.
  const double f = 1.5 * kGravity / 4;
  const double hover_power =
      4 * std::pow(f, 1.5) / std::sqrt(2 * 1.225 * std::numbers::pi * 0.127 * 0.127) / 0.7;
  EXPECT_NEAR(drawn / 10.0, hover_power, 0.02 * hover_power);
  EXPECT_NEAR(w.energy_used(0), drawn, 1e-6);
  const Goal home{Vec3(0, 0, 5), 0};
  for (int k = 0; k < 6000; ++k) w.step({&home, 1});
  EXPECT_TRUE(w.at_base(0));
  EXPECT_DOUBLE_EQ(w.energy(0), full);
}

TEST(World, AnEmptyTankAwayFromBaseIsACrash) {
  auto m = std::make_shared<TeamModel>(*team({"multirotor"}));
  auto small = std::make_shared<MultiRotorParams>();
  small->energy_capacity = 500;  // J: under 5 s of hover
  m->vehicles[0] = small;
  World w(m);
  const BodyState start = at(Vec3(0, 0, 20));
  w.reset({&start, 1});
  const Goal g{Vec3(0, 0, 20), 0};
  int steps = 0;
  while (w.crash(0) == Crash::None && steps < 2000) {
    w.step({&g, 1});
    ++steps;
  }
  EXPECT_EQ(w.crash(0), Crash::Energy);
  EXPECT_NEAR(steps, 500 / 116.0 * 100, 40);
}

TEST(World, CloseVehiclesCollideAndFastGroundContactCrashes) {
  World w(team({"multirotor", "helicopter"}));
  const BodyState starts[] = {at(Vec3(0, 0, 20)), at(Vec3(20, 0, 20))};
  w.reset(starts);
  // Both fly to the same point.
  const Goal goals[] = {{Vec3(10, 0, 20), 0}, {Vec3(10, 0, 20), 0}};
  for (int k = 0; k < 1000 && !w.any_crash(); ++k) w.step(goals);
  EXPECT_EQ(w.crash(0), Crash::Collision);
  EXPECT_EQ(w.crash(1), Crash::Collision);
  EXPECT_GT((w.body(0).position - w.body(1).position).norm(), 2.0);

  World fall(team({"multirotor"}));
  const BodyState high = at(Vec3(0, 0, 20));
  fall.reset({&high, 1});
  const Goal into_ground{Vec3(0, 0, -50), 0};  // descends at the speed limit
  for (int k = 0; k < 2000 && !fall.any_crash(); ++k) fall.step({&into_ground, 1});
  EXPECT_EQ(fall.crash(0), Crash::Ground);
  EXPECT_LT(fall.body(0).position.z(), 0.5);
}

TEST(World, ASlowTouchdownLands) {
  World w(team({"multirotor"}));
  const BodyState start = at(Vec3(0, 0, 5));
  w.reset({&start, 1});
  const Goal ground{Vec3(0, 0, -0.5), 0};  // half a metre below the ground: it touches down
  for (int k = 0; k < 2000; ++k) w.step({&ground, 1});
  EXPECT_EQ(w.crash(0), Crash::None);
  EXPECT_GE(w.body(0).position.z(), 0.0);
  EXPECT_LT(w.body(0).position.z(), 0.05);
}

TEST(World, FixedWingTouchingTheGroundCrashes) {
  auto model = team({"fixed_wing"});
  World w(model);
  const BodyState start =
      cruising(params_of<FixedWingParams>(model->vehicles[0]), Vec3(0, 0, 30), 0);
  w.reset({&start, 1});
  const Goal below{Vec3(2000, 0, -100), 0};
  for (int k = 0; k < 10000 && !w.any_crash(); ++k) w.step({&below, 1});
  EXPECT_EQ(w.crash(0), Crash::Ground);
}

// wrap_angle takes fmod's remainder by a subtraction where it can: the same bits as the call.
TEST(Attitude, WrapAngleIsFmodsRemainderToTheBit) {
  const auto by_fmod = [](double a) {
    a = std::fmod(a + std::numbers::pi, 2 * std::numbers::pi);
    if (a <= 0) a += 2 * std::numbers::pi;
    return a - std::numbers::pi;
  };
  std::vector<double> angles = {0.0,
                                -0.0,
                                std::numbers::pi,
                                -std::numbers::pi,
                                3 * std::numbers::pi,
                                -3 * std::numbers::pi,
                                2 * std::numbers::pi,
                                -2 * std::numbers::pi,
                                5 * std::numbers::pi,
                                -5 * std::numbers::pi,
                                1e300,
                                -1e300,
                                std::nextafter(std::numbers::pi, 0.0),
                                std::nextafter(3 * std::numbers::pi, 0.0),
                                std::nextafter(3 * std::numbers::pi, 10.0),
                                4.9e-324};
  Rng rng(1);
  for (int k = 0; k < 200000; ++k) angles.push_back((rng.uniform() - 0.5) * 40);
  for (int k = 0; k < 2000; ++k) angles.push_back(std::ldexp(rng.uniform() - 0.5, k % 60));
  for (double a : angles) {
    const double got = wrap_angle(a), want = by_fmod(a);
    ASSERT_EQ(std::memcmp(&got, &want, sizeof got), 0) << a << ": " << got << " against " << want;
  }
  EXPECT_TRUE(std::isnan(wrap_angle(std::nan(""))));
  EXPECT_TRUE(std::isnan(wrap_angle(INFINITY)));
}

}  // namespace
}  // namespace marl::sim
