// The evidence for each vehicle kind's physics step: at every candidate step, how far the
// vehicle's flight departs from the same flight at a step four times finer than the old
// default (0.0025 s), the fixed-wing's trimmed cruise against its test's limits, its loiter
// (a held turn) against its radius, and the
// scripted patrol's return and cost per decision on configs/uav_area10.yaml's mission at
// n = 4 and 8, at one step for the team and at each kind's own (the default). Prints markdown
// tables (docs/benchmarks.md, "The physics step").
//
//   physics_step [--episodes 3]
#include <chrono>
#include <cmath>
#include <cstdio>
#include <cstdlib>
#include <cstring>
#include <memory>
#include <string>
#include <vector>

#include "core/rng.hpp"
#include "sim/fixed_wing.hpp"
#include "sim/uav_team.hpp"
#include "sim/world.hpp"

namespace {

using namespace marl;
using namespace marl::sim;

constexpr double kReferenceDt = 0.0025;
const double kCandidates[] = {0.005, 0.01, 0.02, 0.025, 0.05, 0.1};

std::shared_ptr<const TeamModel> alone(const std::string& kind, double dt) {
  auto m = std::make_shared<TeamModel>();
  m->vehicles.push_back(default_vehicle(kind));
  m->base = Vec3(-1e5, -1e5, 0);
  m->physics_dt = dt;
  return m;
}

struct Flight {
  std::vector<Vec3> track;  // one point per second
  double energy = 0;        // J used
  bool crashed = false;
};

// A square circuit of 300 m legs at 50 m, 25 s per waypoint, flown as the mission flies:
// the vehicle's controller to one goal after another.
Flight circuit(const std::string& kind, double dt) {
  World w(alone(kind, dt));
  const BodyState start = default_vehicle(kind)->start_state(Vec3(0, 0, 50));
  w.reset({&start, 1});
  const Vec3 corners[] = {{300, 0, 50}, {300, 300, 50}, {0, 300, 50}, {0, 0, 50}};
  const auto per_second = static_cast<int>(std::lround(1 / dt));
  Flight f;
  for (const Vec3& c : corners) {
    const Goal goal{c, 0};
    for (int s = 0; s < 25; ++s) {
      for (int k = 0; k < per_second; ++k) w.step({&goal, 1});
      f.track.push_back(w.body(0).position);
    }
  }
  f.energy = w.energy_used(0);
  f.crashed = w.crash(0) != Crash::None;
  return f;
}

// FixedWing.ATrimmedCruiseHoldsAirspeedAndAltitudeForAMinute under the autopilot.
void cruise(double dt, double& worst_speed, double& worst_height) {
  const auto p = params_of<FixedWingParams>(default_vehicle("fixed_wing"));
  World w(alone("fixed_wing", dt));
  const BodyState start = level_cruise(p, Vec3(0, 0, 100), 0.3);
  w.reset({&start, 1});
  const Goal ahead{Vec3(1e5 * std::cos(0.3), 1e5 * std::sin(0.3), 100), 0};
  worst_speed = worst_height = 0;
  for (int k = 0, steps = static_cast<int>(std::lround(60 / dt)); k < steps; ++k) {
    w.step({&ahead, 1});
    worst_speed = std::max(worst_speed, std::abs(w.body(0).velocity.norm() - p.cruise_speed));
    worst_height = std::max(worst_height, std::abs(w.body(0).position.z() - 100));
  }
}

// The fixed-wing's loiter: 30 s to settle into the circle around its goal, then 60 s of
// turning (a bank held through every step): the mean and spread of its distance from the goal
// against the loiter radius, and its worst height error.
void loiter(double dt, double& mean_radius, double& radius_sd, double& worst_height) {
  const auto p = params_of<FixedWingParams>(default_vehicle("fixed_wing"));
  World w(alone("fixed_wing", dt));
  const BodyState start = level_cruise(p, Vec3(0, 0, 100), 0);
  w.reset({&start, 1});
  const Goal centre{Vec3(0, 0, 100), 0};
  for (int k = 0, steps = static_cast<int>(std::lround(30 / dt)); k < steps; ++k)
    w.step({&centre, 1});
  std::vector<double> radii;
  worst_height = 0;
  for (int k = 0, steps = static_cast<int>(std::lround(60 / dt)); k < steps; ++k) {
    w.step({&centre, 1});
    radii.push_back(w.body(0).position.head<2>().norm());
    worst_height = std::max(worst_height, std::abs(w.body(0).position.z() - 100));
  }
  mean_radius = radius_sd = 0;
  for (double r : radii) mean_radius += r / static_cast<double>(radii.size());
  for (double r : radii) radius_sd += (r - mean_radius) * (r - mean_radius);
  radius_sd = std::sqrt(radius_sd / static_cast<double>(radii.size() - 1));
}

UavTeamDef area10(int agents, double dt) {
  UavTeamDef d;
  const char* const kinds[] = {"multirotor", "helicopter", "fixed_wing", "multirotor"};
  d.team.clear();
  for (int i = 0; i < agents; ++i) d.team.emplace_back(kinds[i % 4]);
  d.rows = d.cols = 10;
  d.cell_size = 100;
  d.sensor_radius = 60;
  d.start_jitter = 10;
  d.physics_dt = dt;
  return d;
}

struct Patrol {
  double mean = 0, sd = 0;  // of the episodes' returns
  double ms = 0;            // per decision
};

// The patrol's episode returns over seeds 0 .. episodes - 1, and milliseconds per decision.
Patrol patrol(int agents, double dt, int episodes) {
  UavTeam env(std::make_shared<const UavTeamModel>(area10(agents, dt)));
  std::vector<int> joint(static_cast<std::size_t>(agents));
  std::vector<double> rewards(joint.size()), returns;
  long decisions = 0;
  const auto start = std::chrono::steady_clock::now();
  for (int e = 0; e < episodes; ++e) {
    Rng rng(static_cast<std::uint64_t>(e));
    env.reset(rng);
    StepStatus s;
    double total = 0;
    do {
      env.heuristic_action(joint);
      s = env.step(joint, rewards, rng);
      for (double r : rewards) total += r;
      ++decisions;
    } while (!s.terminated && !s.truncated);
    returns.push_back(total);
  }
  Patrol p;
  p.ms =
      std::chrono::duration<double, std::milli>(std::chrono::steady_clock::now() - start).count() /
      static_cast<double>(decisions);
  for (double r : returns) p.mean += r / episodes;
  for (double r : returns) p.sd += (r - p.mean) * (r - p.mean);
  p.sd = episodes > 1 ? std::sqrt(p.sd / (episodes - 1)) : 0.0;
  return p;
}

}  // namespace

int main(int argc, char** argv) {
  int episodes = 3;
  for (int i = 1; i < argc; ++i) {
    if (std::strcmp(argv[i], "--episodes") == 0 && i + 1 < argc) {
      episodes = std::atoi(argv[++i]);
    } else {
      std::fprintf(stderr, "physics_step: unknown argument %s (takes --episodes N)\n", argv[i]);
      return 2;
    }
  }
  if (episodes < 1) {
    std::fprintf(stderr, "physics_step: --episodes must be at least 1\n");
    return 2;
  }
  std::printf(
      "Circuit of 300 m legs at 50 m, 100 s: the largest distance (m) from the flight at "
      "%.4f s, and the energy used against it\n\n",
      kReferenceDt);
  std::printf("| vehicle |");
  for (double dt : kCandidates) std::printf(" %.3f s |", dt);
  std::printf("\n| --- |");
  for (std::size_t k = 0; k < std::size(kCandidates); ++k) std::printf(" --- |");
  std::printf("\n");
  for (const char* kind : {"multirotor", "helicopter", "fixed_wing"}) {
    const Flight ref = circuit(kind, kReferenceDt);
    std::printf("| %s |", kind);
    for (double dt : kCandidates) {
      const Flight f = circuit(kind, dt);
      double worst = 0;
      for (std::size_t s = 0; s < f.track.size(); ++s) {
        worst = std::max(worst, (f.track[s] - ref.track[s]).norm());
      }
      std::printf(" %.3f m, %+.2f%%%s |", worst, 100 * (f.energy / ref.energy - 1),
                  f.crashed ? " (crashed)" : "");
    }
    std::printf("\n");
  }
  std::printf(
      "\nFixed-wing trimmed cruise under the autopilot, 60 s (the test's limits: 0.5 m/s, "
      "1 m)\n\n| step | worst airspeed error | worst height error |\n| --- | --- | --- |\n");
  for (double dt : kCandidates) {
    double speed = 0, height = 0;
    cruise(dt, speed, height);
    std::printf("| %.3f s | %.4f m/s | %.4f m |\n", dt, speed, height);
  }
  std::printf(
      "\nFixed-wing loiter around its goal, 60 s after 30 s to settle (loiter radius %.0f m)\n\n"
      "| step | mean distance | its standard deviation | worst height error |\n"
      "| --- | --- | --- | --- |\n",
      params_of<FixedWingParams>(default_vehicle("fixed_wing")).loiter_radius);
  for (double dt : kCandidates) {
    double mean = 0, sd = 0, height = 0;
    loiter(dt, mean, sd, height);
    std::printf("| %.3f s | %.2f m | %.2f m | %.3f m |\n", dt, mean, sd, height);
  }
  std::printf(
      "\nThe patrol on configs/uav_area10.yaml's mission: mean return of %d episodes (seeds "
      "0-%d; the episodes' standard deviation) and ms per decision\n\n| step | n = 4 return | "
      "n = 4 ms | n = 8 return | n = 8 ms |\n| --- | --- | --- | --- | --- |\n",
      episodes, episodes - 1);
  // 0: each kind at its own step (the default), the world at the smallest.
  for (double dt : {0.0025, 0.005, 0.01, 0.02, 0.025, 0.05, 0.1, 0.0}) {
    const Patrol four = patrol(4, dt, episodes), eight = patrol(8, dt, episodes);
    const std::string step = dt > 0 ? std::to_string(dt).substr(0, 6) + " s" : "each kind's own";
    std::printf("| %s | %.2f (sd %.2f) | %.3f | %.2f (sd %.2f) | %.3f |\n", step.c_str(), four.mean,
                four.sd, four.ms, eight.mean, eight.sd, eight.ms);
  }
  return 0;
}
