// The "rigid_body" model's closed form equal to an independent recursive Newton-Euler (RNEA) written here, for
// random q, w, a and random bodies (COM offsets, inertias, armature, friction); inverse dynamics undoing forward
// dynamics.
#include "arm_math/rigid_body_model.hpp"

#include <gtest/gtest.h>

#include <Eigen/LU>
#include <algorithm>
#include <array>
#include <cmath>

#include "arm_math/angles.hpp"
#include "rigid_body_model_test_support.hpp"

namespace arm {
namespace {

double cross2(const Eigen::Vector2d& a, const Eigen::Vector2d& b) { return a.x() * b.y() - a.y() * b.x(); }

// Recursive Newton-Euler for the planar chain, independent of the closed form: link i's absolute angle is
// q1 + ... + qi, its COM lies at (com_i, com_y_i) in its frame from joint i, and joint i + 1 sits length_i along it.
// Forward pass: each link's angular velocity and acceleration, the linear acceleration of each joint and COM.
// Backward pass: the force f_i and moment n_i that link i - 1 applies to link i at joint i,
//   f_i = m_i (a_ci - g_vec) + f_(i+1),
//   n_i = I_i alpha_i + n_(i+1) + r_ci x m_i (a_ci - g_vec) + (length_i u_i) x f_(i+1),  r_ci = com_i u_i + com_y_i u_i',
// with g_vec = (0, -g). The joint torque is n_i plus the rotor's armature_i a_i and the joint's friction.
JointVector rnea(const RigidBodyParams& p, const JointVector& q, const JointVector& w, const JointVector& a) {
  const Eigen::Vector2d gravity_vec(0.0, -p.gravity_m_s2);
  std::array<Eigen::Vector2d, kNumJoints> u, r_com, force;  // link direction; joint to COM; m (a_c - g_vec)
  std::array<double, kNumJoints> alpha{};
  double theta = 0.0, omega = 0.0, angular_acc = 0.0;
  Eigen::Vector2d joint_acc = Eigen::Vector2d::Zero();  // the base does not move
  for (size_t i = 0; i < kNumJoints; ++i) {
    const auto k = static_cast<Eigen::Index>(i);
    theta += q[k];
    omega += w[k];
    angular_acc += a[k];
    u[i] = {std::cos(theta), std::sin(theta)};
    const Eigen::Vector2d normal(-u[i].y(), u[i].x());
    // A point r of the link accelerates as the joint plus alpha x r + omega x (omega x r).
    auto accelerationOf = [&](const Eigen::Vector2d& r) {
      return Eigen::Vector2d(angular_acc * Eigen::Vector2d(-r.y(), r.x()) - omega * omega * r);
    };
    const Eigen::Vector2d along = accelerationOf(u[i]);
    r_com[i] = p.links[i].com_m * u[i] + p.links[i].com_y_m * normal;
    const Eigen::Vector2d com_acc = joint_acc + accelerationOf(r_com[i]);
    force[i] = p.links[i].mass_kg * (com_acc - gravity_vec);
    alpha[i] = angular_acc;
    joint_acc += p.link_lengths_m[i] * along;
  }
  JointVector tau;
  Eigen::Vector2d f_next = Eigen::Vector2d::Zero();
  double n_next = 0.0;
  for (int i = kNumJoints - 1; i >= 0; --i) {
    const auto s = static_cast<size_t>(i);
    const double n = p.links[s].inertia_kg_m2 * alpha[s] + n_next + cross2(r_com[s], force[s]) +
                     cross2(p.link_lengths_m[s] * u[s], f_next);
    f_next = force[s] + f_next;
    n_next = n;
    tau[i] = n + p.armature_kg_m2[i] * a[i] + p.viscous_Nm_s_rad[i] * w[i] +
             p.coulomb_Nm[i] * std::tanh(w[i] / p.coulomb_smoothing_rad_s);
  }
  return tau;
}

TEST_F(RigidBody, InverseDynamicsAgreesWithRecursiveNewtonEuler) {
  for (const RigidBodyParams& p : parameterSets(rng_)) {
    const RigidBodyDynamics d(p);
    for (int i = 0; i < kSamples; ++i) {
      const JointVector q = randomVector(rng_, kPi);
      const JointVector w = randomVector(rng_, 5.0);
      const JointVector a = randomVector(rng_, 50.0);
      const JointVector closed = d.inverseDynamics(q, w, a);
      const JointVector recursive = rnea(p, q, w, a);
      // Relative to the largest of the terms that sum to tau.
      const double scale = std::max({(d.massMatrix(q) * a).norm(), d.coriolis(q, w).norm(), d.gravity(q).norm(),
                                     d.friction(w).norm()});
      ASSERT_LE((closed - recursive).norm(), 1e-12 * scale)
          << "sample " << i << "\n q " << q.transpose() << "\n w " << w.transpose() << "\n a " << a.transpose()
          << "\n closed form " << closed.transpose() << "\n RNEA        " << recursive.transpose();
    }
  }
}

TEST_F(RigidBody, EachTermAgreesWithRecursiveNewtonEuler) {
  // RNEA with w = 0, a = 0 is g(q); with a = 0 and no gravity, C(q, w) w; with unit a, the columns of M.
  for (RigidBodyParams p : parameterSets(rng_)) {
    p.viscous_Nm_s_rad.setZero();
    p.coulomb_Nm.setZero();
    const RigidBodyDynamics d(p);
    RigidBodyParams weightless = p;
    weightless.gravity_m_s2 = 0.0;
    for (int i = 0; i < kSamples; ++i) {
      const JointVector q = randomVector(rng_, kPi);
      const JointVector w = randomVector(rng_, 5.0);
      const JointVector g = d.gravity(q);
      ASSERT_LE((g - rnea(p, q, JointVector::Zero(), JointVector::Zero())).norm(), 1e-13 * g.norm() + 1e-300);
      const JointVector c = d.coriolis(q, w);
      const double c_scale = d.massMatrix(q).norm() * w.squaredNorm();
      ASSERT_LE((c - rnea(weightless, q, w, JointVector::Zero())).norm(), 1e-13 * c_scale) << "sample " << i;
      const JointMatrix m = d.massMatrix(q);
      for (int k = 0; k < kNumJoints; ++k) {
        const JointVector column = rnea(weightless, q, JointVector::Zero(), JointVector::Unit(k));
        ASSERT_LE((m.col(k) - column).norm(), 1e-13 * m.norm()) << "sample " << i << " column " << k;
      }
    }
  }
}

TEST_F(RigidBody, InverseDynamicsUndoesForwardDynamics) {
  for (const RigidBodyParams& p : parameterSets(rng_)) {
    const RigidBodyDynamics d(p);
    for (int i = 0; i < kSamples; ++i) {
      const JointVector q = randomVector(rng_, kPi);
      const JointVector w = randomVector(rng_, 5.0);
      const JointVector tau = randomVector(rng_, 5.0);
      const JointVector a = d.forwardDynamics(q, w, tau);
      // The round trip loses what the solve loses: cond(M) times the rounding of the terms.
      const JointMatrix m = d.massMatrix(q);
      const double cond = m.norm() * m.inverse().norm();
      const double scale = tau.norm() + d.coriolis(q, w).norm() + d.gravity(q).norm() + d.friction(w).norm();
      ASSERT_LE((d.inverseDynamics(q, w, a) - tau).norm(), 1e-14 * cond * scale) << "sample " << i;
    }
  }
}

TEST_F(RigidBody, ModelBiasIsCoriolisGravityAndFriction) {
  for (const RigidBodyParams& p : parameterSets(rng_)) {
    const RigidBodyModel model(p, 0.001, 4);
    const RigidBodyDynamics& d = model.dynamics();
    for (int i = 0; i < kSamples; ++i) {
      const JointVector q = randomVector(rng_, kPi);
      const JointVector w = randomVector(rng_, 5.0);
      const JointVector a = randomVector(rng_, 50.0);
      ASSERT_EQ(model.massMatrix(q), d.massMatrix(q));
      const JointVector tau = model.massMatrix(q) * a + model.bias(q, w);
      ASSERT_LE((tau - d.inverseDynamics(q, w, a)).norm(), 1e-14 * (1.0 + tau.norm())) << "sample " << i;
    }
  }
}

}  // namespace
}  // namespace arm
