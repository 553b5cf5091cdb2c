// The UAV team mission: golden-hash determinism, observations, surveillance ages, relays,
// crashes and the vehicle file.
#include "sim/fixed_wing.hpp"
#include "sim/helicopter.hpp"
#include "sim/multirotor.hpp"
#include "sim/uav_team.hpp"

#include <gtest/gtest.h>

#include <algorithm>
#include <cmath>
#include <cstring>
#include <fstream>

#include "core/cpu.hpp"
#include "core/error.hpp"
#include "core/evaluation.hpp"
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
  // One step for the whole team, as before each kind had its own: the golden hashes pin it.
  d.physics_dt = 0.01;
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
      for (int c = 0; c < def.cols; ++c) {
        fnv.add(env.age(r, c));
        // Beliefs and health enter only where they can differ from the truth and the start, so
        // the still-air episode keeps the hash it had before they existed.
        if (def.communication == Communication::Unlimited && def.comm_drop == 0) continue;
        for (int i = 0; i < env.num_agents(); ++i) fnv.add(env.belief(i, r, c));
      }
    }
    if (def.has_failures()) {
      for (int i = 0; i < env.num_agents(); ++i) fnv.add(env.sensor_ok(i) + 2 * env.actuator_ok(i));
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
    EXPECT_EQ(h, 16814927827433798636ull) << "x86-64 (SSE2) golden; got " << h;
  } else if (f.avx512f && f.fma) {
    EXPECT_EQ(h, 13514052526883995635ull) << "AVX-512 + FMA golden; got " << h;
  } else {
    GTEST_SKIP() << "no golden hash pinned for a build for " << build_cpu_description()
                 << " (this one: " << h << "); determinism was checked above";
  }
}

// The same mission with everything uncertain on: gusts, lossy range-limited links, missed
// detections and failures. Each draws from the one Rng, in a fixed order.
UavTeamDef uncertain_three_types() {
  UavTeamDef d = three_types();
  d.wind.speed = 3;
  d.wind.direction = 200;
  d.wind.gust_intensity = 1.5;
  d.wind.gust_vertical_intensity = 0.5;
  d.communication = Communication::Range;
  d.comm_range = 400;
  d.comm_drop = 0.2;
  d.detection_probability = 0.8;
  d.sensor_failure_rate = 20;
  d.actuator_failure_rate = 10;
  return d;
}

TEST(UavTeam, GoldenHashOfAnUncertainEpisode) {
  int decisions = 0;
  const std::uint64_t h = episode_hash(uncertain_three_types(), 7, &decisions);
  EXPECT_EQ(decisions, 30) << "the patrol crashed";
  EXPECT_EQ(episode_hash(uncertain_three_types(), 7), h);
  EXPECT_NE(episode_hash(uncertain_three_types(), 8), h);
  EXPECT_NE(episode_hash(three_types(), 7), h);
  const CpuFeatures& f = build_cpu_features();
  if (!f.avx) {
    EXPECT_EQ(h, 4507719238299727893ull) << "x86-64 (SSE2) golden; got " << h;
  } else if (f.avx512f && f.fma) {
    EXPECT_EQ(h, 393759941091982161ull) << "AVX-512 + FMA golden; got " << h;
  } else {
    GTEST_SKIP() << "no golden hash pinned for a build for " << build_cpu_description()
                 << " (this one: " << h << "); determinism was checked above";
  }
}

// With physics_dt left at 0 each kind flies at its own step (0.05 s for the rotorcraft, 0.01 s
// for the fixed-wing) on a world stepping at 0.01 s: every vehicle's flight is the same bytes as
// its flight alone in a world at its own step, since bodies do not touch.
TEST(UavTeam, EachKindFliesAtItsOwnStepAsItWouldAlone) {
  UavTeamDef d = three_types();
  d.physics_dt = 0;
  const UavTeamModel model(d);
  EXPECT_DOUBLE_EQ(model.physics_dt(), 0.01);
  EXPECT_EQ(model.team()->vehicle_steps, (std::vector<int>{5, 5, 1}));
  EXPECT_EQ(model.physics_steps_per_decision(), 1000);
  World team(model.team());
  std::vector<std::unique_ptr<World>> alone;
  std::vector<BodyState> starts;
  for (int i = 0; i < 3; ++i) {
    auto m = std::make_shared<TeamModel>(*model.team());
    m->vehicles = {model.team()->vehicles[static_cast<std::size_t>(i)]};
    m->physics_dt = m->vehicles[0]->physics_dt;
    m->vehicle_steps.clear();
    alone.push_back(std::make_unique<World>(m));
    starts.push_back(m->vehicles[0]->start_state(Vec3(100.0 * i, 0, 40 + 10 * i)));
    alone.back()->reset({&starts.back(), 1});
  }
  team.reset(starts);
  const std::vector<Goal> goals = {
      {Vec3(300, 200, 40), 0}, {Vec3(0, 300, 50), 0}, {Vec3(500, 400, 60), 0}};
  for (int k = 1; k <= 2000; ++k) {  // 20 s
    team.step(goals);
    for (int i = 0; i < 3; ++i) {
      const int span = model.team()->vehicle_steps[static_cast<std::size_t>(i)];
      if (k % span != 0) continue;
      World& w = *alone[static_cast<std::size_t>(i)];
      w.step({&goals[static_cast<std::size_t>(i)], 1});
      ASSERT_EQ(team.body(i).position, w.body(0).position) << "vehicle " << i << ", step " << k;
      ASSERT_EQ(team.body(i).velocity, w.body(0).velocity) << "vehicle " << i;
      ASSERT_EQ(team.body(i).rotation, w.body(0).rotation) << "vehicle " << i;
      ASSERT_EQ(team.energy(i), w.energy(0)) << "vehicle " << i;
    }
  }
  EXPECT_FALSE(team.any_crash());
  EXPECT_GT((team.body(0).position - starts[0].position).norm(), 100) << "the multi-rotor flew";
}

TEST(UavTeam, KindStepsThatDoNotDivideAreRefused) {
  UavTeamDef d = three_types();
  d.physics_dt = 0;
  auto odd = std::make_shared<MultiRotorParams>();
  odd->physics_dt = 0.015;
  d.vehicles["multirotor"] = odd;
  EXPECT_THROW(UavTeamModel{d}, std::invalid_argument);
  d.physics_dt = 0.00001;
  EXPECT_THROW(UavTeamModel{d}, std::invalid_argument);
  d.physics_dt = 0.02;  // one step for all: the kinds' own are not used
  EXPECT_NO_THROW(UavTeamModel{d});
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

// One multi-rotor over 3 x 3 cells of 100 m that sees only the cell it is over.
UavTeamDef one_cell_sensor() {
  UavTeamDef d;
  d.team = {"multirotor"};
  d.rows = 3;
  d.cols = 3;
  d.cell_size = 100;
  d.sensor_radius = 40;
  d.decision_seconds = 10;
  d.max_decisions = 40;
  return d;
}

TEST(UavTeam, AgesGrowAndThePatrolSeesEveryCell) {
  const UavTeamDef d = one_cell_sensor();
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

// The sensing reuses a footprint while its vehicle is too close to where it was computed for any
// cell centre to have crossed the edge; at every physics step the cells seen must still be
// exactly those whose centres some vehicle's footprint covers, by the distance test afresh.
TEST(UavTeam, TheCellsSeenAreThoseUnderAFootprintAtEveryPhysicsStep) {
  UavTeamDef d;
  d.team = {"multirotor", "helicopter", "fixed_wing", "multirotor"};
  d.rows = 10;
  d.cols = 10;
  d.cell_size = 100;
  d.sensor_radius = 60;
  d.decision_seconds = 10;
  d.max_decisions = 40;
  d.start_jitter = 10;
  UavTeam env(std::make_shared<const UavTeamModel>(d));
  long long checked = 0, entered = 0, mismatches = 0;
  std::vector<std::uint8_t> covered_before(100, 0);
  env.set_physics_observer([&](const UavTeam& e) {
    for (int row = 0; row < d.rows; ++row) {
      for (int col = 0; col < d.cols; ++col) {
        const double cx = (col + 0.5) * d.cell_size, cy = (row + 0.5) * d.cell_size;
        bool covered = false;
        for (int i = 0; i < e.num_agents(); ++i) {
          const Vec3& p = e.world().body(i).position;
          const double dx = cx - p.x(), dy = cy - p.y();
          covered |= dx * dx + dy * dy <= d.sensor_radius * d.sensor_radius;
        }
        const auto c = static_cast<std::size_t>(row * d.cols + col);
        entered += covered && !covered_before[c];
        covered_before[c] = covered;
        mismatches += covered != (e.age(row, col) == 0);
        ++checked;
      }
    }
  });
  Rng rng(3), detours(4);
  env.reset(rng);
  std::vector<int> action(4);
  std::vector<double> rewards(4);
  for (int k = 0; k < d.max_decisions && !env.world().any_crash(); ++k) {
    env.heuristic_action(action);
    if (k % 3 == 2) action[2] = static_cast<int>(detours.below(UavTeam::kBase));
    env.step(action, rewards, rng);
  }
  EXPECT_EQ(mismatches, 0);
  EXPECT_GT(checked, 1000000);
  EXPECT_GT(entered, 150) << "too few cells entered a footprint for the test to mean anything";
}

// What an evaluation reports of a mission beside the return (Environment::episode_metrics),
// against the same episode stepped here and measured through the mission's public state: the
// true ages at each decision's end, who is linked, the energy drawn and the crashes.
TEST(UavTeam, EpisodeMetricsAreWhatTheEpisodeShows) {
  UavTeamDef d;
  d.team = {"multirotor", "helicopter", "fixed_wing", "multirotor"};
  d.rows = d.cols = 10;
  d.cell_size = 100;
  d.sensor_radius = 60;
  d.decision_seconds = 10;
  d.max_decisions = 30;
  d.start_jitter = 10;
  d.communication = Communication::Range;
  d.comm_range = 250;
  const auto model = std::make_shared<const UavTeamModel>(d);
  UavTeam env(model);
  const JointPolicy patrol = [&env](const Environment&, std::span<int> a) {
    env.heuristic_action(a);
  };
  Rng rng(11);
  const ReturnStats stats = evaluate_policy(env, patrol, 1, 0.95, rng);
  ASSERT_EQ(stats.metric_names.size(), 4u + 2u * 4u);
  EXPECT_EQ(stats.metric_names[0], "mean_age");
  EXPECT_EQ(stats.metric_names[11], "linked_agent3");

  UavTeam again(model);
  Rng seeds(11);
  Rng episode = substream(seeds.next_u64(), 0);
  again.reset(episode);
  std::vector<int> action(4);
  std::vector<double> rewards(4);
  double mean_age_sum = 0, max_age = 0;
  std::vector<double> linked(4, 0.0);
  int decisions = 0, unlinked = 0;
  StepStatus status;
  do {
    again.heuristic_action(action);
    status = again.step(action, rewards, episode);
    ++decisions;
    double sum = 0;
    for (int row = 0; row < d.rows; ++row) {
      for (int col = 0; col < d.cols; ++col) {
        sum += again.age(row, col);
        max_age = std::max(max_age, again.age(row, col));
      }
    }
    mean_age_sum += sum / 100;
    for (int i = 0; i < 4; ++i) {
      linked[static_cast<std::size_t>(i)] += again.linked(i);
      unlinked += !again.linked(i);
    }
  } while (!status.terminated && !status.truncated);
  int covered = 0, crashes = 0;
  for (int row = 0; row < d.rows; ++row) {
    for (int col = 0; col < d.cols; ++col) covered += again.age(row, col) < again.world().time();
  }
  for (int i = 0; i < 4; ++i) crashes += again.world().crash(i) != Crash::None;
  const std::vector<double>& m = stats.metric_means;
  EXPECT_DOUBLE_EQ(m[0], mean_age_sum / decisions);
  EXPECT_DOUBLE_EQ(m[1], max_age);
  EXPECT_DOUBLE_EQ(m[2], covered / 100.0);
  EXPECT_DOUBLE_EQ(m[3], crashes);
  for (int i = 0; i < 4; ++i) {
    const auto ui = static_cast<std::size_t>(i);
    EXPECT_DOUBLE_EQ(m[4 + ui],
                     again.world().energy_used(i) / model->team()->vehicles[ui]->energy_capacity);
    EXPECT_DOUBLE_EQ(m[8 + ui], linked[ui] / decisions);
  }
  // The links of 250 m part some vehicles at some decisions, so the fractions mean something.
  EXPECT_GT(unlinked, 0);
  EXPECT_GT(covered, 50);
}

// A vehicle over one cell for a decision keeps resetting its age, one physics step at a time:
// its credit with a horizon of one decision is the fall in the mean age it caused (that cell
// 10 s younger than it would be: 10 s / 9 cells / 10 s per decision), less its energy.
TEST(UavTeamCredit, AVehicleIsCreditedTheAgeItReset) {
  UavTeamDef d = one_cell_sensor();
  d.credit_horizon = 1;
  UavTeam env(std::make_shared<const UavTeamModel>(d));
  ASSERT_TRUE(env.has_credit());
  Rng rng(0);
  env.reset(rng);
  std::vector<double> r(1), credit(1);
  env.step(std::vector<int>{UavTeam::kLoiter}, r, rng);
  env.credit(credit);
  const double energy = env.world().energy_used(0) / d.vehicles.at("multirotor")->energy_capacity;
  EXPECT_NEAR(credit[0], 10.0 / 9 / 10 - energy, 1e-9);
}

// Over a whole episode (the patrol and random moves, lossy links, missed detections, failures)
// the vehicles' credits with the default horizon add up to the team return plus
// age_weight x T (T + 1) / 2, what the return would be without a single sighting; with a
// horizon of one decision each step's credits are its reward plus the mean age before it plus
// one, the ages the team would have had if nobody had looked.
TEST(UavTeamCredit, CreditsAddUpToTheTeamReturn) {
  for (const UavTeamDef& base : {three_types(), uncertain_three_types()}) {
    for (const double horizon : {0.0, 1.0}) {
      UavTeamDef d = base;
      d.credit_horizon = horizon;
      d.age_weight = 1.5;
      UavTeam env(std::make_shared<const UavTeamModel>(d));
      Rng rng(7), moves(3);
      env.reset(rng);
      const auto n = static_cast<std::size_t>(env.num_agents());
      std::vector<int> action(n);
      std::vector<double> rewards(n), credit(n);
      double team_return = 0, credits = 0;
      StepStatus status;
      do {
        double mean_age = 0;
        for (int row = 0; row < d.rows; ++row) {
          for (int col = 0; col < d.cols; ++col) mean_age += env.age(row, col);
        }
        mean_age /= d.rows * d.cols * d.decision_seconds;
        env.heuristic_action(action);
        for (int& a : action) {
          if (moves.bernoulli(0.4)) a = static_cast<int>(moves.below(UavTeam::kNumActions));
        }
        status = env.step(action, rewards, rng);
        env.credit(credit);
        double reward = 0, step_credit = 0;
        for (std::size_t i = 0; i < n; ++i) {
          reward += rewards[i];
          step_credit += credit[i];
        }
        if (horizon == 1) {
          EXPECT_NEAR(step_credit, reward + d.age_weight * (mean_age + 1), 1e-9)
              << "decision " << env.decisions();
        }
        team_return += reward;
        credits += step_credit;
      } while (!status.terminated && !status.truncated);
      ASSERT_EQ(env.decisions(), d.max_decisions) << "a crash ended the episode";
      if (horizon == 0) {
        const double T = d.max_decisions;
        EXPECT_NEAR(credits, team_return + d.age_weight * T * (T + 1) / 2, 1e-7);
      }
    }
  }
}

// The closed patrol route passes every cell once, each step to a neighbouring cell, the last
// one next to the first again (no deadhead leg), along the rows or the columns, whichever
// number is even; the boustrophedon's last cell is a whole side away from its first. A closed
// route over odd rows and columns does not exist and is refused.
TEST(UavTeam, TheClosedPatrolRouteVisitsEveryCellOnceWithoutADeadheadLeg) {
  const auto adjacent = [](const UavTeamDef& d, int a, int b) {
    return std::abs(a / d.cols - b / d.cols) + std::abs(a % d.cols - b % d.cols) == 1;
  };
  for (const auto& [rows, cols] :
       std::vector<std::pair<int, int>>{{10, 10}, {4, 3}, {3, 4}, {2, 2}}) {
    UavTeamDef d;
    d.rows = rows;
    d.cols = cols;
    d.patrol = PatrolRoute::Cycle;
    const std::vector<int> route = patrol_route(d);
    ASSERT_EQ(route.size(), static_cast<std::size_t>(rows * cols));
    std::vector<int> sorted = route;
    std::sort(sorted.begin(), sorted.end());
    for (int c = 0; c < rows * cols; ++c) EXPECT_EQ(sorted[static_cast<std::size_t>(c)], c);
    for (std::size_t k = 0; k < route.size(); ++k) {
      EXPECT_TRUE(adjacent(d, route[k], route[(k + 1) % route.size()]))
          << rows << " x " << cols << ", step " << k;
    }
  }
  UavTeamDef d;
  d.rows = d.cols = 10;
  const std::vector<int> sweep = patrol_route(d);
  EXPECT_EQ(sweep.back(), 90);  // row 9 runs west to column 0: nine cells from the start
  d.rows = d.cols = 3;
  d.patrol = PatrolRoute::Cycle;
  EXPECT_THROW(UavTeamModel{d}, std::invalid_argument);
}

TEST(UavTeam, RelaysLinkVehiclesBeyondRangeToTheBase) {
  UavTeamDef d;
  d.team = {"multirotor", "multirotor"};
  d.rows = 1;
  d.cols = 3;
  d.cell_size = 100;
  d.communication = Communication::Range;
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

// Every cell's true age is the smallest of the vehicles' beliefs, whatever the links: a belief
// only ever takes values some vehicle saw, and the vehicle that saw a cell last holds the truth.
void expect_truth_is_the_least_belief(const UavTeam& env) {
  const UavTeamDef& d = env.model().def();
  for (int r = 0; r < d.rows; ++r) {
    for (int c = 0; c < d.cols; ++c) {
      double least = env.belief(0, r, c);
      for (int i = 1; i < env.num_agents(); ++i) least = std::min(least, env.belief(i, r, c));
      ASSERT_DOUBLE_EQ(least, env.age(r, c)) << "cell " << r << "," << c;
    }
  }
}

TEST(UavTeamBeliefs, UnlimitedCommunicationKeepsEveryBeliefEqualToTheTruth) {
  UavTeam env(std::make_shared<const UavTeamModel>(three_types()));
  Rng rng(3);
  env.reset(rng);
  std::vector<int> a(3);
  std::vector<double> r(3);
  for (int k = 0; k < 30; ++k) {
    env.heuristic_action(a);
    env.step(a, r, rng);
    for (int i = 0; i < 3; ++i) {
      for (int row = 0; row < 3; ++row) {
        for (int col = 0; col < 4; ++col) {
          ASSERT_EQ(env.belief(i, row, col), env.age(row, col)) << "decision " << k;
        }
      }
      EXPECT_TRUE(env.linked(i));
    }
  }
  EXPECT_GT(env.messages_sent(), 0);
  EXPECT_EQ(env.messages_lost(), 0);
}

// Two multi-rotors over a row of four 100 m cells, each seeing only the cell under it.
UavTeamDef row_of_cells(int vehicles, int cols) {
  UavTeamDef d;
  d.team.assign(static_cast<std::size_t>(vehicles), "multirotor");
  d.rows = 1;
  d.cols = cols;
  d.cell_size = 100;
  d.sensor_radius = 40;
  d.decision_seconds = 10;
  d.communication = Communication::Range;
  return d;
}

TEST(UavTeamBeliefs, WithoutLinksBeliefsDivergeFromTheTruth) {
  UavTeamDef d = row_of_cells(2, 4);
  d.comm_range = 0;
  UavTeam env(std::make_shared<const UavTeamModel>(d));
  Rng rng(0);
  env.reset(rng);
  std::vector<double> r(2);
  // Vehicle 0 stays over the base cell; vehicle 1 flies to cell 2 and stays there.
  for (int a1 : {UavTeam::kEast, UavTeam::kEast, UavTeam::kLoiter}) {
    env.step(std::vector<int>{UavTeam::kLoiter, a1}, r, rng);
    expect_truth_is_the_least_belief(env);
  }
  EXPECT_FALSE(env.hears(0, 1));
  EXPECT_FALSE(env.linked(1));
  EXPECT_DOUBLE_EQ(env.age(0, 2), 0.0);          // vehicle 1 is over it
  EXPECT_NEAR(env.belief(0, 0, 2), 30.0, 1e-9);  // vehicle 0 has never seen it
  EXPECT_DOUBLE_EQ(env.age(0, 0), 0.0);          // vehicle 0 is over the base cell
  EXPECT_GT(env.belief(1, 0, 0), 10.0);          // vehicle 1 left it two decisions ago
  EXPECT_NEAR(env.belief(1, 0, 3), 30.0, 1e-9);  // nobody has seen cell 3
  EXPECT_NEAR(env.age(0, 3), 30.0, 1e-9);
  // The decentralized observation reads the belief: vehicle 0's 3 x 3 window holds cell 1 east
  // of its own at the age vehicle 0 believes, not the truth.
  std::vector<float> obs(static_cast<std::size_t>(env.observation_shape(0)[0]));
  env.observe(0, obs);
  const float scale = static_cast<float>(d.decision_seconds * 4);
  EXPECT_FLOAT_EQ(obs[9 + 4 + 5], static_cast<float>(env.belief(0, 0, 1)) / scale);
  EXPECT_FLOAT_EQ(obs[9], 0.0f) << "the other vehicle is not heard";
}

TEST(UavTeamBeliefs, RelaysJoinTwoVehiclesOutOfRangeOfEachOther) {
  UavTeamDef d = row_of_cells(3, 5);
  d.comm_range = 130;  // a neighbour cell away (100 m), not two (200 m)
  UavTeam env(std::make_shared<const UavTeamModel>(d));
  Rng rng(0);
  env.reset(rng);
  std::vector<double> r(3);
  const auto step = [&](int a0, int a1, int a2) {
    env.step(std::vector<int>{a0, a1, a2}, r, rng);
    expect_truth_is_the_least_belief(env);
  };
  // Fan out to cells 2, 3 and 4: 0 and 2 are 200 m apart, 1 sits between them.
  const int e = UavTeam::kEast, l = UavTeam::kLoiter;
  step(e, e, e);
  step(e, e, e);
  step(l, e, e);
  step(l, l, e);
  step(l, l, l);
  const auto x = [&](int i) { return env.world().body(i).position.x(); };
  ASSERT_NEAR(x(0), 250, 5);
  ASSERT_NEAR(x(1), 350, 5);
  ASSERT_NEAR(x(2), 450, 5);
  EXPECT_GT((env.world().body(0).position - env.world().body(2).position).norm(), 130);
  EXPECT_TRUE(env.hears(0, 2)) << "relayed through vehicle 1";
  EXPECT_FALSE(env.linked(0)) << "the base is 200 m from the nearest vehicle";
  EXPECT_DOUBLE_EQ(env.belief(0, 0, 4), 0.0);  // what vehicle 2 sees, vehicle 0 knows
  // Vehicle 1 goes home: the chain breaks, and 0 no longer learns what 2 sees.
  step(l, UavTeam::kBase, l);
  step(l, UavTeam::kBase, l);
  step(l, UavTeam::kBase, l);
  EXPECT_FALSE(env.hears(0, 2));
  EXPECT_TRUE(env.linked(1));
  EXPECT_DOUBLE_EQ(env.age(0, 4), 0.0);
  EXPECT_GT(env.belief(0, 0, 4), 10.0);
}

TEST(UavTeamBeliefs, MessagesAreLostWithTheDropProbability) {
  UavTeamDef d = three_types();
  d.comm_drop = 0.3;
  UavTeam env(std::make_shared<const UavTeamModel>(d));
  Rng rng(5);
  env.reset(rng);
  std::vector<int> a(3);
  std::vector<double> r(3);
  bool some_belief_lags = false;
  for (int k = 0; k < 30; ++k) {
    env.heuristic_action(a);
    env.step(a, r, rng);
    expect_truth_is_the_least_belief(env);
    for (int i = 0; i < 3; ++i) some_belief_lags |= env.belief(i, 1, 1) != env.age(1, 1);
  }
  // 6 links (3 vehicles and the base) per exchange, 10 exchanges per decision, plus the reset's.
  ASSERT_EQ(env.messages_sent(), 6 * (30 * 10 + 1));
  const double n = static_cast<double>(env.messages_sent());
  const double lost = static_cast<double>(env.messages_lost()) / n;
  EXPECT_NEAR(lost, 0.3, 4 * std::sqrt(0.3 * 0.7 / n));
  EXPECT_TRUE(some_belief_lags);
}

// A lone multi-rotor hovering over the base cell: the pass that begins at reset is detected
// with detection_probability, and a detected cell stays seen (age 0) for the whole pass.
TEST(UavTeamUncertainty, CellsAreDetectedWithTheDetectionProbability) {
  UavTeamDef d;
  d.team = {"multirotor"};
  d.decision_seconds = 1;
  d.detection_probability = 0.6;
  const auto model = std::make_shared<const UavTeamModel>(d);
  const int trials = 400;
  int detected = 0;
  std::vector<double> r(1);
  for (int t = 0; t < trials; ++t) {
    UavTeam env(model);
    Rng rng(static_cast<std::uint64_t>(t));
    env.reset(rng);
    env.step(std::vector<int>{UavTeam::kLoiter}, r, rng);
    ASSERT_EQ(env.passes(), 1);
    const double a = env.age(0, 0);
    ASSERT_TRUE(a == 0.0 || std::abs(a - 1.0) < 1e-9) << a;
    detected += a == 0.0;
    ASSERT_EQ(env.detections(), a == 0.0 ? 1 : 0);
  }
  const double p = static_cast<double>(detected) / trials;
  EXPECT_NEAR(p, 0.6, 4 * std::sqrt(0.6 * 0.4 / trials));
}

TEST(UavTeamUncertainty, PartsFailAtTheirRatesAndTheBaseRepairsThem) {
  UavTeamDef d;
  d.team = {"multirotor"};
  d.decision_seconds = 5;
  d.sensor_failure_rate = 360;    // per hour: 1 - exp(-0.5) = 0.393 per 5 s decision
  d.actuator_failure_rate = 144;  // 1 - exp(-0.2) = 0.181
  const auto model = std::make_shared<const UavTeamModel>(d);
  EXPECT_NEAR(model->sensor_failure_per_decision(), 1 - std::exp(-0.5), 1e-12);
  EXPECT_NEAR(model->actuator_failure_per_decision(), 1 - std::exp(-0.2), 1e-12);
  const int trials = 300;
  int sensors = 0, actuators = 0;
  std::vector<double> r(1);
  std::vector<std::uint8_t> mask(UavTeam::kNumActions);
  for (int t = 0; t < trials; ++t) {
    UavTeam env(model);
    Rng rng(static_cast<std::uint64_t>(1000 + t));
    env.reset(rng);
    env.step(std::vector<int>{UavTeam::kEast}, r, rng);  // away from the base by its end
    ASSERT_FALSE(env.world().at_base(0));
    sensors += !env.sensor_ok(0);
    actuators += !env.actuator_ok(0);
    if (env.actuator_ok(0)) continue;
    // A failed actuator may only go home; asked to fly on, it flies home, and is repaired there.
    env.action_mask(0, mask);
    EXPECT_EQ(mask, (std::vector<std::uint8_t>{0, 0, 0, 0, 0, 1}));
    for (int k = 0; k < 4 && !env.actuator_ok(0); ++k) {
      env.step(std::vector<int>{UavTeam::kEast}, r, rng);
    }
    EXPECT_TRUE(env.actuator_ok(0) && env.sensor_ok(0)) << "not repaired at the base";
    EXPECT_TRUE(env.world().at_base(0));
  }
  const double ps = 1 - std::exp(-0.5), pa = 1 - std::exp(-0.2);
  EXPECT_NEAR(static_cast<double>(sensors) / trials, ps, 4 * std::sqrt(ps * (1 - ps) / trials));
  EXPECT_NEAR(static_cast<double>(actuators) / trials, pa, 4 * std::sqrt(pa * (1 - pa) / trials));
}

TEST(UavTeamUncertainty, AFailedSensorSeesNothingAndHealthIsObserved) {
  UavTeamDef d;
  d.team = {"multirotor"};
  d.rows = 1;
  d.cols = 3;
  d.cell_size = 100;
  d.sensor_radius = 40;
  d.sensor_failure_rate = 3.6e6;  // fails in the first decision for certain (1 - e^-10000)
  UavTeam env(std::make_shared<const UavTeamModel>(d));
  Rng rng(0);
  env.reset(rng);
  EXPECT_EQ(env.observation_shape(0), std::vector<int>{9 + 9 + 2});
  EXPECT_EQ(env.state_shape(), std::vector<int>{9 + 3 + 2});
  std::vector<double> r(1);
  env.step(std::vector<int>{UavTeam::kEast}, r, rng);
  ASSERT_FALSE(env.sensor_ok(0));
  env.step(std::vector<int>{UavTeam::kEast}, r, rng);  // over cell 2, blind
  EXPECT_NEAR(env.age(0, 2), 20.0, 1e-9);
  std::vector<float> obs(20), state(14);
  env.observe(0, obs);
  env.state(state);
  EXPECT_FLOAT_EQ(obs[18], 1.0f);  // actuator
  EXPECT_FLOAT_EQ(obs[19], 0.0f);  // sensor
  EXPECT_FLOAT_EQ(state[13], 0.0f);
}

// The map's pixel (h, w) is centred at (x + (w + 1/2 - W/2) 2R/W, y + (h + 1/2 - H/2) 2R/H)
// around the vehicle at (x, y).
TEST(UavTeamObservations, MapsAreTheBeliefsAndTeamAroundTheVehicle) {
  UavTeamDef d = row_of_cells(2, 4);
  d.rows = 2;
  d.comm_range = 500;
  d.observation = ObservationKind::Map;
  d.map_height = 16;
  d.map_width = 16;
  d.map_radius = 200;  // 25 m pixels
  UavTeam env(std::make_shared<const UavTeamModel>(d));
  Rng rng(0);
  env.reset(rng);
  ASSERT_EQ(env.observation_shape(0), (std::vector<int>{5, 16, 16}));
  std::vector<double> r(2);
  env.step(std::vector<int>{UavTeam::kLoiter, UavTeam::kEast}, r, rng);
  env.step(std::vector<int>{UavTeam::kLoiter, UavTeam::kLoiter}, r, rng);
  std::vector<float> map(5 * 16 * 16);
  env.observe(0, map);
  const Vec3 own = env.world().body(0).position;
  const auto plane = [&](int channel, int h, int w) {
    return map[static_cast<std::size_t>((channel * 16 + h) * 16 + w)];
  };
  const double scale = 10.0 * 8;  // decision_seconds x cells
  int outside = 0, base = 0;
  for (int h = 0; h < 16; ++h) {
    for (int w = 0; w < 16; ++w) {
      const double x = own.x() + (w + 0.5 - 8) * 25, y = own.y() + (h + 0.5 - 8) * 25;
      const bool out = x < 0 || y < 0 || x >= 400 || y >= 200;
      EXPECT_EQ(plane(3, h, w), out ? 1.0f : 0.0f) << h << "," << w;
      outside += out;
      const double age =
          out ? 0.0 : env.belief(0, static_cast<int>(y / 100), static_cast<int>(x / 100));
      EXPECT_FLOAT_EQ(plane(0, h, w), static_cast<float>(age / scale)) << h << "," << w;
      const bool in_base = std::hypot(x - 50, y - 50) <= 25;
      EXPECT_EQ(plane(2, h, w), in_base ? 1.0f : 0.0f);
      base += in_base;
      EXPECT_FLOAT_EQ(plane(4, h, w), static_cast<float>(env.world().energy_fraction(0)));
    }
  }
  EXPECT_GT(outside, 0);
  EXPECT_GT(base, 0);
  // Cell (1, 0), north of the base, was never seen: its pixels hold 20 s.
  EXPECT_FLOAT_EQ(plane(0, 11, 7), static_cast<float>(20.0 / scale));
  // The team-mate, heard, about 100 m east: one pixel, in the column of its offset.
  const Vec3 mate = env.world().body(1).position;
  ASSERT_NEAR(mate.x() - own.x(), 100, 5);
  const int mw = static_cast<int>(std::floor((mate.x() - own.x()) / 25 + 8));
  const int mh = static_cast<int>(std::floor((mate.y() - own.y()) / 25 + 8));
  EXPECT_EQ(mw, 12);
  float ones = 0;
  for (int k = 0; k < 256; ++k) ones += map[256 + static_cast<std::size_t>(k)];
  EXPECT_EQ(ones, 1.0f);
  EXPECT_EQ(plane(1, mh, mw), 1.0f);
}

TEST(UavTeamObservations, AMapShowsOnlyTheTeamMatesHeard) {
  UavTeamDef d = row_of_cells(2, 3);
  d.comm_range = 0;
  d.observation = ObservationKind::Map;
  d.map_channels = {MapChannel::Teammates};
  d.map_radius = 150;
  UavTeam env(std::make_shared<const UavTeamModel>(d));
  Rng rng(0);
  env.reset(rng);
  std::vector<float> map(256);
  env.observe(0, map);
  EXPECT_EQ(std::count(map.begin(), map.end(), 1.0f), 0) << "no links at range 0";
  UavTeamDef heard = d;
  heard.comm_range = 100;
  UavTeam env2(std::make_shared<const UavTeamModel>(heard));
  env2.reset(rng);
  env2.observe(0, map);
  EXPECT_EQ(std::count(map.begin(), map.end(), 1.0f), 1);
  EXPECT_EQ(map[8 * 16 + 8], 1.0f) << "10 m above: the centre pixel";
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
    EXPECT_DOUBLE_EQ(f->physics_dt, d->physics_dt) << kind;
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
