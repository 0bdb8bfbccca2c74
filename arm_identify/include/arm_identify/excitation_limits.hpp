#pragma once
// What bounds an excitation: the arm's limits as the config gives them, the margins kept inside them, and the
// model the user starts from (its inverse dynamics gives the torque a trajectory needs).
#include "arm_math/motion_settings.hpp"
#include "arm_math/rigid_body_model.hpp"

namespace arm {

struct ExcitationLimits {
  JointVector joint_min_rad = JointVector::Constant(-3.14159265358979323846);  // arm.joint_min_rad
  JointVector joint_max_rad = JointVector::Constant(3.14159265358979323846);   // arm.joint_max_rad
  // The least of controller.velocity_limit_rad_s (w_max, the position loop's) and arm.joint_velocity_limit_rad_s.
  JointVector velocity_limit_rad_s = JointVector::Constant(2.0);
  JointVector torque_limit_Nm = JointVector::Constant(20.0);  // controller.torque_limit_Nm
  RigidBodyParams model;
};

// How far inside the limits an excitation keeps. The defaults leave room for an arm unlike its model.
struct ExcitationMargins {
  double position_margin_rad = 0.1;  // inside each joint's range, at both ends
  double speed_share = 0.8;          // of the velocity limit: the tracking error adds speed on top
  // No config key limits the acceleration (controller.joint_trajectory shapes point-to-point moves, at 0.5
  // rad/s^2, which would leave the inertial parameters unseen): this bound, as in the notes' 3R check.
  double acceleration_limit_rad_s2 = 8.0;
  // Of the torque limit, for the model's torque. The torque is linear in the inertial parameters, so an arm up to
  // twice as heavy as its model needs at most 90 %, and the feedback keeps the last 10 %.
  double torque_share = 0.45;
};

// The limits of the controller's config. The model is [dynamics.rigid_body] even when [dynamics] model is "seed":
// identification finds the rigid body, and the config's rigid body is the lecture's arm unless set otherwise.
ExcitationLimits excitationLimitsOf(const MotionControllerConfig& config);

}  // namespace arm
