#include "arm_math/line_trajectory.hpp"

namespace arm {

LineTrajectory::LineTrajectory(const Eigen::Vector3d& start, const Eigen::Vector3d& goal,
                               const ProfileLimits& limits, double start_speed)
    : start_(start), goal_(goal) {
  const double length = (goal - start).norm();
  if (length > 0.0) direction_ = (goal - start) / length;
  profile_ = start_speed > 0.0 ? TrapezoidalProfile(length, limits, start_speed) : TrapezoidalProfile(length, limits);
}

LineSample LineTrajectory::sample(double t_s) const {
  if (t_s >= profile_.duration_s()) return {goal_, Eigen::Vector3d::Zero(), 1.0};  // exact end point
  const ProfileSample s = profile_.sample(t_s);
  const double length = profile_.distance();
  return {start_ + direction_ * s.position, direction_ * s.velocity, length > 0.0 ? s.position / length : 1.0};
}

}  // namespace arm
