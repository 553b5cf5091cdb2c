#include "sim/world.hpp"

#include <ode/ode.h>

#include <algorithm>
#include <mutex>
#include <stdexcept>

namespace marl::sim {

const char* crash_name(Crash crash) {
  switch (crash) {
    case Crash::None:
      return "none";
    case Crash::Ground:
      return "ground";
    case Crash::Collision:
      return "collision";
    case Crash::Energy:
      return "energy";
  }
  return "?";
}

// ODE handles: the library needs one process-wide initialisation; everything else is per world,
// including its threading implementation, so worlds in different threads never share state.
struct World::Ode {
  struct Group {
    int span = 1;  ///< world steps per step of its vehicles
    dWorldID world = nullptr;
    dThreadingImplementationID threading = nullptr;
  };
  std::vector<Group> groups;       ///< one ODE world per physics step among the vehicles
  std::vector<dBodyID> bodies;     ///< per vehicle
  std::vector<std::size_t> group;  ///< per vehicle

  Ode() {
    static std::once_flag init;
    std::call_once(init, [] { dInitODE2(0); });
  }
  std::size_t group_of(int span) {
    for (std::size_t g = 0; g < groups.size(); ++g) {
      if (groups[g].span == span) return g;
    }
    Group g{span, dWorldCreate(), dThreadingAllocateSelfThreadedImplementation()};
    dWorldSetStepThreadingImplementation(g.world, dThreadingImplementationGetFunctions(g.threading),
                                         g.threading);
    dWorldSetGravity(g.world, 0, 0, -kGravity);
    groups.push_back(g);
    return groups.size() - 1;
  }
  ~Ode() {
    for (Group& g : groups) {
      dWorldSetStepThreadingImplementation(g.world, nullptr, nullptr);
      dThreadingFreeImplementation(g.threading);
      dWorldDestroy(g.world);  // destroys its bodies too
    }
  }
};

World::World(std::shared_ptr<const TeamModel> model)
    : model_(std::move(model)), ode_(std::make_unique<Ode>()) {
  if (model_->vehicles.empty()) throw std::invalid_argument("a team needs at least one vehicle");
  if (!(model_->physics_dt > 0)) throw std::invalid_argument("physics_dt must be positive");
  const std::size_t n = model_->vehicles.size();
  if (!model_->vehicle_steps.empty() &&
      (model_->vehicle_steps.size() != n ||
       std::any_of(model_->vehicle_steps.begin(), model_->vehicle_steps.end(),
                   [](int k) { return k < 1; }))) {
    throw std::invalid_argument("vehicle_steps needs one positive span per vehicle");
  }
  for (std::size_t i = 0; i < n; ++i) {
    const VehicleModel& v = model_->vehicles[i];
    ode_->group.push_back(ode_->group_of(span(i)));
    dBodyID b = dBodyCreate(ode_->groups[ode_->group.back()].world);
    dMass m;
    const Vec3 j = v->inertia;
    dMassSetParameters(&m, v->mass, 0, 0, 0, j.x(), j.y(), j.z(), 0, v->inertia_xz, 0);
    dBodySetMass(b, &m);
    ode_->bodies.push_back(b);
  }
  bodies_.resize(n);
  dynamics_.resize(n);
  energy_.assign(n, 0.0);
  used_.assign(n, 0.0);
  crash_.assign(n, Crash::None);
}

World::~World() = default;

void World::reset(std::span<const BodyState> starts) {
  if (starts.size() != bodies_.size()) throw std::invalid_argument("one start per vehicle");
  for (std::size_t i = 0; i < bodies_.size(); ++i) {
    const VehicleModel& v = model_->vehicles[i];
    const BodyState& s = starts[i];
    dBodyID b = ode_->bodies[i];
    dBodyEnable(b);
    dBodySetPosition(b, s.position.x(), s.position.y(), s.position.z());
    dMatrix3 r;
    for (int row = 0; row < 3; ++row) {
      for (int col = 0; col < 3; ++col) r[4 * row + col] = s.rotation(row, col);
      r[4 * row + 3] = 0;
    }
    dBodySetRotation(b, r);
    dBodySetLinearVel(b, s.velocity.x(), s.velocity.y(), s.velocity.z());
    const Vec3 w = s.rotation * s.rates;
    dBodySetAngularVel(b, w.x(), w.y(), w.z());
    dBodySetForce(b, 0, 0, 0);
    dBodySetTorque(b, 0, 0, 0);
    dynamics_[i] = v->make_dynamics();
    energy_[i] = v->energy_capacity;
    used_[i] = 0;
    crash_[i] = Crash::None;
  }
  time_ = 0;
  steps_ = 0;
  read_bodies(true);
}

void World::read_bodies(bool all) {
  for (std::size_t i = 0; i < bodies_.size(); ++i) {
    if (!all && steps_ % span(i) != 0) continue;  // not moved since its last step
    dBodyID b = ode_->bodies[i];
    const dReal* p = dBodyGetPosition(b);
    const dReal* v = dBodyGetLinearVel(b);
    const dReal* w = dBodyGetAngularVel(b);
    const dReal* r = dBodyGetRotation(b);
    BodyState& s = bodies_[i];
    s.position = Vec3(p[0], p[1], p[2]);
    s.velocity = Vec3(v[0], v[1], v[2]);
    for (int row = 0; row < 3; ++row) {
      for (int col = 0; col < 3; ++col) s.rotation(row, col) = r[4 * row + col];
    }
    s.rates = s.rotation.transpose() * Vec3(w[0], w[1], w[2]);
  }
}

bool World::at_base(int i) const {
  const Vec3& p = body(i).position;
  return (p.head<2>() - model_->base.head<2>()).norm() <= model_->base_radius;
}

double World::energy_fraction(int i) const {
  return energy(i) / model_->vehicles[static_cast<std::size_t>(i)]->energy_capacity;
}

bool World::any_crash() const {
  return std::any_of(crash_.begin(), crash_.end(), [](Crash c) { return c != Crash::None; });
}

void World::step(std::span<const Goal> goals, std::span<const Vec3> wind) {
  if (goals.size() != bodies_.size()) throw std::invalid_argument("one goal per vehicle");
  if (!wind.empty() && wind.size() != bodies_.size()) {
    throw std::invalid_argument("one air velocity per vehicle, or none for still air");
  }
  const std::size_t n = bodies_.size();
  // A vehicle steps on the world step that ends its span, from the state at the span's start.
  const auto steps_now = [&](std::size_t i) { return (steps_ + 1) % span(i) == 0; };
  for (std::size_t i = 0; i < n; ++i) {
    if (crash_[i] != Crash::None || !steps_now(i)) continue;
    const double dt = span(i) * model_->physics_dt;
    Wrench w = dynamics_[i]->step(bodies_[i], wind.empty() ? Vec3::Zero() : wind[i], goals[i], dt);
    if (energy_[i] <= 0) w = Wrench{};  // an empty tank produces nothing
    dBodyAddForce(ode_->bodies[i], w.force.x(), w.force.y(), w.force.z());
    dBodyAddRelTorque(ode_->bodies[i], w.torque.x(), w.torque.y(), w.torque.z());
    energy_[i] = std::max(0.0, energy_[i] - w.power * dt);
    used_[i] += w.power * dt;
  }
  for (const Ode::Group& g : ode_->groups) {
    if ((steps_ + 1) % g.span == 0) dWorldStep(g.world, g.span * model_->physics_dt);
  }
  ++steps_;
  time_ += model_->physics_dt;
  read_bodies(false);

  for (std::size_t i = 0; i < n; ++i) {
    if (crash_[i] != Crash::None || (steps_ % span(i)) != 0) continue;
    const double dt = span(i) * model_->physics_dt;
    const VehicleModel& v = model_->vehicles[i];
    const BodyState& s = bodies_[i];
    if (at_base(static_cast<int>(i))) {
      energy_[i] = std::min(v->energy_capacity, energy_[i] + v->refuel_power * dt);
    }
    if (s.position.z() <= 0 &&
        (v->crashes_on_ground_contact() || s.velocity.norm() > model_->crash_speed)) {
      crash_[i] = Crash::Ground;
    } else if (s.position.z() < 0) {
      // A slow touchdown lands: the ground stops the descent (there is no collision geometry;
      // the ground is the plane z = 0).
      dBodyID b = ode_->bodies[i];
      dBodySetPosition(b, s.position.x(), s.position.y(), 0.0);
      dBodySetLinearVel(b, 0, 0, 0);
      dBodySetAngularVel(b, 0, 0, 0);
      bodies_[i].position.z() = 0;
      bodies_[i].velocity.setZero();
      bodies_[i].rates.setZero();
    } else if (energy_[i] <= 0 && !at_base(static_cast<int>(i))) {
      crash_[i] = Crash::Energy;
    }
  }
  for (std::size_t i = 0; i < n; ++i) {
    for (std::size_t j = i + 1; j < n; ++j) {
      if ((bodies_[i].position - bodies_[j].position).norm() < model_->safety_radius) {
        crash_[i] = crash_[j] = Crash::Collision;
      }
    }
  }
  for (std::size_t i = 0; i < n; ++i) {
    if (crash_[i] != Crash::None) dBodyDisable(ode_->bodies[i]);
  }
}

}  // namespace marl::sim
