// The "rigid_body" model's M, C and g: the lecture's arm by hand; M(q) symmetric positive definite, dM/dt - 2C
// skew-symmetric, g the gradient of the potential energy; and the seed model read the same way, as M a + bias.
#include "arm_math/rigid_body_model.hpp"

#include <gtest/gtest.h>

#include <Eigen/Eigenvalues>
#include <Eigen/LU>
#include <cmath>

#include "arm_math/angles.hpp"
#include "arm_math/seed_model.hpp"
#include "rigid_body_model_test_support.hpp"

namespace arm {
namespace {

// dM/dt along w by central differences of massMatrix alone: (M(q + e w) - M(q - e w)) / 2e.
JointMatrix massMatrixRateByDifferences(const RigidBodyDynamics& d, const JointVector& q, const JointVector& w) {
  constexpr double e = 1e-5;
  return (d.massMatrix(q + e * w) - d.massMatrix(q - e * w)) / (2.0 * e);
}

// ---------------------------------------------------------------------------------------------
// The lecture's numbers.

TEST_F(RigidBody, LectureArmHandComputed) {
  const RigidBodyDynamics d(lecture());
  const JointMatrix m = d.massMatrix(JointVector::Zero());
  // M33 = Mend L3^2 = 0.5 * 0.02^2 = 0.0002 kg m^2 (DESIGN.md "The physical arm").
  EXPECT_NEAR(m(2, 2), 0.0002, 1e-17);
  // M11 at q = 0 is the inertia of the stretched arm about joint 1: sum m r^2 =
  // 0.5 * 0.2^2 + 0.5 * 0.4^2 + 0.5 * 0.42^2 = 0.02 + 0.08 + 0.0882 = 0.1882.
  EXPECT_NEAR(m(0, 0), 0.1882, 1e-15);
  // M22 = 0.5 * 0.2^2 + 0.5 * 0.22^2 = 0.0442. Off the diagonal, stretched out, M_ij sums over the bodies
  // outside joint j the mass times its distances from joints i and j: M12 = 0.5 * 0.4 * 0.2 + 0.5 * 0.42 * 0.22.
  EXPECT_NEAR(m(1, 1), 0.0442, 1e-15);
  EXPECT_NEAR(m(0, 1), 0.5 * 0.4 * 0.2 + 0.5 * 0.42 * 0.22, 1e-15);
  EXPECT_NEAR(m(0, 2), 0.5 * 0.42 * 0.02, 1e-15);
  EXPECT_NEAR(m(1, 2), 0.5 * 0.22 * 0.02, 1e-15);
  // Gravity at q = 0 (stretched horizontally): g3 = 0.5 * 9.81 * 0.02 = 0.0981 N m,
  // g1 = 9.81 * 0.5 * (0.2 + 0.4 + 0.42) = 5.0031 N m.
  const JointVector g = d.gravity(JointVector::Zero());
  EXPECT_NEAR(g[2], 0.0981, 1e-15);
  EXPECT_NEAR(g[1], 9.81 * 0.5 * (0.2 + 0.22), 1e-14);
  EXPECT_NEAR(g[0], 5.0031, 1e-14);
}

// ---------------------------------------------------------------------------------------------
// Structure of M, C and g.

TEST_F(RigidBody, MassMatrixIsSymmetricPositiveDefinite) {
  for (const RigidBodyParams& p : parameterSets(rng_)) {
    const RigidBodyDynamics d(p);
    for (int i = 0; i < kSamples; ++i) {
      const JointVector q = randomVector(rng_, kPi);
      const JointMatrix m = d.massMatrix(q);
      ASSERT_EQ((m - m.transpose()).norm(), 0.0) << "sample " << i;
      const Eigen::SelfAdjointEigenSolver<JointMatrix> eig(m);
      ASSERT_GT(eig.eigenvalues().minCoeff(), 0.0) << "sample " << i << " q " << q.transpose();
    }
  }
}

TEST_F(RigidBody, MassMatrixDerivativeMatchesFiniteDifferences) {
  constexpr double e = 1e-5;
  for (const RigidBodyParams& p : parameterSets(rng_)) {
    const RigidBodyDynamics d(p);
    for (int i = 0; i < kSamples; ++i) {
      const JointVector q = randomVector(rng_, kPi);
      const double scale = d.massMatrix(q).norm();
      for (int k = 0; k < kNumJoints; ++k) {
        const JointVector dq = e * JointVector::Unit(k);
        const JointMatrix fd = (d.massMatrix(q + dq) - d.massMatrix(q - dq)) / (2.0 * e);
        // Central differences: truncation e^2 |M'''| / 6 ~ 1e-11 scale, rounding 1e-16 / e ~ 1e-11 scale.
        ASSERT_LT((d.massMatrixDerivative(q, k) - fd).norm(), 1e-8 * scale) << "sample " << i << " k " << k;
      }
      ASSERT_EQ(d.massMatrixDerivative(q, 0).norm(), 0.0);  // M does not depend on q1
    }
  }
}

TEST_F(RigidBody, MassMatrixRateMinusTwoCoriolisIsSkewSymmetric) {
  for (const RigidBodyParams& p : parameterSets(rng_)) {
    const RigidBodyDynamics d(p);
    for (int i = 0; i < kSamples; ++i) {
      const JointVector q = randomVector(rng_, kPi);
      const JointVector w = randomVector(rng_, 5.0);
      const JointMatrix n = massMatrixRateByDifferences(d, q, w) - 2.0 * d.coriolisMatrix(q, w);
      const double scale = d.massMatrix(q).norm() * w.norm();
      ASSERT_LT((n + n.transpose()).norm(), 1e-8 * scale) << "sample " << i;
      // Hence x' (dM/dt - 2C) x = 0 for every x: the power balance d/dt (1/2 w' M w) = w' (tau - g - f).
      const JointVector x = randomVector(rng_, 1.0);
      ASSERT_LT(std::abs(x.dot(n * x)), 1e-8 * scale) << "sample " << i;
    }
  }
}

TEST_F(RigidBody, CoriolisVectorIsTheCoriolisMatrixTimesTheVelocity) {
  for (const RigidBodyParams& p : parameterSets(rng_)) {
    const RigidBodyDynamics d(p);
    for (int i = 0; i < kSamples; ++i) {
      const JointVector q = randomVector(rng_, kPi);
      const JointVector w = randomVector(rng_, 5.0);
      const JointMatrix c = d.coriolisMatrix(q, w);
      // Relative to the size of the terms summed: |C| |w|.
      ASSERT_LE((d.coriolis(q, w) - c * w).norm(), 1e-12 * c.norm() * w.norm()) << "sample " << i;
    }
  }
}

TEST_F(RigidBody, GravityIsTheGradientOfThePotentialEnergy) {
  constexpr double e = 1e-5;
  for (const RigidBodyParams& p : parameterSets(rng_)) {
    const RigidBodyDynamics d(p);
    const double scale = p.gravity_m_s2 * (p.links[0].mass_kg + p.links[1].mass_kg + p.links[2].mass_kg) *
                         (p.link_lengths_m[0] + p.link_lengths_m[1] + p.link_lengths_m[2]);
    for (int i = 0; i < kSamples; ++i) {
      const JointVector q = randomVector(rng_, kPi);
      const JointVector g = d.gravity(q);
      for (int k = 0; k < kNumJoints; ++k) {
        const JointVector dq = e * JointVector::Unit(k);
        const double fd = (d.potentialEnergy(q + dq) - d.potentialEnergy(q - dq)) / (2.0 * e);
        ASSERT_NEAR(g[k], fd, 1e-9 * scale) << "sample " << i << " joint " << k;
      }
    }
  }
}

// ---------------------------------------------------------------------------------------------
// The seed model read as M a + bias.

TEST(SeedModelAsDynamics, MassMatrixAndBiasReproduceItsOwnStep) {
  std::mt19937_64 rng(kSeed);
  const SeedModel model{SeedModelConfig{}};
  for (int i = 0; i < kSamples; ++i) {
    const JointVector q = randomVector(rng, kPi);
    const JointVector w = randomVector(rng, 5.0);
    const JointVector tau = randomVector(rng, 2.0);
    JointState s{q, w};
    model.step(s, tau);
    const JointVector expected = w + 0.001 * model.massMatrix(q).inverse() * (tau - model.bias(q, w));
    for (int k = 0; k < kNumJoints; ++k) {
      ASSERT_NEAR(s.velocity_rad_s[k], expected[k], 1e-15) << "sample " << i << " joint " << k;
      ASSERT_NEAR(s.position_rad[k], q[k] + 0.001 * w[k], 1e-15) << "sample " << i << " joint " << k;
    }
  }
  // M = diag(M_i L_i) with M = (1.5, 1.0, 0.5), L = (0.2, 0.2, 0.02).
  const JointMatrix m = model.massMatrix(JointVector::Zero());
  EXPECT_NEAR(m(0, 0), 0.3, 1e-16);
  EXPECT_NEAR(m(1, 1), 0.2, 1e-16);
  EXPECT_NEAR(m(2, 2), 0.01, 1e-17);
  EXPECT_EQ(m(0, 1), 0.0);
}

}  // namespace
}  // namespace arm
