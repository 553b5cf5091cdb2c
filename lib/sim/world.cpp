#include "sim/world.hpp"

#include "sim/free_body.hpp"

#include <algorithm>
#include <cmath>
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

World::World(std::shared_ptr<const TeamModel> model) : model_(std::move(model)) {
  if (model_->vehicles.empty()) throw std::invalid_argument("a team needs at least one vehicle");
  if (!(model_->physics_dt > 0)) throw std::invalid_argument("physics_dt must be positive");
  const std::size_t n = model_->vehicles.size();
  if (!model_->vehicle_steps.empty() &&
      (model_->vehicle_steps.size() != n ||
       std::any_of(model_->vehicle_steps.begin(), model_->vehicle_steps.end(),
                   [](int k) { return k < 1; }))) {
    throw std::invalid_argument("vehicle_steps needs one positive span per vehicle");
  }
  free_bodies_.resize(n);
  for (std::size_t i = 0; i < n; ++i) {
    const VehicleModel& v = model_->vehicles[i];
    free_bodies_[i].set_mass(v->mass, v->inertia, v->inertia_xz);
  }
  bodies_.resize(n);
  dynamics_.resize(n);
  energy_.assign(n, 0.0);
  used_.assign(n, 0.0);
  crash_.assign(n, Crash::None);
  steps_left_.assign(n, 1);
  due_.assign(n, 1);
}

World::~World() = default;

void World::reset(std::span<const BodyState> starts) {
  if (starts.size() != bodies_.size()) throw std::invalid_argument("one start per vehicle");
  for (std::size_t i = 0; i < bodies_.size(); ++i) {
    const VehicleModel& v = model_->vehicles[i];
    const BodyState& s = starts[i];
    FreeBody& b = free_bodies_[i];
    b.set_position(s.position);
    b.set_rotation(s.rotation);
    b.set_velocity(s.velocity);
    b.set_angular_velocity(s.rotation * s.rates);
    b.clear_accumulators();
    dynamics_[i] = v->make_dynamics();
    energy_[i] = v->energy_capacity;
    used_[i] = 0;
    crash_[i] = Crash::None;
    steps_left_[i] = span(i);
  }
  time_ = 0;
  read_bodies(true);
}

void World::read_bodies(bool all) {
  for (std::size_t i = 0; i < bodies_.size(); ++i) {
    if (!all && !due_[i]) continue;  // not moved since its last step
    const FreeBody& b = free_bodies_[i];
    const dReal* p = b.position;
    const dReal* v = b.velocity;
    const dReal* w = b.angular_velocity;
    const dReal* r = b.rotation;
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
  for (std::size_t i = 0; i < n; ++i) {
    due_[i] = --steps_left_[i] == 0;
    if (due_[i]) steps_left_[i] = span(i);
  }
  for (std::size_t i = 0; i < n; ++i) {
    if (crash_[i] != Crash::None || !due_[i]) continue;
    const double dt = span(i) * model_->physics_dt;
    Wrench w = dynamics_[i]->step(bodies_[i], wind.empty() ? Vec3::Zero() : wind[i], goals[i], dt);
    if (energy_[i] <= 0) w = Wrench{};  // an empty tank produces nothing
    FreeBody& b = free_bodies_[i];
    b.add_force(w.force);
    b.add_relative_torque(w.torque);
    energy_[i] = std::max(0.0, energy_[i] - w.power * dt);
    used_[i] += w.power * dt;
    // Bodies never touch, so each is stepped alone, as ODE steps each of a world's islands.
    b.step(dt, -kGravity);
  }
  time_ += model_->physics_dt;
  read_bodies(false);

  for (std::size_t i = 0; i < n; ++i) {
    if (crash_[i] != Crash::None || !due_[i]) continue;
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
      FreeBody& b = free_bodies_[i];
      b.set_position(Vec3(s.position.x(), s.position.y(), 0.0));
      b.set_velocity(Vec3::Zero());
      b.set_angular_velocity(Vec3::Zero());
      bodies_[i].position.z() = 0;
      bodies_[i].velocity.setZero();
      bodies_[i].rates.setZero();
    } else if (energy_[i] <= 0 && !at_base(static_cast<int>(i))) {
      crash_[i] = Crash::Energy;
    }
  }
  // A distance is at least each of its components' magnitudes (the rounded sum of squares is
  // monotone and sqrt(fl(x * x)) is |x|), so a pair apart by the radius along any axis is
  // passed over without the norm, to the same verdict.
  const double radius = model_->safety_radius;
  for (std::size_t i = 0; i < n; ++i) {
    for (std::size_t j = i + 1; j < n; ++j) {
      const Vec3 apart = bodies_[i].position - bodies_[j].position;
      if (std::abs(apart.x()) >= radius || std::abs(apart.y()) >= radius ||
          std::abs(apart.z()) >= radius) {
        continue;
      }
      if (apart.norm() < radius) crash_[i] = crash_[j] = Crash::Collision;
    }
  }
}

}  // namespace marl::sim
