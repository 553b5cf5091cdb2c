// FreeBody against ODE itself: the same bodies in an ODE world, stepped by dWorldStep with the
// same forces and torques, must hold the same bits after every step.
#include "sim/free_body.hpp"

#include <gtest/gtest.h>
#include <ode/ode.h>

#include <algorithm>
#include <cstring>
#include <random>
#include <vector>

namespace marl::sim {
namespace {

bool same_bits(const dReal* a, const dReal* b, int n) {
  return std::memcmp(a, b, sizeof(dReal) * static_cast<std::size_t>(n)) == 0;
}

// A body of random mass and inertia (with the fixed-wing's product of inertia), tumbling fast
// enough that the gyroscopic torque matters, pushed by random forces and body-frame torques.
TEST(FreeBody, StepsAsDWorldStepToTheBit) {
  dInitODE2(0);
  std::mt19937_64 rng(7);
  std::uniform_real_distribution<double> u(-1.0, 1.0);
  const Vec3 gravity(0, 0, -kGravity);
  for (const double h : {0.01, 0.05, 0.0025}) {
    dWorldID world = dWorldCreate();
    dWorldSetGravity(world, gravity.x(), gravity.y(), gravity.z());
    constexpr int kBodies = 3;
    std::vector<dBodyID> ode(kBodies);
    std::vector<FreeBody> ours(kBodies);
    for (int i = 0; i < kBodies; ++i) {
      const double mass = 1.5 + 10 * (u(rng) + 1);
      const Vec3 inertia(0.8 + u(rng) * 0.5, 1.1 + u(rng) * 0.5, 1.8 + u(rng) * 0.5);
      const double ixz = i == 0 ? 0.0 : 0.12 * u(rng);
      ode[i] = dBodyCreate(world);
      dMass m;
      dMassSetParameters(&m, mass, 0, 0, 0, inertia.x(), inertia.y(), inertia.z(), 0, ixz, 0);
      dBodySetMass(ode[i], &m);
      ours[i].set_mass(mass, inertia, ixz);

      const Vec3 p(100 * u(rng), 100 * u(rng), 50 + 10 * u(rng));
      const Vec3 v(10 * u(rng), 10 * u(rng), u(rng));
      const Vec3 w(3 * u(rng), 3 * u(rng), 3 * u(rng));
      // Slightly off orthogonal, as a rotation read back from a simulation can be.
      Mat3 r = Eigen::AngleAxisd(3 * u(rng), Vec3(u(rng), u(rng), u(rng)).normalized())
                   .toRotationMatrix();
      r(0, 1) += 1e-9;
      dMatrix3 given;
      for (int row = 0; row < 3; ++row) {
        for (int col = 0; col < 3; ++col) given[4 * row + col] = r(row, col);
        given[4 * row + 3] = 0;
      }
      dBodySetPosition(ode[i], p.x(), p.y(), p.z());
      dBodySetRotation(ode[i], given);
      dBodySetLinearVel(ode[i], v.x(), v.y(), v.z());
      dBodySetAngularVel(ode[i], w.x(), w.y(), w.z());
      ours[i].set_position(p);
      ours[i].set_rotation(r);
      ours[i].set_velocity(v);
      ours[i].set_angular_velocity(w);
    }
    for (int step = 0; step < 2000; ++step) {
      for (int i = 0; i < kBodies; ++i) {
        const Vec3 f(20 * u(rng), 20 * u(rng), 100 * u(rng));
        const Vec3 t(2 * u(rng), 2 * u(rng), 2 * u(rng));
        dBodyAddForce(ode[i], f.x(), f.y(), f.z());
        dBodyAddRelTorque(ode[i], t.x(), t.y(), t.z());
        ours[i].add_force(f);
        ours[i].add_relative_torque(t);
        ours[i].step(h, gravity.z());
      }
      dWorldStep(world, h);
      for (int i = 0; i < kBodies; ++i) {
        const FreeBody& b = ours[i];
        ASSERT_TRUE(same_bits(dBodyGetPosition(ode[i]), b.position, 3)) << h << " " << step;
        ASSERT_TRUE(same_bits(dBodyGetQuaternion(ode[i]), b.quaternion, 4)) << h << " " << step;
        ASSERT_TRUE(same_bits(dBodyGetRotation(ode[i]), b.rotation, 12)) << h << " " << step;
        ASSERT_TRUE(same_bits(dBodyGetLinearVel(ode[i]), b.velocity, 3)) << h << " " << step;
        ASSERT_TRUE(same_bits(dBodyGetAngularVel(ode[i]), b.angular_velocity, 3))
            << h << " " << step;
        ASSERT_TRUE(same_bits(dBodyGetForce(ode[i]), b.force, 3));
        ASSERT_TRUE(same_bits(dBodyGetTorque(ode[i]), b.torque, 3));
      }
    }
    dWorldDestroy(world);
  }
}

// Euler's equations with no torque: a body spun near its middle axis tumbles (its body rates
// change; without the gyroscopic torque it would turn steadily about the spin axis) while its
// angular momentum in the world frame stays put. The implicit gyroscopic step dissipates a
// little: 1.4% of the momentum over 3 s of a 3 rad/s tumble at 0.01 s.
TEST(FreeBody, ATorqueFreeTumbleKeepsItsAngularMomentum) {
  FreeBody b;
  const Mat3 inertia = Vec3(1.0, 2.0, 3.0).asDiagonal();
  b.set_mass(2.0, inertia.diagonal(), 0.0);
  b.set_rotation(Mat3::Identity());
  b.set_angular_velocity(Vec3(0.1, 3.0, 0.1));
  const auto rotation = [&] {
    Mat3 r;
    for (int row = 0; row < 3; ++row) {
      for (int col = 0; col < 3; ++col) r(row, col) = b.rotation[4 * row + col];
    }
    return r;
  };
  const auto world_rate = [&] {
    return Vec3(b.angular_velocity[0], b.angular_velocity[1], b.angular_velocity[2]);
  };
  const auto momentum = [&] {
    const Mat3 r = rotation();
    return Vec3(r * inertia * r.transpose() * world_rate());
  };
  const Vec3 l0 = momentum();
  const Vec3 body_rate0 = rotation().transpose() * world_rate();
  double most_apart = 0;
  for (int step = 0; step < 300; ++step) {
    b.step(0.01, 0.0);
    most_apart = std::max(most_apart, (momentum() - l0).norm() / l0.norm());
  }
  EXPECT_LT(most_apart, 0.02);
  EXPECT_GT((rotation().transpose() * world_rate() - body_rate0).norm(), 1.0);  // it tumbles
}

}  // namespace
}  // namespace marl::sim
