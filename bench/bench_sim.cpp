// Real-time factor of the UAV team world: a 3-vehicle team (one multi-rotor, one helicopter,
// one fixed-wing) at 100 Hz physics on one core, flying a waypoint pattern with every
// controller active; and of the whole mission environment (sensor footprints and ages on top).
// The baseline in the same process is the bare ODE integration of three free bodies, which
// shows what the vehicle models and controllers add.
#include <benchmark/benchmark.h>
#include <ode/ode.h>

#include "sim/uav_team.hpp"

namespace {

using namespace marl::sim;

std::shared_ptr<const TeamModel> team() {
  auto m = std::make_shared<TeamModel>();
  for (const char* kind : {"multirotor", "helicopter", "fixed_wing"}) {
    m->vehicles.push_back(default_vehicle(kind));
  }
  return m;
}

void BM_TeamWorld(benchmark::State& state) {
  World w(team());
  std::vector<BodyState> starts(3);
  for (int i = 0; i < 3; ++i)
    starts[static_cast<std::size_t>(i)].position = Vec3(0, 0, 40 + 10 * i);
  starts[2].velocity = Vec3(25, 0, 0);
  const std::vector<Goal> pattern[2] = {
      {{Vec3(100, 0, 40), 0}, {Vec3(0, 100, 50), 0}, {Vec3(400, 0, 60), 0}},
      {{Vec3(0, 0, 40), 0}, {Vec3(0, 0, 50), 0}, {Vec3(0, 0, 60), 0}}};
  w.reset(starts);
  long steps = 0;
  for (auto _ : state) {
    w.step(pattern[(steps / 2000) % 2]);
    ++steps;
    if (steps % 20000 == 0) w.reset(starts);
  }
  state.counters["real_time_factor"] =
      benchmark::Counter(static_cast<double>(steps) * 0.01, benchmark::Counter::kIsRate);
}
BENCHMARK(BM_TeamWorld)->MinTime(1.0);

void BM_MissionEnvironment(benchmark::State& state) {
  UavTeamDef d;
  d.team = {"multirotor", "helicopter", "fixed_wing"};
  d.rows = 3;
  d.cols = 4;
  d.cell_size = 250;
  d.sensor_radius = 130;
  d.decision_seconds = 10;
  d.max_decisions = 30;
  UavTeam env(std::make_shared<const UavTeamModel>(d));
  marl::Rng rng(1);
  env.reset(rng);
  std::vector<int> a(3);
  std::vector<double> r(3);
  long decisions = 0;
  for (auto _ : state) {
    env.heuristic_action(a);
    const marl::StepStatus s = env.step(a, r, rng);
    ++decisions;
    if (s.terminated || s.truncated) env.reset(rng);
  }
  state.counters["real_time_factor"] = benchmark::Counter(
      static_cast<double>(decisions) * d.decision_seconds, benchmark::Counter::kIsRate);
}
BENCHMARK(BM_MissionEnvironment)->MinTime(1.0);

// Baseline: three free rigid bodies under gravity, the same masses, dWorldStep at 100 Hz.
void BM_BareOde(benchmark::State& state) {
  dInitODE2(0);
  dWorldID world = dWorldCreate();
  dWorldSetGravity(world, 0, 0, -9.81);
  dBodyID bodies[3];
  const auto t = team();
  for (int i = 0; i < 3; ++i) {
    bodies[i] = dBodyCreate(world);
    dMass m;
    const Vec3 j = t->vehicles[static_cast<std::size_t>(i)]->inertia;
    dMassSetParameters(&m, t->vehicles[static_cast<std::size_t>(i)]->mass, 0, 0, 0, j.x(), j.y(),
                       j.z(), 0, 0, 0);
    dBodySetMass(bodies[i], &m);
  }
  long steps = 0;
  for (auto _ : state) {
    for (int i = 0; i < 3; ++i) {
      // A constant force and torque, so the integrator does the same work as with vehicles.
      dBodyAddForce(bodies[i], 0, 0, kGravity * t->vehicles[static_cast<std::size_t>(i)]->mass);
      dBodyAddRelTorque(bodies[i], 0.01, 0, 0);
    }
    dWorldStep(world, 0.01);
    ++steps;
  }
  state.counters["real_time_factor"] =
      benchmark::Counter(static_cast<double>(steps) * 0.01, benchmark::Counter::kIsRate);
  dWorldDestroy(world);
}
BENCHMARK(BM_BareOde)->MinTime(1.0);

}  // namespace

BENCHMARK_MAIN();
