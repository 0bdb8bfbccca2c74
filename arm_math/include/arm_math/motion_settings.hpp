#pragma once
// What the motion controller is told: its control law and gains, its trajectories, and when a target counts as
// reached; and, in MotionControllerConfig, everything else it needs of the arm. Nothing of the processes around
// it (rates, timeouts, LCM), so the motion controller is pure.
#include "arm_math/computed_torque_control.hpp"
#include "arm_math/dynamics_config.hpp"
#include "arm_math/joint_control.hpp"
#include "arm_math/joint_limits.hpp"
#include "arm_math/kinematics.hpp"
#include "arm_math/trapezoidal_profile.hpp"

namespace arm {

enum class ControlLaw { Lecture, ComputedTorque };

inline const char* toString(ControlLaw law) {
  switch (law) {
    case ControlLaw::Lecture: return "lecture";
    case ControlLaw::ComputedTorque: return "computed_torque";
  }
  return "unknown";
}

struct ReachedTolerance {
  double position_m = 1e-3;      // tool x-y distance to a pose target
  double angle_rad = 2e-3;       // alpha error, and every joint's error for a joint target
  double velocity_rad_s = 0.01;  // every joint must be this still
};

struct MotionSettings {
  ControlLaw law = ControlLaw::Lecture;
  JointControlConfig joint_control;      // the lecture's cascade (law "lecture")
  ComputedTorqueConfig computed_torque;  // law "computed_torque"; its limits are those of joint_control
  ProfileLimits pose_trajectory{1.0, 0.5, 0.5};   // along the (x, y, alpha) line
  ProfileLimits joint_trajectory{1.0, 0.5, 0.5};  // along a joint-space line
  ElbowChoice default_elbow = ElbowChoice::Up;
  ReachedTolerance reached;
  int path_check_samples = 200;  // points along a pose line checked against reach and limits
};

struct MotionControllerConfig {
  double period_s = 1e-3;  // the nominal tick
  ArmGeometry geometry;
  JointLimits limits;
  DynamicsConfig dynamics;  // the controller's model of the arm (law "computed_torque")
  MotionSettings motion;
};

}  // namespace arm
