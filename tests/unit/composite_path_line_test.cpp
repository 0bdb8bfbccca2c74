// A path of one straight line in (x, y, alpha) (or joint space): the lecture's trajectory generator, a trapezoidal
// profile along the line from the current pose to the target.
#include <gtest/gtest.h>

#include <Eigen/Geometry>  // cross products
#include <cmath>

#include "arm_math/angles.hpp"
#include "arm_math/composite_path.hpp"

namespace arm::composite_path_line_test {
namespace {

CompositePath oneLine(const Eigen::Vector3d& start, const Eigen::Vector3d& goal, const ProfileLimits& limits = {}) {
  CompositePath path;
  path.add(PathPiece::line(start, goal), PieceRun{limits, 0, 0, 0.0});
  path.time();
  return path;
}

TEST(OneLinePath, StartAndGoalAreExact) {
  const Eigen::Vector3d start(0.4, 0.0, 0.0);
  const Eigen::Vector3d goal(0.1, 0.3, kPi / 2);
  const CompositePath line = oneLine(start, goal);
  EXPECT_EQ(line.start(), start);
  EXPECT_EQ(line.goal(), goal);
  EXPECT_NEAR(line.pieceProfile(0).distance(), (goal - start).norm(), 1e-15);
  EXPECT_EQ(line.duration_s(), TrapezoidalProfile((goal - start).norm(), ProfileLimits{}).duration_s());
  EXPECT_GT(line.duration_s(), 0.0);

  const PathSample first = line.sample(0.0);
  EXPECT_EQ(first.point, start);
  EXPECT_EQ(first.velocity, Eigen::Vector3d::Zero());
  EXPECT_EQ(first.progress, 0.0);

  const PathSample last = line.sample(line.duration_s());
  EXPECT_EQ(last.point, goal);  // exactly, not start + direction * length
  EXPECT_EQ(last.velocity, Eigen::Vector3d::Zero());
  EXPECT_EQ(last.progress, 1.0);
  EXPECT_EQ(line.sample(line.duration_s() + 10.0).point, goal);
}

TEST(OneLinePath, HandWorkedAlongX) {
  // From 0 to (3, 0, 0) with the defaults (v = 1, a = d = 0.5): duration 3 / 1 + 1 + 1 = 5 s.
  const CompositePath line = oneLine({0.0, 0.0, 0.0}, {3.0, 0.0, 0.0});
  EXPECT_NEAR(line.duration_s(), 5.0, 1e-12);
  const PathSample s = line.sample(1.0);  // 0.5 a t^2 = 0.25, v = 0.5
  EXPECT_NEAR(s.point.x(), 0.25, 1e-12);
  EXPECT_EQ(s.point.y(), 0.0);
  EXPECT_EQ(s.point.z(), 0.0);
  EXPECT_NEAR(s.velocity.x(), 0.5, 1e-12);
  EXPECT_NEAR(s.acceleration, 0.5, 1e-12);
  EXPECT_NEAR(s.progress, 0.25 / 3.0, 1e-12);
  EXPECT_NEAR(line.sample(2.5).point.x(), 1.5, 1e-12);  // the midpoint at half time
  EXPECT_NEAR(line.sample(2.5).progress, 0.5, 1e-12);
  EXPECT_NEAR(line.sample(4.5).acceleration, -0.5, 1e-12);
}

TEST(OneLinePath, EverySampleIsOnTheSegmentAndMovesTowardTheGoal) {
  const Eigen::Vector3d start(0.35, -0.1, 0.2);
  const Eigen::Vector3d goal(-0.05, 0.3, -1.3);
  const ProfileLimits limits{0.5, 2.0, 1.0};
  const CompositePath line = oneLine(start, goal, limits);
  const Eigen::Vector3d delta = goal - start;
  const double length = delta.norm();
  const Eigen::Vector3d direction = delta / length;

  double previous_progress = 0.0;
  const double dt = 1e-3;
  for (double t = 0.0; t <= line.duration_s() + 0.1; t += dt) {
    const PathSample s = line.sample(t);
    const Eigen::Vector3d from_start = s.point - start;
    // Collinear: nothing off the line start-goal ...
    ASSERT_LT(from_start.cross(direction).norm(), 1e-12) << "t = " << t;
    // ... and between the two ends.
    const double along = from_start.dot(direction);
    ASSERT_GE(along, -1e-15) << "t = " << t;
    ASSERT_LE(along, length + 1e-12) << "t = " << t;
    // Progress is the fraction of the length covered, 0..1, non-decreasing.
    ASSERT_GE(s.progress, 0.0) << "t = " << t;
    ASSERT_LE(s.progress, 1.0) << "t = " << t;
    ASSERT_GE(s.progress, previous_progress) << "t = " << t;
    ASSERT_NEAR(s.progress, along / length, 1e-12) << "t = " << t;
    previous_progress = s.progress;
    // The velocity points from start to goal, at most v_max fast.
    const double speed = s.velocity.norm();
    ASSERT_LE(speed, limits.max_velocity + 1e-12) << "t = " << t;
    ASSERT_NEAR(s.velocity.dot(direction), speed, 1e-12) << "t = " << t;
    ASSERT_LT(s.velocity.cross(direction).norm(), 1e-12) << "t = " << t;
  }
  EXPECT_EQ(previous_progress, 1.0);
}

TEST(OneLinePath, EmptyMove) {
  const Eigen::Vector3d p(0.2, 0.1, 0.5);
  const CompositePath line = oneLine(p, p);
  EXPECT_EQ(line.duration_s(), 0.0);
  for (const double t : {0.0, 1.0}) {
    const PathSample s = line.sample(t);
    EXPECT_EQ(s.point, p);
    EXPECT_EQ(s.velocity, Eigen::Vector3d::Zero());
    EXPECT_EQ(s.progress, 1.0);
    EXPECT_TRUE(s.point.allFinite());
  }
  const CompositePath empty;
  EXPECT_EQ(empty.duration_s(), 0.0);
  EXPECT_EQ(empty.sample(0.0).point, Eigen::Vector3d::Zero());
  EXPECT_TRUE(empty.sample(0.0).velocity.allFinite());
}

}  // namespace
}  // namespace arm::composite_path_line_test
