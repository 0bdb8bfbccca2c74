#include "config/sections.hpp"

namespace arm {

void readArm(TableReader arm, ArmGeometry& geometry, JointLimits& limits) {
  arm.joints("link_lengths_m", geometry.link_lengths_m, kPositive);
  arm.number("tcp_offset_m", geometry.tcp_offset_m, kNonNegative);
  arm.joints("joint_min_rad", limits.min_rad, kFinite);
  arm.joints("joint_max_rad", limits.max_rad, kFinite);
  arm.joints(arm.renamed("joint_velocity_limit_rad_s", "joint_velocity_max_rad_s"), limits.velocity_max_rad_s,
             kPositive);
  arm.rejectUnknownKeys();
}

}  // namespace arm
