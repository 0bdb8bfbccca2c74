#include "arm_identify/excitation_limits.hpp"

namespace arm {

ExcitationLimits excitationLimitsOf(const MotionControllerConfig& config) {
  ExcitationLimits limits;
  limits.joint_min_rad = config.limits.min_rad;
  limits.joint_max_rad = config.limits.max_rad;
  limits.velocity_limit_rad_s =
      config.motion.joint_control.velocity_max_rad_s.cwiseMin(config.limits.velocity_max_rad_s);
  limits.torque_limit_Nm = config.motion.joint_control.velocity.torque_max_Nm;
  limits.model = config.dynamics.rigid_body;
  return limits;
}

}  // namespace arm
