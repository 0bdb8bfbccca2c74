// A straight line in (x, y, alpha) (or joint space), timed by a trapezoidal profile along its length.
#include "arm_math/line_trajectory.hpp"

#include <gtest/gtest.h>

#include <Eigen/Geometry>  // cross products
#include <cmath>

#include "arm_math/angles.hpp"

namespace arm {
namespace {

TEST(LineTrajectory, StartAndGoalAreExact) {
  const Eigen::Vector3d start(0.4, 0.0, 0.0);
  const Eigen::Vector3d goal(0.1, 0.3, kPi / 2);
  const LineTrajectory line(start, goal, ProfileLimits{});
  EXPECT_EQ(line.start(), start);
  EXPECT_EQ(line.goal(), goal);
  EXPECT_NEAR(line.profile().distance(), (goal - start).norm(), 1e-15);
  EXPECT_EQ(line.duration_s(), line.profile().duration_s());
  EXPECT_GT(line.duration_s(), 0.0);

  const LineSample first = line.sample(0.0);
  EXPECT_EQ(first.point, start);
  EXPECT_EQ(first.velocity, Eigen::Vector3d::Zero());
  EXPECT_EQ(first.progress, 0.0);

  const LineSample last = line.sample(line.duration_s());
  EXPECT_EQ(last.point, goal);  // exactly, not start + direction * length
  EXPECT_EQ(last.velocity, Eigen::Vector3d::Zero());
  EXPECT_EQ(last.progress, 1.0);
  EXPECT_EQ(line.sample(line.duration_s() + 10.0).point, goal);
}

TEST(LineTrajectory, HandWorkedAlongX) {
  // From 0 to (3, 0, 0) with the defaults (v = 1, a = d = 0.5): duration 3 / 1 + 1 + 1 = 5 s.
  const LineTrajectory line({0.0, 0.0, 0.0}, {3.0, 0.0, 0.0}, ProfileLimits{});
  EXPECT_NEAR(line.duration_s(), 5.0, 1e-12);
  const LineSample s = line.sample(1.0);  // 0.5 a t^2 = 0.25, v = 0.5
  EXPECT_NEAR(s.point.x(), 0.25, 1e-12);
  EXPECT_EQ(s.point.y(), 0.0);
  EXPECT_EQ(s.point.z(), 0.0);
  EXPECT_NEAR(s.velocity.x(), 0.5, 1e-12);
  EXPECT_NEAR(s.progress, 0.25 / 3.0, 1e-12);
  EXPECT_NEAR(line.sample(2.5).point.x(), 1.5, 1e-12);  // the midpoint at half time
  EXPECT_NEAR(line.sample(2.5).progress, 0.5, 1e-12);
}

TEST(LineTrajectory, EverySampleIsOnTheSegmentAndMovesTowardTheGoal) {
  const Eigen::Vector3d start(0.35, -0.1, 0.2);
  const Eigen::Vector3d goal(-0.05, 0.3, -1.3);
  const ProfileLimits limits{0.5, 2.0, 1.0};
  const LineTrajectory line(start, goal, limits);
  const Eigen::Vector3d delta = goal - start;
  const double length = delta.norm();
  const Eigen::Vector3d direction = delta / length;

  double previous_progress = 0.0;
  const double dt = 1e-3;
  for (double t = 0.0; t <= line.duration_s() + 0.1; t += dt) {
    const LineSample s = line.sample(t);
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
    // pointAt agrees with the sample's progress.
    ASSERT_LT((line.pointAt(s.progress) - s.point).norm(), 1e-12) << "t = " << t;
  }
  EXPECT_EQ(previous_progress, 1.0);
}

TEST(LineTrajectory, PointAtIsUntimedInterpolation) {
  const LineTrajectory line({0.0, 1.0, 2.0}, {4.0, -1.0, 2.0}, ProfileLimits{});
  EXPECT_EQ(line.pointAt(0.0), Eigen::Vector3d(0.0, 1.0, 2.0));
  EXPECT_EQ(line.pointAt(1.0), Eigen::Vector3d(4.0, -1.0, 2.0));
  EXPECT_EQ(line.pointAt(0.5), Eigen::Vector3d(2.0, 0.0, 2.0));
  EXPECT_EQ(line.pointAt(0.25), Eigen::Vector3d(1.0, 0.5, 2.0));
}

TEST(LineTrajectory, AMovingStartGoesOnAlongTheLineAtItsSpeed) {
  ProfileLimits l;
  l.max_velocity = 1.0;
  l.acceleration = 0.5;
  l.deceleration = 0.5;
  const Eigen::Vector3d start(0.1, 0.2, 0.0);
  const Eigen::Vector3d goal(0.4, 0.6, 0.0);  // 0.5 long, along (0.6, 0.8, 0)
  const LineTrajectory braking(start, goal, l, 0.5 * std::sqrt(2.0));  // braking distance 0.5: exactly the line
  const LineSample first = braking.sample(0.0);
  EXPECT_NEAR(first.velocity.x(), 0.6 * 0.5 * std::sqrt(2.0), 1e-12);
  EXPECT_NEAR(first.velocity.y(), 0.8 * 0.5 * std::sqrt(2.0), 1e-12);
  EXPECT_NEAR(braking.duration_s(), std::sqrt(2.0), 1e-12);
  EXPECT_EQ(braking.sample(braking.duration_s()).point, goal);
  EXPECT_EQ(braking.profile().peakVelocity(), 0.5 * std::sqrt(2.0));
}

TEST(LineTrajectory, EmptyMove) {
  const Eigen::Vector3d p(0.2, 0.1, 0.5);
  const LineTrajectory line(p, p, ProfileLimits{});
  EXPECT_EQ(line.duration_s(), 0.0);
  for (const double t : {0.0, 1.0}) {
    const LineSample s = line.sample(t);
    EXPECT_EQ(s.point, p);
    EXPECT_EQ(s.velocity, Eigen::Vector3d::Zero());
    EXPECT_EQ(s.progress, 1.0);
    EXPECT_TRUE(s.point.allFinite());
  }
  const LineTrajectory empty;
  EXPECT_EQ(empty.duration_s(), 0.0);
  EXPECT_EQ(empty.sample(0.0).point, Eigen::Vector3d::Zero());
  EXPECT_TRUE(empty.sample(0.0).velocity.allFinite());
}

}  // namespace
}  // namespace arm
