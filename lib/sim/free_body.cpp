#include "sim/free_body.hpp"

#include <ode/mass.h>
#include <ode/matrix.h>
#include <ode/odemath.h>
#include <ode/rotation.h>

#include <cmath>
#include <cstring>

// Every step below is the one of ODE 0.16 named beside it (ode/src/ode.cpp, step.cpp, util.cpp),
// through the same public inline helpers; the build never fuses or reassociates floating-point
// operations (-ffp-contract=off, no fast-math), as ODE's own build does not, so the sums are
// ODE's sums.

namespace marl::sim {
namespace {

// ODE 0.16's dDQfromW, dNormalize4 (dxSafeNormalize4 with its (1, 0, 0, 0) fallback) and dRfromQ
// (ode/src/rotation.cpp, odemath.cpp), in their order of operations, here so that they inline:
// as calls into the shared library they were a tenth of a vehicle's step for a few dozen
// operations (the same bits: tests/sim/test_free_body.cpp against an ODE world).
void quaternion_rate(dReal dq[4], const dReal w[3], const dReal q[4]) {
  dq[0] = dReal(0.5) * (-w[0] * q[1] - w[1] * q[2] - w[2] * q[3]);
  dq[1] = dReal(0.5) * (w[0] * q[0] + w[1] * q[3] - w[2] * q[2]);
  dq[2] = dReal(0.5) * (-w[0] * q[3] + w[1] * q[0] + w[2] * q[1]);
  dq[3] = dReal(0.5) * (w[0] * q[2] - w[1] * q[1] + w[2] * q[0]);
}

void normalize_quaternion(dReal q[4]) {
  dReal l = q[0] * q[0] + q[1] * q[1] + q[2] * q[2] + q[3] * q[3];
  if (l > 0) {
    l = dReal(1) / std::sqrt(l);
    for (int j = 0; j < 4; ++j) q[j] *= l;
  } else {
    q[0] = 1;
    q[1] = q[2] = q[3] = 0;
  }
}

void rotation_from_quaternion(dReal r[12], const dReal q[4]) {
  const dReal qq1 = 2 * q[1] * q[1], qq2 = 2 * q[2] * q[2], qq3 = 2 * q[3] * q[3];
  r[0] = 1 - qq2 - qq3;
  r[1] = 2 * (q[1] * q[2] - q[0] * q[3]);
  r[2] = 2 * (q[1] * q[3] + q[0] * q[2]);
  r[3] = 0;
  r[4] = 2 * (q[1] * q[2] + q[0] * q[3]);
  r[5] = 1 - qq1 - qq3;
  r[6] = 2 * (q[2] * q[3] - q[0] * q[1]);
  r[7] = 0;
  r[8] = 2 * (q[1] * q[3] - q[0] * q[2]);
  r[9] = 2 * (q[2] * q[3] + q[0] * q[1]);
  r[10] = 1 - qq1 - qq2;
  r[11] = 0;
}

}  // namespace

void FreeBody::set_mass(double m, const Vec3& principal, double ixz) {
  dMass parameters;
  dMassSetParameters(&parameters, m, 0, 0, 0, principal.x(), principal.y(), principal.z(), 0, ixz,
                     0);
  mass = parameters.mass;
  std::memcpy(inertia, parameters.I, sizeof inertia);
  if (dInvertPDMatrix(inertia, inverse_inertia, 3) == 0) dRSetIdentity(inverse_inertia);
  inverse_mass = dRecip(mass);
}

void FreeBody::set_rotation(const Mat3& r) {
  dMatrix3 given;
  for (int row = 0; row < 3; ++row) {
    for (int col = 0; col < 3; ++col) given[4 * row + col] = r(row, col);
    given[4 * row + 3] = 0;
  }
  std::memcpy(rotation, given, sizeof rotation);
  dOrthogonalizeR(rotation);
  dQfromR(quaternion, given);
  dNormalize4(quaternion);
}

void FreeBody::set_position(const Vec3& p) {
  position[0] = p.x();
  position[1] = p.y();
  position[2] = p.z();
}

void FreeBody::set_velocity(const Vec3& v) {
  velocity[0] = v.x();
  velocity[1] = v.y();
  velocity[2] = v.z();
}

void FreeBody::set_angular_velocity(const Vec3& w) {
  angular_velocity[0] = w.x();
  angular_velocity[1] = w.y();
  angular_velocity[2] = w.z();
}

void FreeBody::add_force(const Vec3& f) {  // dBodyAddForce
  force[0] += f.x();
  force[1] += f.y();
  force[2] += f.z();
}

void FreeBody::add_relative_torque(const Vec3& t) {  // dBodyAddRelTorque
  const dVector3 body = {t.x(), t.y(), t.z(), 0};
  dVector3 world;
  dMultiply0_331(world, rotation, body);
  torque[0] += world[0];
  torque[1] += world[1];
  torque[2] += world[2];
}

void FreeBody::clear_accumulators() {
  dZeroVector3(force);
  dZeroVector3(torque);
}

void FreeBody::step(dReal h, dReal gravity_z) {
  // dxStepIsland_Stage0_Bodies: gravity (only its non-zero components are added), the inverse
  // inertia in the world frame, the implicit gyroscopic torque.
  if (gravity_z) force[2] += mass * gravity_z;
  dMatrix3 tmp, inverse_inertia_world;
  dMultiply2_333(tmp, inverse_inertia, rotation);
  dMultiply0_333(inverse_inertia_world, rotation, tmp);
  if (inverse_mass > 0) {
    dMatrix3 inertia_world = {0};
    dMultiply2_333(tmp, inertia, rotation);
    dMultiply0_333(inertia_world, rotation, tmp);
    dVector3 momentum;
    dMultiply0_331(momentum, inertia_world, angular_velocity);
    dMatrix3 tilde = {0};
    dSetCrossMatrixMinus(tilde, momentum, 4);
    for (int i = 0; i < 12; ++i) tilde[i] = tilde[i] * h + inertia_world[i];
    dScaleVector3(momentum, dRecip(h));
    dMatrix3 tilde_inverse = {0};
    if (dInvertMatrix3(tilde_inverse, tilde) != 0) {
      dMultiply0_333(tilde, inertia_world, tilde_inverse);
      tilde[0] -= 1;
      tilde[5] -= 1;
      tilde[10] -= 1;
      dVector3 gyroscopic;
      dMultiply0_331(gyroscopic, tilde, momentum);
      for (int i = 0; i < 3; ++i) torque[i] += gyroscopic[i];
    }
  }
  // dxStepIsland_Stage4 with no constraint rows: the velocities.
  dAddVectorScaledVector3(velocity, velocity, force, h * inverse_mass);
  dVector3 angular_impulse;
  dCopyScaledVector3(angular_impulse, torque, h);
  dMultiplyAdd0_331(angular_velocity, inverse_inertia_world, angular_impulse);
  // dxStepBody without an angular speed cap, finite rotation or damping (the world's defaults).
  for (int j = 0; j < 3; ++j) position[j] += h * velocity[j];
  dReal dq[4];
  quaternion_rate(dq, angular_velocity, quaternion);
  for (int j = 0; j < 4; ++j) quaternion[j] += h * dq[j];
  normalize_quaternion(quaternion);
  rotation_from_quaternion(rotation, quaternion);
  clear_accumulators();
}

}  // namespace marl::sim
