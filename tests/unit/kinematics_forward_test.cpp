// Direct kinematics of the 3-joint planar arm, X = L1 c1 + L2 c12 + d c123, Y = L1 s1 + L2 s12 + d s123,
// alpha = q1 + q2 + q3, and armPoints: the same arm through the chain of roto-translations.
#include "arm_math/kinematics.hpp"

#include <gtest/gtest.h>

#include <cmath>
#include <random>

#include "arm_math/angles.hpp"
#include "kinematics_test_support.hpp"

namespace arm {
namespace {

void expectPoseNear(const Pose2d& got, const Pose2d& want, double tol) {
  EXPECT_NEAR(got.x, want.x, tol);
  EXPECT_NEAR(got.y, want.y, tol);
  EXPECT_NEAR(got.alpha, want.alpha, tol);
}

// ---------------------------------------------------------------------------------------------
// Direct kinematics, default geometry L = (0.2, 0.2, 0.02), d = 0.

TEST(ForwardKinematics, DefaultGeometryIsTheLectures) {
  const ArmGeometry g;
  EXPECT_EQ(g.link_lengths_m[0], 0.2);
  EXPECT_EQ(g.link_lengths_m[1], 0.2);
  EXPECT_EQ(g.link_lengths_m[2], 0.02);
  EXPECT_EQ(g.tcp_offset_m, 0.0);
}

TEST(ForwardKinematics, StretchedAlongX) {
  const Pose2d p = forwardKinematics(ArmGeometry{}, {0.0, 0.0, 0.0});
  EXPECT_EQ(p.x, 0.4);
  EXPECT_EQ(p.y, 0.0);
  EXPECT_EQ(p.alpha, 0.0);
}

TEST(ForwardKinematics, StretchedAlongY) {
  // q1 = pi/2: both links point up; the wrist is at (0, 0.4), alpha = pi/2.
  expectPoseNear(forwardKinematics(ArmGeometry{}, {kPi / 2, 0.0, 0.0}), {0.0, 0.4, kPi / 2}, kHandTol);
}

TEST(ForwardKinematics, ElbowAtRightAngle) {
  // q2 = pi/2 is relative to link 1: link 1 along x to (0.2, 0), link 2 up to (0.2, 0.2).
  expectPoseNear(forwardKinematics(ArmGeometry{}, {0.0, kPi / 2, 0.0}), {0.2, 0.2, kPi / 2}, kHandTol);
}

TEST(ForwardKinematics, ThirdJointOnlyTurnsAlphaWhenOffsetIsZero) {
  expectPoseNear(forwardKinematics(ArmGeometry{}, {0.0, 0.0, 1.0}), {0.4, 0.0, 1.0}, kHandTol);
}

TEST(ForwardKinematics, HandWorkedGeneralPose) {
  // q = (pi/6, pi/3, -pi/4): q1 = 30 deg, q12 = 90 deg, q123 = 45 deg.
  //   X = 0.2 cos 30 + 0.2 cos 90 = 0.2 * 0.8660254037844386 + 0 = 0.17320508075688773
  //   Y = 0.2 sin 30 + 0.2 sin 90 = 0.1 + 0.2 = 0.3
  //   alpha = pi/4
  const JointVector q{kPi / 6, kPi / 3, -kPi / 4};
  expectPoseNear(forwardKinematics(ArmGeometry{}, q), {0.17320508075688773, 0.3, kPi / 4}, kHandTol);

  // With d = 0.05 the tool point is 0.05 further along 45 deg: + 0.05 * 0.7071067811865476 on each axis.
  //   X = 0.17320508075688773 + 0.035355339059327376 = 0.2085604198162151
  //   Y = 0.3 + 0.035355339059327376 = 0.3353553390593274
  expectPoseNear(forwardKinematics(geometry(0.2, 0.2, 0.05), q), {0.2085604198162151, 0.3353553390593274, kPi / 4},
                 kHandTol);
}

TEST(ForwardKinematics, TcpOffsetAlongTheLastLink) {
  const ArmGeometry g = geometry(0.2, 0.2, 0.1);
  expectPoseNear(forwardKinematics(g, {0.0, 0.0, 0.0}), {0.5, 0.0, 0.0}, kHandTol);
  // The last link turned up by 90 deg: tool at the wrist (0.4, 0) plus (0, 0.1).
  expectPoseNear(forwardKinematics(g, {0.0, 0.0, kPi / 2}), {0.4, 0.1, kPi / 2}, kHandTol);
  // Folded back: wrist at the origin, tool 0.1 along alpha = pi + 0.5.
  expectPoseNear(forwardKinematics(g, {0.0, kPi, 0.5}),
                 {0.1 * std::cos(kPi + 0.5), 0.1 * std::sin(kPi + 0.5), kPi + 0.5}, kHandTol);
}

TEST(ForwardKinematics, UnequalLinks) {
  // L = (0.3, 0.1): q = (0, pi/2, 0) -> (0.3, 0.1, pi/2); q = (pi, 0, 0) -> (-0.4, 0, pi).
  const ArmGeometry g = geometry(0.3, 0.1, 0.0);
  expectPoseNear(forwardKinematics(g, {0.0, kPi / 2, 0.0}), {0.3, 0.1, kPi / 2}, kHandTol);
  expectPoseNear(forwardKinematics(g, {kPi, 0.0, 0.0}), {-0.4, 0.0, kPi}, kHandTol);
}

// ---------------------------------------------------------------------------------------------
// armPoints: the same arm through the chain of roto-translations.

TEST(ArmPoints, HandWorkedJointPositions) {
  // q = (pi/6, pi/3, -pi/4), d = 0.05: see HandWorkedGeneralPose.
  const ArmPoints pts = armPoints(geometry(0.2, 0.2, 0.05), {kPi / 6, kPi / 3, -kPi / 4});
  EXPECT_EQ(pts.base, Eigen::Vector2d(0.0, 0.0));
  EXPECT_NEAR(pts.elbow.x(), 0.17320508075688773, kHandTol);  // 0.2 cos 30
  EXPECT_NEAR(pts.elbow.y(), 0.1, kHandTol);                  // 0.2 sin 30
  EXPECT_NEAR(pts.wrist.x(), 0.17320508075688773, kHandTol);  // + 0.2 cos 90
  EXPECT_NEAR(pts.wrist.y(), 0.3, kHandTol);                  // + 0.2 sin 90
  EXPECT_NEAR(pts.tool.x(), 0.2085604198162151, kHandTol);    // + 0.05 cos 45
  EXPECT_NEAR(pts.tool.y(), 0.3353553390593274, kHandTol);    // + 0.05 sin 45
}

TEST(ArmPoints, StretchedArm) {
  const ArmPoints pts = armPoints(geometry(0.3, 0.1, 0.02), {0.0, 0.0, 0.0});
  EXPECT_NEAR(pts.elbow.x(), 0.3, kHandTol);
  EXPECT_EQ(pts.elbow.y(), 0.0);
  EXPECT_NEAR(pts.wrist.x(), 0.4, kHandTol);
  EXPECT_EQ(pts.wrist.y(), 0.0);
  EXPECT_NEAR(pts.tool.x(), 0.42, kHandTol);
  EXPECT_EQ(pts.tool.y(), 0.0);
}

TEST(ArmPoints, AgreesWithForwardKinematics) {
  std::mt19937 rng(kSeed);
  std::uniform_real_distribution<double> angle(-kPi, kPi);
  for (const ArmGeometry& g : {geometry(0.2, 0.2, 0.0), geometry(0.2, 0.2, 0.05), geometry(0.3, 0.1, 0.03)}) {
    for (int i = 0; i < 1000; ++i) {
      const JointVector q{angle(rng), angle(rng), angle(rng)};
      const Pose2d fk = forwardKinematics(g, q);
      const ArmPoints pts = armPoints(g, q);
      ASSERT_NEAR(pts.tool.x(), fk.x, 1e-15) << "seed " << kSeed << " sample " << i << " d " << g.tcp_offset_m;
      ASSERT_NEAR(pts.tool.y(), fk.y, 1e-15) << "seed " << kSeed << " sample " << i << " d " << g.tcp_offset_m;
      // The elbow is L1 from the base, the wrist L2 from the elbow, the tool d from the wrist.
      ASSERT_NEAR(pts.elbow.norm(), g.link_lengths_m[0], 1e-15) << "sample " << i;
      ASSERT_NEAR((pts.wrist - pts.elbow).norm(), g.link_lengths_m[1], 1e-15) << "sample " << i;
      ASSERT_NEAR((pts.tool - pts.wrist).norm(), g.tcp_offset_m, 1e-15) << "sample " << i;
      // The wrist is the tool point minus d along alpha, as IK assumes.
      ASSERT_NEAR(pts.wrist.x(), fk.x - g.tcp_offset_m * std::cos(fk.alpha), 1e-15) << "sample " << i;
      ASSERT_NEAR(pts.wrist.y(), fk.y - g.tcp_offset_m * std::sin(fk.alpha), 1e-15) << "sample " << i;
    }
  }
}

}  // namespace
}  // namespace arm
