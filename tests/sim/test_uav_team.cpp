// The UAV team mission: golden-hash determinism, observations, surveillance ages, relays,
// crashes and the vehicle file.
#include "sim/fixed_wing.hpp"
#include "sim/helicopter.hpp"
#include "sim/multirotor.hpp"
#include "sim/uav_team.hpp"

#include <gtest/gtest.h>

#include <cstring>
#include <fstream>

#include "core/cpu.hpp"
#include "core/error.hpp"
#include "sim/fixed_wing.hpp"
#include "sim/helicopter.hpp"
#include "sim/multirotor.hpp"
#include "sim/vehicle_file.hpp"
#include "test_support.hpp"

namespace marl::sim {
namespace {

// FNV-1a over the bytes of doubles, in order.
struct Fnv {
  std::uint64_t h = 1469598103934665603ull;
  void add(double v) {
    unsigned char bytes[sizeof v];
    std::memcpy(bytes, &v, sizeof v);
    for (unsigned char b : bytes) h = (h ^ b) * 1099511628211ull;
  }
};

UavTeamDef three_types() {
  UavTeamDef d;
  d.team = {"multirotor", "helicopter", "fixed_wing"};
  d.rows = 3;
  d.cols = 4;
  d.cell_size = 250;
  d.sensor_radius = 130;
  d.decision_seconds = 10;
  d.max_decisions = 30;
  d.start_jitter = 10;
  return d;
}

// A whole episode of the scripted patrol, hashed after every decision: every vehicle's
// position, velocity, orientation and energy, the cell ages and the rewards.
std::uint64_t episode_hash(const UavTeamDef& def, std::uint64_t seed, int* decisions = nullptr) {
  UavTeam env(std::make_shared<const UavTeamModel>(def));
  Rng rng(seed);
  env.reset(rng);
  std::vector<int> action(static_cast<std::size_t>(env.num_agents()));
  std::vector<double> rewards(action.size());
  Fnv fnv;
  StepStatus status;
  do {
    env.heuristic_action(action);
    status = env.step(action, rewards, rng);
    for (int i = 0; i < env.num_agents(); ++i) {
      const BodyState& b = env.world().body(i);
      for (int k = 0; k < 3; ++k) {
        fnv.add(b.position[k]);
        fnv.add(b.velocity[k]);
        fnv.add(b.rates[k]);
      }
      for (int k = 0; k < 9; ++k) fnv.add(b.rotation(k / 3, k % 3));
      fnv.add(env.world().energy(i));
    }
    for (int r = 0; r < def.rows; ++r) {
      for (int c = 0; c < def.cols; ++c) fnv.add(env.age(r, c));
    }
    for (double r : rewards) fnv.add(r);
  } while (!status.terminated && !status.truncated);
  if (decisions) *decisions = env.decisions();
  return fnv.h;
}

TEST(UavTeam, GoldenHashOfAThreeVehicleEpisode) {
  int decisions = 0;
  const std::uint64_t h = episode_hash(three_types(), 7, &decisions);
  EXPECT_EQ(decisions, 30) << "the patrol crashed";
  EXPECT_EQ(episode_hash(three_types(), 7), h);
  EXPECT_NE(episode_hash(three_types(), 8), h);  // the start jitter comes from the seed
  // Pinned per instruction-set level: the vehicles' small fixed-size Eigen products use the
  // vector width and FMA of the build (docs/design.md, "Builds and determinism"). At the x86-64
  // level GCC and clang, Release and sanitizer builds agree bit for bit.
  const CpuFeatures& f = build_cpu_features();
  if (!f.avx) {
    EXPECT_EQ(h, 5554774268622191514ull) << "x86-64 (SSE2) golden; got " << h;
  } else if (f.avx512f && f.fma) {
    EXPECT_EQ(h, 9697329289706128779ull) << "AVX-512 + FMA golden; got " << h;
  } else {
    GTEST_SKIP() << "no golden hash pinned for a build for " << build_cpu_description()
                 << " (this one: " << h << "); determinism was checked above";
  }
}

TEST(UavTeam, ShapesAndFeatures) {
  UavTeam env(std::make_shared<const UavTeamModel>(three_types()));
  Rng rng(1);
  env.reset(rng);
  EXPECT_EQ(env.num_agents(), 3);
  EXPECT_EQ(env.num_actions(0), 6);
  EXPECT_EQ(env.state_shape(), std::vector<int>{3 * 9 + 12});
  EXPECT_EQ(env.observation_shape(1), std::vector<int>{9 + 2 * 4 + 9});
  std::vector<float> state(3 * 9 + 12), obs(26);
  env.state(state);
  env.observe(0, obs);
  EXPECT_FLOAT_EQ(state[7], 1.0f);  // full energy
  EXPECT_FLOAT_EQ(state[8], 1.0f);  // at base
  EXPECT_FLOAT_EQ(obs[9], 1.0f);    // the others are visible without a comm range
  // The base is cell (0, 0): its south and west neighbours are outside the area.
  EXPECT_FLOAT_EQ(obs[17], -1.0f);
  EXPECT_FLOAT_EQ(obs[17 + 4], 0.0f);  // own cell, just seen
}

TEST(UavTeam, AgesGrowAndThePatrolSeesEveryCell) {
  UavTeamDef d;
  d.team = {"multirotor"};
  d.rows = 3;
  d.cols = 3;
  d.cell_size = 100;
  d.sensor_radius = 40;  // sees only the cell it is over
  d.decision_seconds = 10;
  d.max_decisions = 40;
  UavTeam env(std::make_shared<const UavTeamModel>(d));
  Rng rng(0);
  env.reset(rng);
  std::vector<int> a(1);
  std::vector<double> r(1);
  env.step(std::vector<int>{UavTeam::kLoiter}, r, rng);
  EXPECT_DOUBLE_EQ(env.age(0, 0), 0.0);
  EXPECT_NEAR(env.age(2, 2), 10.0, 1e-9);
  EXPECT_NEAR(r[0],
              -(8 * 10.0 / 9) / 10.0 -
                  (env.world().energy_used(0) / d.vehicles.at("multirotor")->energy_capacity),
              1e-9);
  std::vector<double> last_seen(9, -1);
  for (int k = 0; k < 30; ++k) {
    env.heuristic_action(a);
    env.step(a, r, rng);
    for (int c = 0; c < 9; ++c) {
      if (env.age(c / 3, c % 3) < d.decision_seconds) last_seen[static_cast<std::size_t>(c)] = k;
    }
  }
  for (int c = 0; c < 9; ++c) EXPECT_GE(last_seen[static_cast<std::size_t>(c)], 0) << "cell " << c;
}

TEST(UavTeam, RelaysLinkVehiclesBeyondRangeToTheBase) {
  UavTeamDef d;
  d.team = {"multirotor", "multirotor"};
  d.rows = 1;
  d.cols = 3;
  d.cell_size = 100;
  d.comm_range = 130;
  d.comm_penalty = 0.5;
  d.decision_seconds = 10;
  UavTeamDef free = d;
  free.comm_penalty = 0;
  UavTeam env(std::make_shared<const UavTeamModel>(d));
  UavTeam same(std::make_shared<const UavTeamModel>(free));
  Rng rng(0);
  env.reset(rng);
  same.reset(rng);
  std::vector<double> r(2), q(2);
  const auto both = [&](int a0, int a1) {
    const std::vector<int> a = {a0, a1};
    env.step(a, r, rng);
    same.step(a, q, rng);
  };
  // Both fly east: vehicle 0 stops over cell 1 (150 m out), vehicle 1 goes on to cell 2.
  both(UavTeam::kEast, UavTeam::kEast);
  both(UavTeam::kLoiter, UavTeam::kEast);
  both(UavTeam::kLoiter, UavTeam::kLoiter);
  EXPECT_FALSE((env.world().body(1).position - env.model().team()->base).norm() <= 130);
  EXPECT_TRUE(env.linked(0));
  EXPECT_TRUE(env.linked(1)) << "relayed through vehicle 0";
  EXPECT_DOUBLE_EQ(r[0], q[0]);
  both(UavTeam::kBase, UavTeam::kLoiter);
  both(UavTeam::kBase, UavTeam::kLoiter);
  EXPECT_TRUE(env.linked(0));
  EXPECT_FALSE(env.linked(1)) << "250 m out with no relay";
  // The team pays comm_penalty for the one unlinked vehicle, split over the two agents.
  EXPECT_NEAR(r[0] - q[0], -0.5 / 2, 1e-12);
}

TEST(UavTeam, ACrashEndsTheEpisodeWithThePenalty) {
  UavTeamDef d;
  d.team = {"multirotor", "multirotor"};
  d.altitude_step = 0;  // same start, same altitude: they collide at once
  d.crash_penalty = 50;
  UavTeam env(std::make_shared<const UavTeamModel>(d));
  Rng rng(0);
  env.reset(rng);
  std::vector<double> r(2);
  const StepStatus s = env.step(std::vector<int>{UavTeam::kLoiter, UavTeam::kLoiter}, r, rng);
  EXPECT_TRUE(s.terminated);
  EXPECT_EQ(env.world().crash(0), Crash::Collision);
  EXPECT_LT(r[0] + r[1], -50);
  EXPECT_THROW(env.step(std::vector<int>{0, 0}, r, rng), std::logic_error);
}

TEST(VehicleFile, TheShippedFileHoldsTheBuiltInModels) {
  const auto v = load_vehicle_file(testing::source_dir() / "configs/vehicles.yaml");
  ASSERT_EQ(v.size(), VehicleKindRegistry::global().entries().size());
  for (const std::string kind : {"multirotor", "helicopter", "fixed_wing"}) {
    const VehicleModel d = default_vehicle(kind);
    const VehicleModel& f = v.at(kind);
    EXPECT_EQ(f->kind(), kind);
    EXPECT_DOUBLE_EQ(f->mass, d->mass);
    EXPECT_DOUBLE_EQ(f->energy_capacity, d->energy_capacity) << kind;
    EXPECT_DOUBLE_EQ(f->refuel_power, d->refuel_power);
  }
  EXPECT_DOUBLE_EQ(params_of<MultiRotorParams>(v.at("multirotor")).k_thrust,
                   MultiRotorParams{}.k_thrust);
  EXPECT_DOUBLE_EQ(params_of<HelicopterParams>(v.at("helicopter")).hub_stiffness,
                   HelicopterParams{}.hub_stiffness);
  EXPECT_DOUBLE_EQ(params_of<FixedWingParams>(v.at("fixed_wing")).min_speed,
                   FixedWingParams{}.min_speed);
  EXPECT_DOUBLE_EQ(params_of<FixedWingParams>(v.at("fixed_wing")).loiter_radius,
                   FixedWingParams{}.loiter_radius);
  EXPECT_THROW(params_of<FixedWingParams>(v.at("multirotor")), std::logic_error);
  EXPECT_THROW(default_vehicle("blimp"), std::invalid_argument);
}

TEST(VehicleFile, BadFilesNameTheLineAndKey) {
  testing::TempDir dir;
  const auto check = [&](const std::string& text, const std::string& expected) {
    const auto path = dir.path() / "v.yaml";
    { std::ofstream(path) << text; }
    try {
      load_vehicle_file(path);
      ADD_FAILURE() << "accepted: " << text;
    } catch (const InputError& e) {
      EXPECT_NE(std::string(e.what()).find(expected), std::string::npos) << e.what();
    }
  };
  check("multirotor:\n  mass: 1.5\n  masss: 2\n", "v.yaml:3:3: error: multirotor.masss");
  check("fixed_wing:\n  min_speed: 12\n",
        "v.yaml:2:14: error: fixed_wing.min_speed: must be above");
  check("fixed_wing:\n  loiter_radius: 40\n", "fixed_wing.loiter_radius: tighter than");
  check("quadcopter:\n  mass: 1\n", "quadcopter");
  check("helicopter:\n  max_thrust: 30\n", "helicopter.max_thrust: the main rotor cannot lift");
}

}  // namespace
}  // namespace marl::sim
