// Inverse kinematics of unreachable and invalid targets: an error with a reason, never a NaN.
#include "arm_math/kinematics.hpp"

#include <gtest/gtest.h>

#include <cmath>
#include <limits>
#include <random>
#include <string>

#include "arm_math/angles.hpp"
#include "kinematics_test_support.hpp"

namespace arm {
namespace {

const double kNaNIk = std::numeric_limits<double>::quiet_NaN();
const double kInfIk = std::numeric_limits<double>::infinity();

TEST(InverseKinematicsErrors, BeyondReach) {
  const ArmGeometry g;
  const IkResult r = inverseKinematics(g, {0.5, 0.0, 0.0});
  EXPECT_FALSE(r.ok());
  EXPECT_EQ(r.error, IkError::BeyondReach);
  EXPECT_TRUE(allFinite(r));
  EXPECT_NEAR(r.wrist_distance_m, 0.5, 1e-15);
  const std::string text = describe(g, r);
  EXPECT_NE(text.find("0.5000"), std::string::npos) << text;  // where the wrist is
  EXPECT_NE(text.find("0.4000"), std::string::npos) << text;  // the reach L1 + L2
  EXPECT_NE(text.find("beyond"), std::string::npos) << text;
}

TEST(InverseKinematicsErrors, BeyondReachCountsTheTcpOffset) {
  // d = 0.1: tool at (0.45, 0) with alpha = 0 has its wrist at 0.35 (reachable);
  // with alpha = pi the wrist is at 0.55 (not).
  const ArmGeometry g = geometry(0.2, 0.2, 0.1);
  EXPECT_TRUE(inverseKinematics(g, {0.45, 0.0, 0.0}).ok());
  const IkResult r = inverseKinematics(g, {0.45, 0.0, kPi});
  EXPECT_EQ(r.error, IkError::BeyondReach);
  EXPECT_TRUE(allFinite(r));
  EXPECT_NEAR(r.wrist_distance_m, 0.55, 1e-15);
  const std::string text = describe(g, r);
  EXPECT_NE(text.find("0.5500"), std::string::npos) << text;
  EXPECT_NE(text.find("0.4000"), std::string::npos) << text;
}

TEST(InverseKinematicsErrors, ManyBeyondReachTargetsAreErrorsWithoutNaN) {
  std::mt19937 rng(kSeed + 2);
  std::uniform_real_distribution<double> radius(0.4 + 1e-6, 10.0);
  std::uniform_real_distribution<double> angle(-kPi, kPi);
  for (int i = 0; i < kRandomPoses; ++i) {
    const double r0 = radius(rng);
    const double phi = angle(rng);
    const IkResult r = inverseKinematics(ArmGeometry{}, {r0 * std::cos(phi), r0 * std::sin(phi), angle(rng)});
    ASSERT_EQ(r.error, IkError::BeyondReach) << "seed " << kSeed + 2 << " sample " << i << " r " << r0;
    ASSERT_TRUE(allFinite(r)) << "sample " << i;
    ASSERT_NEAR(r.wrist_distance_m, r0, 1e-12) << "sample " << i;
  }
}

TEST(InverseKinematicsErrors, HugeTargetIsBeyondReachNotNaN) {
  // x^2 + y^2 overflows to Inf; still an error, and the distance is still finite.
  const IkResult r = inverseKinematics(ArmGeometry{}, {1e300, -1e300, 0.0});
  EXPECT_EQ(r.error, IkError::BeyondReach);
  EXPECT_TRUE(allFinite(r));
  EXPECT_NEAR(r.wrist_distance_m / 1e300, std::sqrt(2.0), 1e-15);
}

TEST(InverseKinematicsErrors, InsideReachWithUnequalLinks) {
  // L = (0.3, 0.1): minimum reach 0.2. Target at 0.1: c2 = (0.01 - 0.09 - 0.01) / 0.06 = -1.5.
  const ArmGeometry g = geometry(0.3, 0.1, 0.0);
  const IkResult r = inverseKinematics(g, {0.1, 0.0, 0.0});
  EXPECT_EQ(r.error, IkError::InsideReach);
  EXPECT_FALSE(r.ok());
  EXPECT_TRUE(allFinite(r));
  EXPECT_NEAR(r.wrist_distance_m, 0.1, 1e-15);
  const std::string text = describe(g, r);
  EXPECT_NE(text.find("0.1000"), std::string::npos) << text;
  EXPECT_NE(text.find("0.2000"), std::string::npos) << text;
  EXPECT_NE(text.find("inside"), std::string::npos) << text;

  // The base itself is inside the minimum reach, too.
  const IkResult origin = inverseKinematics(g, {0.0, 0.0, 1.0});
  EXPECT_EQ(origin.error, IkError::InsideReach);
  EXPECT_TRUE(allFinite(origin));
  // And just outside the minimum reach is fine.
  EXPECT_TRUE(inverseKinematics(g, {0.0, 0.2001, 1.0}).ok());
}

TEST(InverseKinematicsErrors, NonFiniteInput) {
  const ArmGeometry g;
  for (const Pose2d& pose : {Pose2d{kNaNIk, 0.1, 0.0}, Pose2d{0.1, kNaNIk, 0.0}, Pose2d{0.3, 0.1, kNaNIk},
                             Pose2d{kInfIk, 0.0, 0.0}, Pose2d{0.0, -kInfIk, 0.0}, Pose2d{0.3, 0.1, kInfIk}}) {
    const IkResult r = inverseKinematics(g, pose);
    EXPECT_EQ(r.error, IkError::NonFinite) << pose.x << " " << pose.y << " " << pose.alpha;
    EXPECT_FALSE(r.ok());
    EXPECT_TRUE(allFinite(r));
  }
  const IkResult hint = inverseKinematics(g, {0.3, 0.1, 0.0}, kNaNIk);
  EXPECT_EQ(hint.error, IkError::NonFinite);
  const std::string text = describe(g, hint);
  EXPECT_NE(text.find("NaN"), std::string::npos) << text;
  EXPECT_EQ(describe(g, inverseKinematics(g, {0.3, 0.1, 0.0})), "reachable");
}

}  // namespace
}  // namespace arm
