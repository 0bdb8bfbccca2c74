#pragma once
// What the excitation tests share: the shipped configs' limits, and a check of a trajectory against them that is
// independent of the planner's: its own sampling (a prime number of points, over every period) and the limits
// read straight from the config.
#include <cmath>

#include "../runtime/config_test_support.hpp"  // the shipped configs' paths
#include "arm_identify/excitation_planner.hpp"

namespace arm {

inline SystemConfig lectureConfig() { return loadConfigFile(ARM_DEFAULT_CONFIG); }
inline SystemConfig physicalConfig() { return loadConfigFile(ARM_PHYSICAL_CONFIG); }
inline ExcitationLimits limitsOf(const SystemConfig& config) {
  return excitationLimitsOf(motionControllerConfig(config));
}

// Every limit of `config` with the default margins, at 7919 points a period over the whole trajectory.
inline void expectInsideLimits(const FourierTrajectory& t, const SystemConfig& config,
                               const ExcitationMargins& m = {}) {
  const RigidBodyDynamics model(config.dynamics.rigid_body);
  const JointVector speed_limit =
      config.controller.joint_control.velocity_max_rad_s.cwiseMin(config.limits.velocity_max_rad_s);
  const JointVector torque_limit = config.controller.joint_control.velocity.torque_max_Nm;
  const int n = 7919 * t.periods;
  for (int k = 0; k <= n; ++k) {
    const double time = t.duration_s() * k / n;
    const FourierSample s = t.sample(time);
    const JointVector tau = model.inverseDynamics(s.position_rad, s.velocity_rad_s, s.acceleration_rad_s2);
    for (int i = 0; i < kNumJoints; ++i) {
      ASSERT_GE(s.position_rad[i], config.limits.min_rad[i] + m.position_margin_rad) << "joint " << i << " t " << time;
      ASSERT_LE(s.position_rad[i], config.limits.max_rad[i] - m.position_margin_rad) << "joint " << i << " t " << time;
      ASSERT_LE(std::abs(s.velocity_rad_s[i]), m.speed_share * speed_limit[i]) << "joint " << i << " t " << time;
      ASSERT_LE(std::abs(s.acceleration_rad_s2[i]), m.acceleration_limit_rad_s2) << "joint " << i << " t " << time;
      ASSERT_LE(std::abs(tau[i]), m.torque_share * torque_limit[i]) << "joint " << i << " t " << time;
    }
  }
}

// At rest, at q_start, at the start and at the end.
inline void expectRestAtBothEnds(const FourierTrajectory& t) {
  for (const double time : {0.0, t.duration_s()}) {
    const FourierSample s = t.sample(time);
    EXPECT_LT((s.position_rad - t.q_start).cwiseAbs().maxCoeff(), 1e-9) << "t " << time;
    EXPECT_LT(s.velocity_rad_s.cwiseAbs().maxCoeff(), 1e-9) << "t " << time;
    EXPECT_LT(s.acceleration_rad_s2.cwiseAbs().maxCoeff(), 1e-9) << "t " << time;
  }
}

}  // namespace arm
