// Inverse kinematics of the 3-joint planar arm in closed form, two elbows, q2 < 0 is "elbow up": hand-worked
// values, round trips over random poses for both elbows, and the elbow convention.
#include "arm_math/kinematics.hpp"

#include <gtest/gtest.h>

#include <cmath>
#include <random>
#include <string>

#include "arm_math/angles.hpp"
#include "kinematics_test_support.hpp"

namespace arm {
namespace {

TEST(InverseKinematics, HandWorkedBothElbows) {
  // Pose (0.2, 0.2, pi/2), from q = (0, pi/2, 0). c2 = (0.08 - 0.04 - 0.04) / 0.08 = 0.
  //   down: q2 = +pi/2, q1 = atan2(0.2, 0.2) - atan2(0.2, 0.2) = 0,      q3 = pi/2 - 0 - pi/2 = 0
  //   up:   q2 = -pi/2, q1 = atan2(0.2, 0.2) - atan2(-0.2, 0.2) = pi/2, q3 = pi/2 - pi/2 + pi/2 = pi/2
  // Elbow up puts the elbow at (0, 0.2), above the line base-wrist; elbow down at (0.2, 0).
  const IkResult r = inverseKinematics(ArmGeometry{}, {0.2, 0.2, kPi / 2});
  ASSERT_TRUE(r.ok());
  EXPECT_EQ(r.error, IkError::None);
  EXPECT_NEAR(r.wrist_distance_m, std::sqrt(0.08), kHandTol);
  const IkSolution& up = r.solution(Elbow::Up);
  const IkSolution& down = r.solution(Elbow::Down);
  EXPECT_EQ(up.elbow, Elbow::Up);
  EXPECT_EQ(down.elbow, Elbow::Down);
  EXPECT_EQ(&r.solutions[0], &up);
  EXPECT_EQ(&r.solutions[1], &down);
  EXPECT_NEAR(down.q[0], 0.0, kHandTol);
  EXPECT_NEAR(down.q[1], kPi / 2, kHandTol);
  EXPECT_NEAR(down.q[2], 0.0, kHandTol);
  EXPECT_NEAR(up.q[0], kPi / 2, kHandTol);
  EXPECT_NEAR(up.q[1], -kPi / 2, kHandTol);
  EXPECT_NEAR(up.q[2], kPi / 2, kHandTol);
  EXPECT_GT(armPoints(ArmGeometry{}, up.q).elbow.y(), armPoints(ArmGeometry{}, down.q).elbow.y());
}

TEST(InverseKinematics, HandWorkedWithTcpOffset) {
  // d = 0.1, pose (0.2, 0.3, pi/2): the wrist is (0.2, 0.3 - 0.1) = (0.2, 0.2): same joints as above.
  const IkResult r = inverseKinematics(geometry(0.2, 0.2, 0.1), {0.2, 0.3, kPi / 2});
  ASSERT_TRUE(r.ok());
  EXPECT_NEAR(r.wrist_distance_m, std::sqrt(0.08), 1e-15);
  EXPECT_NEAR(r.solution(Elbow::Down).q[0], 0.0, 1e-15);
  EXPECT_NEAR(r.solution(Elbow::Down).q[1], kPi / 2, 1e-15);
  EXPECT_NEAR(r.solution(Elbow::Down).q[2], 0.0, 1e-15);
  EXPECT_NEAR(r.solution(Elbow::Up).q[1], -kPi / 2, 1e-15);
}

TEST(InverseKinematics, ElbowOf) {
  EXPECT_EQ(elbowOf({0.0, -0.1, 0.0}), Elbow::Up);
  EXPECT_EQ(elbowOf({0.0, 0.1, 0.0}), Elbow::Down);
  EXPECT_STREQ(toString(Elbow::Up), "up");
  EXPECT_STREQ(toString(Elbow::Down), "down");
  EXPECT_STREQ(toString(ElbowChoice::Default), "default");
  EXPECT_STREQ(toString(ElbowChoice::Nearest), "nearest");
}

// A reachable pose drawn at random: wrist radius in [|L1 - L2|, L1 + L2), any direction, any alpha.
Pose2d randomReachablePose(const ArmGeometry& g, std::mt19937& rng) {
  const double l1 = g.link_lengths_m[0];
  const double l2 = g.link_lengths_m[1];
  std::uniform_real_distribution<double> radius(std::abs(l1 - l2), l1 + l2);
  std::uniform_real_distribution<double> angle(-kPi, kPi);
  const double r = radius(rng);
  const double phi = angle(rng);
  const double alpha = angle(rng);
  return {r * std::cos(phi) + g.tcp_offset_m * std::cos(alpha), r * std::sin(phi) + g.tcp_offset_m * std::sin(alpha),
          alpha};
}

class IkRoundTrip : public ::testing::TestWithParam<ArmGeometry> {};

TEST_P(IkRoundTrip, ForwardOfInverseIsThePoseForBothElbows) {
  const ArmGeometry g = GetParam();
  RecordProperty("seed", static_cast<int>(kSeed));
  std::mt19937 rng(kSeed);
  for (int i = 0; i < kRandomPoses; ++i) {
    const Pose2d pose = randomReachablePose(g, rng);
    const IkResult r = inverseKinematics(g, pose);
    ASSERT_TRUE(r.ok()) << "seed " << kSeed << " sample " << i << " pose (" << pose.x << ", " << pose.y << ", "
                        << pose.alpha << ")";
    for (const Elbow elbow : {Elbow::Up, Elbow::Down}) {
      const IkSolution& s = r.solution(elbow);
      ASSERT_EQ(s.elbow, elbow);
      ASSERT_TRUE(s.q.allFinite()) << "sample " << i;
      const Pose2d fk = forwardKinematics(g, s.q);
      ASSERT_NEAR(fk.x, pose.x, kRoundTripTol) << "seed " << kSeed << " sample " << i << " elbow " << toString(elbow);
      ASSERT_NEAR(fk.y, pose.y, kRoundTripTol) << "seed " << kSeed << " sample " << i << " elbow " << toString(elbow);
      ASSERT_LT(angleDistance(fk.alpha, pose.alpha), kRoundTripTol)
          << "seed " << kSeed << " sample " << i << " elbow " << toString(elbow);
      // Every joint angle is in (-pi, pi].
      for (int j = 0; j < kNumJoints; ++j) {
        ASSERT_GT(s.q[j], -kPi) << "sample " << i << " joint " << j;
        ASSERT_LE(s.q[j], kPi) << "sample " << i << " joint " << j;
      }
    }
    // The lecture's convention: elbow up has q2 <= 0, elbow down q2 >= 0.
    ASSERT_LE(r.solution(Elbow::Up).q[1], 0.0) << "seed " << kSeed << " sample " << i;
    ASSERT_GE(r.solution(Elbow::Down).q[1], 0.0) << "seed " << kSeed << " sample " << i;
    // Mirror images: q2 of one elbow is minus q2 of the other.
    ASSERT_NEAR(r.solution(Elbow::Up).q[1], -r.solution(Elbow::Down).q[1], 1e-15) << "sample " << i;
  }
}

TEST_P(IkRoundTrip, InverseOfForwardRecoversTheJoints) {
  const ArmGeometry g = GetParam();
  RecordProperty("seed", static_cast<int>(kSeed + 1));
  std::mt19937 rng(kSeed + 1);
  std::uniform_real_distribution<double> angle(-kPi, kPi);
  // Keep q2 away from 0 and pi, where q2 is ill-conditioned in c2 (see the singularity tests).
  std::uniform_real_distribution<double> elbow_magnitude(0.01, kPi - 0.01);
  std::bernoulli_distribution negative(0.5);
  for (int i = 0; i < kRandomPoses; ++i) {
    const double q2 = negative(rng) ? -elbow_magnitude(rng) : elbow_magnitude(rng);
    const JointVector q{angle(rng), q2, angle(rng)};
    const IkResult r = inverseKinematics(g, forwardKinematics(g, q));
    ASSERT_TRUE(r.ok()) << "seed " << kSeed + 1 << " sample " << i;
    const IkSolution& s = r.solution(elbowOf(q));
    for (int j = 0; j < kNumJoints; ++j) {
      ASSERT_LT(angleDistance(s.q[j], q[j]), kRoundTripTol)
          << "seed " << kSeed + 1 << " sample " << i << " joint " << j << " q = (" << q.transpose() << ") got ("
          << s.q.transpose() << ")";
    }
    ASSERT_EQ(elbowOf(s.q), elbowOf(q)) << "sample " << i;
  }
}

INSTANTIATE_TEST_SUITE_P(Geometries, IkRoundTrip,
                         ::testing::Values(geometry(0.2, 0.2, 0.0), geometry(0.2, 0.2, 0.05),
                                           geometry(0.3, 0.1, 0.0), geometry(0.3, 0.1, 0.03)),
                         [](const ::testing::TestParamInfo<ArmGeometry>& param) {
                           switch (param.index) {
                             case 0: return std::string("Default");
                             case 1: return std::string("DefaultWithTcpOffset");
                             case 2: return std::string("UnequalLinks");
                             default: return std::string("UnequalLinksWithTcpOffset");
                           }
                         });

TEST(InverseKinematics, Q1HintIsIgnoredAwayFromTheOrigin) {
  const IkResult a = inverseKinematics(ArmGeometry{}, {0.3, 0.1, 0.2}, 0.0);
  const IkResult b = inverseKinematics(ArmGeometry{}, {0.3, 0.1, 0.2}, 2.5);
  ASSERT_TRUE(a.ok());
  ASSERT_TRUE(b.ok());
  EXPECT_EQ(a.solutions[0].q, b.solutions[0].q);
  EXPECT_EQ(a.solutions[1].q, b.solutions[1].q);
}

}  // namespace
}  // namespace arm
