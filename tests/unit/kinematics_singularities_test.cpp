// Inverse kinematics at its singularities: the stretched arm (|c2| = 1, both solutions coincide), the folded arm
// at the minimum reach, and the wrist on joint 1, where q1 comes from the hint.
#include "arm_math/kinematics.hpp"

#include <gtest/gtest.h>

#include <cmath>
#include <random>

#include "arm_math/angles.hpp"
#include "kinematics_test_support.hpp"

namespace arm {
namespace {

// ---------------------------------------------------------------------------------------------
// The stretched-arm singularity: |c2| = 1, both solutions coincide.

void expectStretchedSolution(const ArmGeometry& g, const Pose2d& pose, double q2_tol) {
  const IkResult r = inverseKinematics(g, pose);
  ASSERT_TRUE(r.ok()) << pose.x << " " << pose.y;
  ASSERT_TRUE(allFinite(r));
  for (const IkSolution& s : r.solutions) {
    EXPECT_NEAR(s.q[1], 0.0, q2_tol) << toString(s.elbow);
    const Pose2d fk = forwardKinematics(g, s.q);
    EXPECT_NEAR(fk.x, pose.x, kRoundTripTol) << toString(s.elbow);
    EXPECT_NEAR(fk.y, pose.y, kRoundTripTol) << toString(s.elbow);
    EXPECT_LT(angleDistance(fk.alpha, pose.alpha), kRoundTripTol) << toString(s.elbow);
  }
  for (int j = 0; j < kNumJoints; ++j) {  // modulo 2 pi: q3 may sit on either side of +-pi
    EXPECT_LE(angleDistance(r.solutions[0].q[j], r.solutions[1].q[j]), 2 * q2_tol + 1e-15) << "joint " << j;
  }
}

TEST(IkSingularity, StretchedAlongX) {
  // c2 = (0.16 - 0.04 - 0.04) / 0.08 = 1: both solutions are q = 0 exactly.
  const IkResult r = inverseKinematics(ArmGeometry{}, {0.4, 0.0, 0.0});
  ASSERT_TRUE(r.ok());
  for (const IkSolution& s : r.solutions) {
    EXPECT_EQ(s.q[0], 0.0) << toString(s.elbow);
    EXPECT_EQ(s.q[1], 0.0) << toString(s.elbow);
    EXPECT_EQ(s.q[2], 0.0) << toString(s.elbow);
  }
  expectStretchedSolution(ArmGeometry{}, {0.4, 0.0, 0.0}, 0.0);
  expectStretchedSolution(ArmGeometry{}, {0.0, 0.4, 0.3}, 0.0);
  expectStretchedSolution(ArmGeometry{}, {-0.4, 0.0, -2.0}, 0.0);
}

TEST(IkSingularity, AnyPointAtFullReach) {
  // At |c2| = 1 q2 = acos(c2) has infinite slope: a rounding of c2 by one ulp (2.2e-16) moves q2 by
  // sqrt(2 * 2.2e-16) = 2.1e-8. The tool point still lands to 1e-9 (its error is second order in q2).
  std::mt19937 rng(kSeed + 3);
  std::uniform_real_distribution<double> angle(-kPi, kPi);
  for (int i = 0; i < 1000; ++i) {
    const double phi = angle(rng);
    SCOPED_TRACE(::testing::Message() << "seed " << kSeed + 3 << " sample " << i << " phi " << phi);
    expectStretchedSolution(ArmGeometry{}, {0.4 * std::cos(phi), 0.4 * std::sin(phi), angle(rng)}, 1e-7);
    if (HasFailure()) return;
  }
}

TEST(IkSingularity, FullReachWithTcpOffset) {
  // d = 0.05: wrist at (0.4, 0) when the tool is at (0.45, 0) with alpha = 0, or at (0.35, 0) with alpha = pi.
  const ArmGeometry g = geometry(0.2, 0.2, 0.05);
  expectStretchedSolution(g, {0.45, 0.0, 0.0}, 1e-7);
  expectStretchedSolution(g, {0.35, 0.0, kPi}, 1e-7);
}

TEST(IkSingularity, BeyondFullReachByRoundingIsStillSolvable) {
  // 1e-13 relative beyond: c2 = 1 + 4e-13, inside the rounding tolerance, clamped to q2 = 0 exactly.
  const double r0 = 0.4 * (1.0 + 1e-13);
  const IkResult r = inverseKinematics(ArmGeometry{}, {r0, 0.0, 0.0});
  ASSERT_TRUE(r.ok());
  for (const IkSolution& s : r.solutions) EXPECT_EQ(s.q[1], 0.0);
  expectStretchedSolution(ArmGeometry{}, {r0, 0.0, 0.0}, 0.0);
  expectStretchedSolution(ArmGeometry{}, {0.0, -r0, 1.0}, 0.0);
}

TEST(IkSingularity, BeyondFullReachByAMicrometreIsNot) {
  const IkResult r = inverseKinematics(ArmGeometry{}, {0.4 + 1e-6, 0.0, 0.0});
  EXPECT_EQ(r.error, IkError::BeyondReach);
  EXPECT_TRUE(allFinite(r));
  const IkResult r2 = inverseKinematics(ArmGeometry{}, {0.0, -(0.4 + 1e-6), 0.0});
  EXPECT_EQ(r2.error, IkError::BeyondReach);
}

TEST(IkSingularity, FoldedAtMinimumReachWithUnequalLinks) {
  // L = (0.3, 0.1), target at exactly 0.2 = L1 - L2: c2 = (0.04 - 0.09 - 0.01) / 0.06 = -1, q2 = +-pi.
  const ArmGeometry g = geometry(0.3, 0.1, 0.0);
  const IkResult r = inverseKinematics(g, {0.2, 0.0, 0.0});
  ASSERT_TRUE(r.ok());
  ASSERT_TRUE(allFinite(r));
  for (const IkSolution& s : r.solutions) {
    EXPECT_LT(angleDistance(s.q[1], kPi), 1e-7) << toString(s.elbow);
    EXPECT_NEAR(s.q[0], 0.0, 1e-7) << toString(s.elbow);
    const Pose2d fk = forwardKinematics(g, s.q);
    EXPECT_NEAR(fk.x, 0.2, kRoundTripTol);
    EXPECT_NEAR(fk.y, 0.0, kRoundTripTol);
    EXPECT_LT(angleDistance(fk.alpha, 0.0), kRoundTripTol);
  }
}

// ---------------------------------------------------------------------------------------------
// The wrist on joint 1 (L1 == L2): q1 is free, the arm is folded, q1 comes from the hint.

TEST(IkAtOrigin, FoldedArmTakesQ1FromTheHint) {
  const ArmGeometry g;
  for (const double hint : {0.0, 0.7, -2.0, kPi}) {
    SCOPED_TRACE(::testing::Message() << "hint " << hint);
    const IkResult r = inverseKinematics(g, {0.0, 0.0, 0.25}, hint);
    ASSERT_TRUE(r.ok());
    ASSERT_TRUE(allFinite(r));
    EXPECT_EQ(r.wrist_distance_m, 0.0);
    for (const IkSolution& s : r.solutions) {
      EXPECT_EQ(s.q[0], hint) << toString(s.elbow);
      EXPECT_EQ(s.q[1], kPi) << toString(s.elbow);  // folded; pi, not -pi, for both elbows
      EXPECT_NEAR(s.q[2], wrapToPi(0.25 - hint - kPi), 1e-15) << toString(s.elbow);
      const Pose2d fk = forwardKinematics(g, s.q);
      EXPECT_NEAR(fk.x, 0.0, 1e-15);
      EXPECT_NEAR(fk.y, 0.0, 1e-15);
      EXPECT_LT(angleDistance(fk.alpha, 0.25), 1e-15);
    }
  }
}

TEST(IkAtOrigin, HintIsWrapped) {
  const IkResult r = inverseKinematics(ArmGeometry{}, {0.0, 0.0, 0.0}, 4.0);
  ASSERT_TRUE(r.ok());
  EXPECT_NEAR(r.solutions[0].q[0], 4.0 - kTwoPi, 1e-15);
  EXPECT_NEAR(r.solutions[1].q[0], 4.0 - kTwoPi, 1e-15);
}

TEST(IkAtOrigin, WristAtOriginWithTcpOffset) {
  // d = 0.05: tool 0.05 along alpha = 1 from the base puts the wrist on joint 1.
  const ArmGeometry g = geometry(0.2, 0.2, 0.05);
  const Pose2d pose{0.05 * std::cos(1.0), 0.05 * std::sin(1.0), 1.0};
  const IkResult r = inverseKinematics(g, pose, -0.4);
  ASSERT_TRUE(r.ok());
  ASSERT_TRUE(allFinite(r));
  for (const IkSolution& s : r.solutions) {
    EXPECT_EQ(s.q[0], -0.4);
    EXPECT_EQ(s.q[1], kPi);
    const Pose2d fk = forwardKinematics(g, s.q);
    EXPECT_NEAR(fk.x, pose.x, 1e-15);
    EXPECT_NEAR(fk.y, pose.y, 1e-15);
    EXPECT_LT(angleDistance(fk.alpha, pose.alpha), 1e-15);
    const ArmPoints pts = armPoints(g, s.q);
    EXPECT_NEAR(pts.wrist.norm(), 0.0, 1e-15);
  }
}

}  // namespace
}  // namespace arm
