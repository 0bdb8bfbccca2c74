#pragma once
// A straight line from start to goal in a 3-D space ((x, y, alpha) or joint space), timed by a
// trapezoidal profile along its length.
#include <Eigen/Core>

#include "arm_math/trapezoidal_profile.hpp"

namespace arm {

struct LineSample {
  Eigen::Vector3d point;
  Eigen::Vector3d velocity;
  double progress = 1.0;  // 0..1 of the length
};

class LineTrajectory {
 public:
  LineTrajectory() : start_(Eigen::Vector3d::Zero()), goal_(Eigen::Vector3d::Zero()) {}
  // start_speed > 0: the line starts moving toward the goal at that speed (a move braked, paused or re-timed
  // mid-way), as TrapezoidalProfile's moving start.
  LineTrajectory(const Eigen::Vector3d& start, const Eigen::Vector3d& goal, const ProfileLimits& limits,
                 double start_speed = 0.0);

  LineSample sample(double t_s) const;
  // The point at a fraction 0..1 of the length, untimed: for checking a path before it runs.
  Eigen::Vector3d pointAt(double fraction) const { return start_ + (goal_ - start_) * fraction; }

  double duration_s() const { return profile_.duration_s(); }
  const Eigen::Vector3d& start() const { return start_; }
  const Eigen::Vector3d& goal() const { return goal_; }
  const TrapezoidalProfile& profile() const { return profile_; }

 private:
  Eigen::Vector3d start_;
  Eigen::Vector3d goal_;
  Eigen::Vector3d direction_ = Eigen::Vector3d::Zero();  // unit vector, zero for an empty move
  TrapezoidalProfile profile_;
};

}  // namespace arm
