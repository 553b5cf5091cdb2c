#pragma once

#include <ode/common.h>

#include "sim/vehicle.hpp"

namespace marl::sim {

/// A rigid body with no joints and no contacts, stepped exactly as ODE 0.16's dWorldStep steps
/// such a body: gravity, the implicit gyroscopic torque (Lacoursiere 2006), the semi-implicit
/// velocity update and the quaternion's infinitesimal rotation, each written with ODE's own
/// inline products and rotation functions in ODE's order. The result is the same bits as a body
/// in an ODE world (tests/sim/test_free_body.cpp steps both side by side), without the islands,
/// job lists and memory arenas dWorldStep builds for every call: for one unconnected body per
/// vehicle they cost about ten times the arithmetic, and were 45% of a feature learner's time.
///
/// The arrays keep ODE's layout (3 x 4 matrices, 4-vectors) so that ODE's helpers apply as they
/// do inside ODE. A body is created at rest at the origin with unit mass, as dBodyCreate makes it.
struct FreeBody {
  dReal position[4] = {0, 0, 0, 0};
  dReal quaternion[4] = {1, 0, 0, 0};
  dReal rotation[12] = {1, 0, 0, 0, 0, 1, 0, 0, 0, 0, 1, 0};  ///< from the quaternion
  dReal velocity[4] = {0, 0, 0, 0};                           ///< linear, world frame
  dReal angular_velocity[4] = {0, 0, 0, 0};                   ///< world frame
  dReal force[4] = {0, 0, 0, 0};   ///< accumulated since the last step, world frame
  dReal torque[4] = {0, 0, 0, 0};  ///< accumulated since the last step, world frame
  dReal mass = 1, inverse_mass = 1;
  dReal inertia[12] = {1, 0, 0, 0, 0, 1, 0, 0, 0, 0, 1, 0};          ///< body frame
  dReal inverse_inertia[12] = {1, 0, 0, 0, 0, 1, 0, 0, 0, 0, 1, 0};  ///< body frame

  /// dBodySetMass of dMassSetParameters(mass, centre 0, ixx, iyy, izz, 0, ixz, 0): the inverse
  /// inertia by ODE's Cholesky inversion.
  void set_mass(double m, const Vec3& principal, double ixz);
  /// dBodySetRotation: the matrix orthogonalised, the quaternion from the matrix as given.
  void set_rotation(const Mat3& r);
  void set_position(const Vec3& p);
  void set_velocity(const Vec3& v);
  void set_angular_velocity(const Vec3& w);
  void add_force(const Vec3& f);
  /// dBodyAddRelTorque: a torque in the body frame.
  void add_relative_torque(const Vec3& t);
  /// dBodySetForce(0, 0, 0) and dBodySetTorque(0, 0, 0).
  void clear_accumulators();
  /// One dWorldStep of h seconds under gravity (0, 0, gravity_z); clears the accumulators.
  void step(dReal h, dReal gravity_z);
};

}  // namespace marl::sim
