// Real-time factor of the UAV team world: a 3-vehicle team (one multi-rotor, one helicopter,
// one fixed-wing) at 100 Hz physics on one core, flying a waypoint pattern with every
// controller active; and of the whole mission environment (sensor footprints and ages on top),
// at 3 vehicles over 3 x 4 cells and at the report's scale, 8 mixed vehicles over 10 x 10 cells
// with gusts, lossy range-limited links, missed detections and failures. The baselines in the
// same process are the bare integration of as many free bodies, by ODE's dWorldStep and by
// FreeBody (the world's integrator, the same bits), which show what the vehicle models,
// controllers and the mission add. Then the cost of one observation: the feature
// vector, and the egocentric map at 16 x 16 and 32 x 32.
#include <benchmark/benchmark.h>
#include <ode/ode.h>

#include "core/vector_environment.hpp"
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

// The scripted patrol on the mission `d`, episode after episode.
void fly_the_patrol(benchmark::State& state, const UavTeamDef& d) {
  UavTeam env(std::make_shared<const UavTeamModel>(d));
  marl::Rng rng(1);
  env.reset(rng);
  std::vector<int> a(d.team.size());
  std::vector<double> r(a.size());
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

void BM_MissionEnvironment(benchmark::State& state) {
  UavTeamDef d;
  d.team = {"multirotor", "helicopter", "fixed_wing"};
  d.rows = 3;
  d.cols = 4;
  d.cell_size = 250;
  d.sensor_radius = 130;
  d.decision_seconds = 10;
  d.max_decisions = 30;
  fly_the_patrol(state, d);
}
BENCHMARK(BM_MissionEnvironment)->MinTime(1.0);

UavTeamDef eight_over_ten_by_ten() {
  UavTeamDef d;
  d.team = {"multirotor", "helicopter", "fixed_wing", "multirotor",
            "helicopter", "fixed_wing", "multirotor", "helicopter"};
  d.rows = 10;
  d.cols = 10;
  d.cell_size = 100;
  d.sensor_radius = 60;
  d.max_decisions = 60;
  d.start_jitter = 10;
  d.wind.speed = 4;
  d.wind.direction = 250;
  d.wind.gust_intensity = 1.5;
  d.wind.gust_vertical_intensity = 0.5;
  d.communication = Communication::Range;
  d.comm_range = 300;
  d.comm_drop = 0.1;
  d.detection_probability = 0.9;
  d.sensor_failure_rate = 2;
  d.actuator_failure_rate = 1;
  return d;
}

void BM_MissionEightVehicles(benchmark::State& state) {
  fly_the_patrol(state, eight_over_ten_by_ten());
}
BENCHMARK(BM_MissionEightVehicles)->MinTime(2.0);

// Vectorised collection: 4 copies of the 8-vehicle mission stepped together by 1 or 2 threads
// (core/vector_environment.hpp), each copy on its own stream; env_steps counts decisions of all
// copies.
void BM_VectorMission(benchmark::State& state) {
  const auto model = std::make_shared<const UavTeamModel>(eight_over_ten_by_ten());
  const int copies = 4;
  marl::VectorEnvironment envs([&] { return std::make_unique<UavTeam>(model); }, copies, 1,
                               static_cast<int>(state.range(0)));
  envs.reset();
  std::vector<int> a(8 * copies);
  std::vector<double> r(a.size());
  std::vector<marl::StepStatus> status(copies);
  long steps = 0;
  for (auto _ : state) {
    for (int k = 0; k < copies; ++k) {
      envs.env(k).heuristic_action(std::span(a).subspan(static_cast<std::size_t>(8 * k), 8));
    }
    envs.step(a, r, status);
    envs.reset_finished(status);
    steps += copies;
  }
  state.counters["env_steps_per_s"] =
      benchmark::Counter(static_cast<double>(steps), benchmark::Counter::kIsRate);
}
BENCHMARK(BM_VectorMission)->Arg(1)->Arg(2)->MinTime(2.0)->UseRealTime();

// One observation of vehicle 0 after a few decisions of the 8-vehicle mission: argument 0 is
// the feature vector, 16 and 32 the map of 5 planes at that side.
void BM_Observation(benchmark::State& state) {
  UavTeamDef d = eight_over_ten_by_ten();
  const int side = static_cast<int>(state.range(0));
  if (side > 0) {
    d.observation = ObservationKind::Map;
    d.map_height = d.map_width = side;
  }
  UavTeam env(std::make_shared<const UavTeamModel>(d));
  marl::Rng rng(1);
  env.reset(rng);
  std::vector<int> a(8);
  std::vector<double> r(8);
  for (int k = 0; k < 5; ++k) {
    env.heuristic_action(a);
    env.step(a, r, rng);
  }
  int size = 1;
  for (int n : env.observation_shape(0)) size *= n;
  std::vector<float> obs(static_cast<std::size_t>(size));
  for (auto _ : state) {
    env.observe(0, obs);
    benchmark::DoNotOptimize(obs.data());
  }
  state.counters["floats"] = size;
}
BENCHMARK(BM_Observation)->Arg(0)->Arg(16)->Arg(32);

// Baseline: free rigid bodies under gravity (3, or 8 for the 8-vehicle mission), masses of the
// vehicles, dWorldStep at 100 Hz.
void BM_BareOde(benchmark::State& state) {
  const int n = static_cast<int>(state.range(0));
  dInitODE2(0);
  dWorldID world = dWorldCreate();
  dWorldSetGravity(world, 0, 0, -9.81);
  std::vector<dBodyID> bodies(static_cast<std::size_t>(n));
  const auto t = team();
  const auto vehicle = [&](int i) { return t->vehicles[static_cast<std::size_t>(i % 3)]; };
  for (int i = 0; i < n; ++i) {
    dBodyID& b = bodies[static_cast<std::size_t>(i)];
    b = dBodyCreate(world);
    dMass m;
    const Vec3 j = vehicle(i)->inertia;
    dMassSetParameters(&m, vehicle(i)->mass, 0, 0, 0, j.x(), j.y(), j.z(), 0, 0, 0);
    dBodySetMass(b, &m);
  }
  long steps = 0;
  for (auto _ : state) {
    for (int i = 0; i < n; ++i) {
      // A constant force and torque, so the integrator does the same work as with vehicles.
      dBodyAddForce(bodies[static_cast<std::size_t>(i)], 0, 0, kGravity * vehicle(i)->mass);
      dBodyAddRelTorque(bodies[static_cast<std::size_t>(i)], 0.01, 0, 0);
    }
    dWorldStep(world, 0.01);
    ++steps;
  }
  state.counters["real_time_factor"] =
      benchmark::Counter(static_cast<double>(steps) * 0.01, benchmark::Counter::kIsRate);
  dWorldDestroy(world);
}
BENCHMARK(BM_BareOde)->Arg(3)->Arg(8)->MinTime(1.0);

// The same bodies, forces and steps as BM_BareOde through FreeBody, the world's integrator
// (the same bits as dWorldStep, without its per-call islands and arenas).
void BM_BareFreeBodies(benchmark::State& state) {
  const int n = static_cast<int>(state.range(0));
  const auto t = team();
  const auto vehicle = [&](int i) { return t->vehicles[static_cast<std::size_t>(i % 3)]; };
  std::vector<FreeBody> bodies(static_cast<std::size_t>(n));
  for (int i = 0; i < n; ++i) {
    bodies[static_cast<std::size_t>(i)].set_mass(vehicle(i)->mass, vehicle(i)->inertia, 0);
  }
  long steps = 0;
  for (auto _ : state) {
    for (int i = 0; i < n; ++i) {
      FreeBody& b = bodies[static_cast<std::size_t>(i)];
      b.add_force(Vec3(0, 0, kGravity * vehicle(i)->mass));
      b.add_relative_torque(Vec3(0.01, 0, 0));
      b.step(0.01, -9.81);
    }
    benchmark::DoNotOptimize(bodies.data());
    ++steps;
  }
  state.counters["real_time_factor"] =
      benchmark::Counter(static_cast<double>(steps) * 0.01, benchmark::Counter::kIsRate);
}
BENCHMARK(BM_BareFreeBodies)->Arg(3)->Arg(8)->MinTime(1.0);

}  // namespace

BENCHMARK_MAIN();
