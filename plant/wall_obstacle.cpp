#include "wall_obstacle.hpp"

#include <algorithm>
#include <cmath>
#include <stdexcept>

namespace arm {

Eigen::Matrix<double, 2, kNumJoints> toolJacobian(const ArmGeometry& geometry, const JointVector& q) {
  const double l1 = geometry.link_lengths_m[0];
  const double l2 = geometry.link_lengths_m[1];
  const double d = geometry.tcp_offset_m;
  const double q12 = q[0] + q[1];
  const double q123 = q12 + q[2];
  Eigen::Matrix<double, 2, kNumJoints> j;
  // Each column: the tool point's motion when one joint turns and carries what lies beyond it.
  j(0, 2) = -d * std::sin(q123);
  j(1, 2) = d * std::cos(q123);
  j(0, 1) = j(0, 2) - l2 * std::sin(q12);
  j(1, 1) = j(1, 2) + l2 * std::cos(q12);
  j(0, 0) = j(0, 1) - l1 * std::sin(q[0]);
  j(1, 0) = j(1, 1) + l1 * std::cos(q[0]);
  return j;
}

WallObstacle::WallObstacle(const WallObstacleConfig& config, const ArmGeometry& geometry)
    : config_(config), geometry_(geometry) {
  const double length = config.normal.norm();
  if (!(length > 0.0) || !std::isfinite(length)) throw std::invalid_argument("wall obstacle: the normal is zero");
  if (!(config.stiffness_N_m >= 0.0) || !(config.damping_N_s_m >= 0.0)) {
    throw std::invalid_argument("wall obstacle: stiffness and damping must be >= 0");
  }
  config_.normal /= length;
}

WallContact WallObstacle::contact(const JointVector& q, const JointVector& w) const {
  WallContact c;
  if (!config_.enabled) return c;
  const Pose2d pose = forwardKinematics(geometry_, q);
  const Eigen::Vector2d tool{pose.x, pose.y};
  const double depth = -config_.normal.dot(tool - config_.point_m);
  if (depth <= 0.0) return c;
  const Eigen::Matrix<double, 2, kNumJoints> jacobian = toolJacobian(geometry_, q);
  const double approach_m_s = -config_.normal.dot(jacobian * w);  // > 0 while going deeper
  c.depth_m = depth;
  c.force_N = std::max(0.0, config_.stiffness_N_m * depth + config_.damping_N_s_m * approach_m_s);
  c.torque_Nm = jacobian.transpose() * (config_.normal * c.force_N);
  return c;
}

}  // namespace arm
