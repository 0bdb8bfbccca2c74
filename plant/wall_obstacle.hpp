#pragma once
// A simulated obstacle: a wall, the half-plane beyond a line in the base frame's x-y, that pushes the tool point
// back with a spring and a damper, as a stiff surface does. It only pushes (no sticking): when the damper would
// pull, the force is zero. The force acts on the joints through the tool point's Jacobian, tau = J(q)' F. The
// actuators' torque in ARM_STATE does not include it: the controller must estimate it (the momentum observer).
// Pure: no I/O, no allocation.
#include <Eigen/Core>

#include "arm_math/kinematics.hpp"
#include "arm_math/types.hpp"

namespace arm {

struct WallObstacleConfig {
  bool enabled = false;
  Eigen::Vector2d point_m{0.3, 0.0};   // a point on the wall's surface
  Eigen::Vector2d normal{-1.0, 0.0};   // out of the wall, into free space (normalised on construction)
  double stiffness_N_m = 5000.0;
  double damping_N_s_m = 20.0;
};

// The wall's push on the arm at one state.
struct WallContact {
  double depth_m = 0.0;                  // how far the tool point is inside the wall; 0 out of contact
  double force_N = 0.0;                  // the push along the wall's normal, >= 0
  JointVector torque_Nm = JointVector::Zero();  // what it does to the joints
};

// The tool point's Jacobian: d(x, y)/dq, 2 x 3, for the relative joint angles of DESIGN.md.
Eigen::Matrix<double, 2, kNumJoints> toolJacobian(const ArmGeometry& geometry, const JointVector& q);

class WallObstacle {
 public:
  // Throws std::invalid_argument for a zero normal or a negative stiffness or damping.
  WallObstacle(const WallObstacleConfig& config, const ArmGeometry& geometry);

  bool enabled() const { return config_.enabled; }
  WallContact contact(const JointVector& q, const JointVector& w) const;

 private:
  WallObstacleConfig config_;
  ArmGeometry geometry_;
};

}  // namespace arm
