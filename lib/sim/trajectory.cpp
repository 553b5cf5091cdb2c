#include "sim/trajectory.hpp"

#include <Eigen/Geometry>
#include <cmath>
#include <cstdio>
#include <stdexcept>
#include <system_error>

#include "core/results.hpp"

namespace marl::sim {

namespace {

// Fixed decimals: millimetres and millimetres per second, 1e-6 of a quaternion, 1e-5 of the
// energy, a tenth of a second of age; enough for drawing, and the file stays small.
// (A value that rounds to zero is written as 0, never as -0.)
void number(std::ofstream& out, double v, int decimals) {
  static constexpr double kHalfUnit[] = {0.5, 0.05, 5e-3, 5e-4, 5e-5, 5e-6, 5e-7};
  char buf[48];
  std::snprintf(buf, sizeof buf, "%.*f", decimals, std::abs(v) < kHalfUnit[decimals] ? 0.0 : v);
  out << buf;
}

}  // namespace

UavTeam* find_uav_team(Environment& env) {
  Environment* e = &env;
  for (;;) {
    if (auto* team = dynamic_cast<UavTeam*>(e)) return team;
    auto* wrapper = dynamic_cast<EnvironmentWrapper*>(e);
    if (!wrapper) return nullptr;
    e = &wrapper->inner();
  }
}

TrajectoryRecorder::TrajectoryRecorder(Environment& outer, UavTeam& team,
                                       const TrajectoryRequest& request)
    : EnvironmentWrapper(outer),
      team_(team),
      path_(request.file),
      temporary_(request.file.string() + ".partial"),
      max_episodes_(request.episodes) {
  const double dt = team.model().team()->physics_dt;
  every_ = std::max(1, static_cast<int>(std::lround(1.0 / (request.rate_hz * dt))));
  out_.open(temporary_, std::ios::binary | std::ios::trunc);
  if (!out_) throw std::runtime_error("cannot write " + temporary_.string());
  header(request);
  team_.set_physics_observer([this](const UavTeam&) {
    ++physics_steps_;
    if (recording() && physics_steps_ % every_ == 0) frame();
  });
}

TrajectoryRecorder::~TrajectoryRecorder() {
  team_.set_physics_observer({});
  if (out_.is_open()) {
    out_.close();
    std::error_code ec;
    std::filesystem::remove(temporary_, ec);
  }
}

void TrajectoryRecorder::header(const TrajectoryRequest& request) {
  const UavTeamModel& m = team_.model();
  const UavTeamDef& d = m.def();
  const TeamModel& t = *m.team();
  out_ << "{\"format\": \"marl-run trajectory\", \"version\": " << kTrajectoryVersion
       << ", \"environment\": \"uav_team\", \"label\": " << json_quote(request.label)
       << ", \"rate_hz\": ";
  number(out_, 1.0 / (every_ * t.physics_dt), 6);
  out_ << ", \"physics_dt\": ";
  number(out_, t.physics_dt, 6);
  out_ << ", \"decision_seconds\": ";
  number(out_, d.decision_seconds, 3);
  out_ << ", \"rows\": " << d.rows << ", \"cols\": " << d.cols << ", \"cell_size\": ";
  number(out_, d.cell_size, 3);
  out_ << ", \"sensor_radius\": ";
  number(out_, d.sensor_radius, 3);
  out_ << ", \"communication\": "
       << (d.communication == Communication::Range ? "\"range\"" : "\"unlimited\"")
       << ", \"comm_range\": ";
  number(out_, d.communication == Communication::Range ? d.comm_range : 0.0, 3);
  out_ << ", \"base\": [";
  for (int c = 0; c < 3; ++c) {
    if (c) out_ << ", ";
    number(out_, t.base[c], 3);
  }
  out_ << "], \"base_radius\": ";
  number(out_, t.base_radius, 3);
  out_ << ", \"actions\": [\"loiter\", \"north\", \"south\", \"east\", \"west\", \"base\"]";
  out_ << ", \"vehicles\": [";
  for (std::size_t i = 0; i < t.vehicles.size(); ++i) {
    if (i) out_ << ", ";
    out_ << "{\"kind\": " << json_quote(t.vehicles[i]->kind()) << ", \"altitude\": ";
    number(out_, m.flight_altitude(static_cast<int>(i)), 3);
    out_ << "}";
  }
  out_ << "], \"frame_fields\": [\"x\", \"y\", \"z\", \"qw\", \"qx\", \"qy\", \"qz\", \"vx\", "
          "\"vy\", \"vz\", \"energy\", \"linked\", \"group\", \"sensor_ok\", \"actuator_ok\", "
          "\"crashed\"]}\n";
}

void TrajectoryRecorder::frame() {
  const World& w = team_.world();
  out_ << "[\"frame\", " << episodes_ << ", ";
  number(out_, w.time(), 4);
  out_ << ", [";
  for (int i = 0; i < w.size(); ++i) {
    const BodyState& b = w.body(i);
    const Eigen::Quaterniond q(b.rotation);
    out_ << (i ? ", [" : "[");
    for (int c = 0; c < 3; ++c) {
      number(out_, b.position[c], 4);
      out_ << ", ";
    }
    for (const double v : {q.w(), q.x(), q.y(), q.z()}) {
      number(out_, v, 6);
      out_ << ", ";
    }
    for (int c = 0; c < 3; ++c) {
      number(out_, b.velocity[c], 4);
      out_ << ", ";
    }
    number(out_, w.energy_fraction(i), 5);
    int group = i;
    for (int j = 0; j < i; ++j) {
      if (team_.hears(i, j)) {
        group = j;
        break;
      }
    }
    out_ << ", " << (team_.linked(i) ? 1 : 0) << ", " << group << ", "
         << (team_.sensor_ok(i) ? 1 : 0) << ", " << (team_.actuator_ok(i) ? 1 : 0) << ", "
         << (w.crash(i) != Crash::None ? 1 : 0) << "]";
  }
  out_ << "]]\n";
}

void TrajectoryRecorder::decision(std::span<const int> actions, std::span<const double> rewards) {
  const UavTeamDef& d = team_.model().def();
  out_ << "[\"decision\", " << episodes_ << ", " << team_.decisions() << ", ";
  number(out_, team_.world().time(), 4);
  out_ << ", [";
  for (std::size_t i = 0; i < actions.size(); ++i) out_ << (i ? ", " : "") << actions[i];
  out_ << "], [";
  for (std::size_t i = 0; i < rewards.size(); ++i) {
    if (i) out_ << ", ";
    number(out_, rewards[i], 6);
  }
  out_ << "], [";
  for (int r = 0; r < d.rows; ++r) {
    for (int c = 0; c < d.cols; ++c) {
      if (r || c) out_ << ", ";
      number(out_, team_.age(r, c), 1);
    }
  }
  out_ << "], [";
  for (int i = 0; i < team_.num_agents(); ++i) {
    out_ << (i ? ", [" : "[");
    for (int r = 0; r < d.rows; ++r) {
      for (int c = 0; c < d.cols; ++c) {
        if (r || c) out_ << ", ";
        number(out_, team_.belief(i, r, c), 1);
      }
    }
    out_ << "]";
  }
  out_ << "]]\n";
}

void TrajectoryRecorder::reset(Rng& rng) {
  if (episode_open_) ++episodes_;  // an episode cut short by its caller
  EnvironmentWrapper::reset(rng);
  episode_open_ = episodes_ < max_episodes_;
  return_ = 0;
  physics_steps_ = 0;
  if (recording()) {
    frame();
    decision({}, {});
  }
}

StepStatus TrajectoryRecorder::step(std::span<const int> joint_action, std::span<double> rewards,
                                    Rng& rng) {
  const StepStatus status = EnvironmentWrapper::step(joint_action, rewards, rng);
  if (!recording()) return status;
  for (double r : rewards) return_ += r;
  decision(joint_action, rewards);
  if (status.terminated || status.truncated) {
    out_ << "[\"end\", " << episodes_ << ", ";
    number(out_, team_.world().time(), 4);
    out_ << ", ";
    number(out_, return_, 6);
    out_ << ", " << (status.terminated ? "true" : "false") << "]\n";
    episode_open_ = false;
    ++episodes_;
  }
  return status;
}

void TrajectoryRecorder::close() {
  out_.close();
  if (!out_) throw std::runtime_error("cannot write " + temporary_.string());
  std::filesystem::rename(temporary_, path_);
}

namespace {

[[maybe_unused]] const bool registered = EnvironmentHooks::global().set_trajectory_recorder(
    [](Environment& env, const TrajectoryRequest& request,
       const std::function<void(Environment&)>& play) {
      UavTeam* team = find_uav_team(env);
      if (!team) throw std::logic_error("a trajectory of an environment without vehicles");
      TrajectoryRecorder recorder(env, *team, request);
      play(recorder);
      recorder.close();
    },
    [](const Environment& env) -> std::string {
      return find_uav_team(const_cast<Environment&>(env))
                 ? ""
                 : "only the UAV world (uav_team) records trajectories";
    });

}  // namespace
}  // namespace marl::sim
