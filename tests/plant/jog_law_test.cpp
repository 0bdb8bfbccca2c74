// armctl bridge jog's law against the simulated physical arm (rigid body, a tick of actuation delay): the jogged
// joint arrives, the others stay where they were, and no torque passes its limit, the jogged joint's small one.
#include "jog_law.hpp"

#include <gtest/gtest.h>

#include "arm_math/angles.hpp"
#include "simulated_arm.hpp"

namespace arm {
namespace {

struct JogRun {
  JointVector q_end = JointVector::Zero();
  double worst_held_drift_rad = 0.0;
  JointVector peak_torque_Nm = JointVector::Zero();
  bool arrived = false;
  double lost_at_s = -1.0;  // when the law gave up, or -1
};

JogRun jog(const SystemConfig& config, const armctl::JogSettings& settings) {
  SimulatedArm arm(simulatedArmConfig(config));
  const JointVector q0 = arm.measured().position_rad;
  const armctl::JogLaw law(config, settings, q0);
  JogRun run;
  const int ticks = static_cast<int>((law.durationS() + 3.0) * 1000.0);
  for (int k = 0; k < ticks; ++k) {
    const JointState& s = arm.measured();
    const JointVector tau = law.torque(s.position_rad, s.velocity_rad_s, k * 1e-3);
    run.peak_torque_Nm = run.peak_torque_Nm.cwiseMax(tau.cwiseAbs());
    if (law.lost(s.position_rad, k * 1e-3)) {
      run.lost_at_s = k * 1e-3;
      break;
    }
    arm.command(tau, arm.tick());
    arm.step();
    for (int j = 0; j < kNumJoints; ++j) {
      if (j != settings.joint) {
        run.worst_held_drift_rad = std::max(run.worst_held_drift_rad, std::abs(arm.truth().position_rad[j] - q0[j]));
      }
    }
  }
  run.q_end = arm.truth().position_rad;
  run.arrived = law.arrived(arm.measured().position_rad, arm.measured().velocity_rad_s, degToRad(0.5));
  return run;
}

TEST(JogLaw, MovesOneJointOfThePhysicalArmWithTheOthersHeldAndItsTorqueWithinTheLimit) {
  SystemConfig config = loadConfigFile(ARM_PHYSICAL_CONFIG, {"plant.initial_position_rad = [0.3, -0.6, 0.2]"});
  armctl::JogSettings settings;
  settings.joint = 1;
  settings.delta_rad = degToRad(20.0);
  settings.speed_rad_s = degToRad(5.0);
  settings.torque_limit_Nm = 2.5;  // about what joint 2 needs against gravity: more than that, and it would sag
  const JogRun run = jog(config, settings);
  EXPECT_EQ(run.lost_at_s, -1.0);
  EXPECT_TRUE(run.arrived) << "joint 2 at " << radToDeg(run.q_end[1]) << " deg";
  EXPECT_NEAR(run.q_end[1], -0.6 + degToRad(20.0), degToRad(0.5));
  EXPECT_LT(run.worst_held_drift_rad, degToRad(1.0)) << "joints 1 and 3 held";
  EXPECT_LE(run.peak_torque_Nm[1], 2.5);
  EXPECT_LE(run.peak_torque_Nm[0], config.can.torque_limits_Nm[0]);
}

TEST(JogLaw, AJointTooWeakForGravityAtItsLimitSagsInsteadOfPushingHarderAndTheJogStops) {
  SystemConfig config = loadConfigFile(ARM_PHYSICAL_CONFIG, {"plant.initial_position_rad = [0.0, 0.0, 0.0]"});
  armctl::JogSettings settings;
  settings.joint = 0;
  settings.delta_rad = degToRad(10.0);
  settings.torque_limit_Nm = 1.0;  // the stretched arm needs 5 N m at joint 1
  const JogRun run = jog(config, settings);
  EXPECT_FALSE(run.arrived);
  EXPECT_LE(run.peak_torque_Nm[0], 1.0);
  EXPECT_LT(run.q_end[0], 0.0) << "it sags under gravity";
  ASSERT_GE(run.lost_at_s, 0.0) << "the jog gives up";
  EXPECT_LT(run.lost_at_s, 0.5) << "early: a joint that cannot follow is seen within a few degrees";
  EXPECT_GT(run.q_end[0], -armctl::JogLaw::kLostRad - degToRad(1.0)) << "stopped within a tick of the threshold";
}

}  // namespace
}  // namespace arm
