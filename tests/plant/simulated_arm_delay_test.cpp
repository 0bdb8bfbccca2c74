// SimulatedArm's actuation delay: whole ticks shift the commands, a fraction of a tick averages them, the torque
// in force at the end of the tick, and the longest delay its queue holds.
#include "simulated_arm.hpp"

#include <gtest/gtest.h>

#include <string>
#include <vector>

#include "arm_math/rigid_body_model.hpp"
#include "arm_math/seed_model.hpp"
#include "simulated_arm_test_support.hpp"

namespace arm {
namespace {

#ifndef ARM_PHYSICAL_CONFIG
#error "ARM_PHYSICAL_CONFIG must be the path of config/physical-arm.toml"
#endif

// ---------------------------------------------------------------------------------------------
// A delay of whole ticks shifts the commands

// The delayed arm driven by c0, c1, ... is the undelayed arm driven by `ticks` zeros, then c0, c1, ...
void expectShiftedByWholeTicks(const std::vector<std::string>& base, int ticks, int total_ticks) {
  const SystemConfig delayed_config =
      configWith(plus(base, "plant.actuation_delay_us = " + std::to_string(ticks * 1000)));
  SimulatedArm delayed(simulatedArmConfig(delayed_config));
  SimulatedArm undelayed(simulatedArmConfig(configWith(base)));
  for (int k = 0; k < total_ticks; ++k) {
    driveOneTick(delayed, torqueAt(k));
    const JointVector shifted = k >= ticks ? torqueAt(k - ticks) : JointVector::Zero();
    driveOneTick(undelayed, shifted);
    expectSameState(delayed.truth(), undelayed.truth(), atTick(k));
    if (::testing::Test::HasFailure()) return;  // one tick that differs says it all
  }
}

TEST(SimulatedArm, OneTickOfDelayShiftsTheSeedArmsCommandsByOne) { expectShiftedByWholeTicks(kSeed, 1, 100); }
TEST(SimulatedArm, OneTickOfDelayShiftsTheRigidBodysCommandsByOne) { expectShiftedByWholeTicks(kRigidBody, 1, 100); }
TEST(SimulatedArm, TwoTicksOfDelayShiftTheCommandsByTwo) { expectShiftedByWholeTicks(kSeed, 2, 100); }
TEST(SimulatedArm, TheConfigsLongestDelayShiftsByFiftyTicks) { expectShiftedByWholeTicks(kSeed, 50, 200); }

TEST(SimulatedArm, OneTickOfDelayStartsWithNoTorque) {
  SimulatedArm arm(simulatedArmConfig(configWith(plus(kSeed, "plant.actuation_delay_us = 1000"))));
  arm.command(JointVector::Constant(3.0), 0);
  EXPECT_EQ(arm.appliedTorque(), JointVector::Zero()) << "the command acts one tick after the state it answers";
}

// ---------------------------------------------------------------------------------------------
// A delay of a fraction of a tick: the torques are averaged over the tick (or each substep)

TEST(SimulatedArm, HalfATickOfDelayOnTheSeedModelIsTheMeanOfOldAndNewTorque) {
  const SystemConfig config = configWith(plus(kSeed, "plant.actuation_delay_us = 500"));
  SimulatedArm arm(simulatedArmConfig(config));
  const SeedModel model(config.dynamics.seed);
  JointVector old_torque = JointVector::Zero();
  for (int k = 0; k < 100; ++k) {
    JointState expected = arm.truth();
    model.step(expected, 0.5 * (old_torque + torqueAt(k)));  // the seed model is linear in the torque
    driveOneTick(arm, torqueAt(k));
    expectNearState(arm.truth(), expected, 1e-15, atTick(k));
    old_torque = torqueAt(k);
  }
}

TEST(SimulatedArm, AQuarterTickOfDelayWeighsTheOldTorqueAQuarter) {
  const SystemConfig config = configWith(plus(kSeed, "plant.actuation_delay_us = 250"));
  SimulatedArm arm(simulatedArmConfig(config));
  const SeedModel model(config.dynamics.seed);
  JointVector old_torque = JointVector::Zero();
  for (int k = 0; k < 50; ++k) {
    JointState expected = arm.truth();
    model.step(expected, 0.25 * old_torque + 0.75 * torqueAt(k));
    driveOneTick(arm, torqueAt(k));
    expectNearState(arm.truth(), expected, 1e-15, atTick(k));
    old_torque = torqueAt(k);
  }
}

TEST(SimulatedArm, OneAndAHalfTicksOfDelayAverageTheTwoPreviousCommands) {
  const SystemConfig config = configWith(plus(kSeed, "plant.actuation_delay_us = 1500"));
  SimulatedArm arm(simulatedArmConfig(config));
  const SeedModel model(config.dynamics.seed);
  auto command = [](int k) { return k >= 0 ? torqueAt(k) : JointVector::Zero(); };
  for (int k = 0; k < 50; ++k) {
    JointState expected = arm.truth();
    model.step(expected, 0.5 * (command(k - 2) + command(k - 1)));
    driveOneTick(arm, torqueAt(k));
    expectNearState(arm.truth(), expected, 1e-15, atTick(k));
  }
}

TEST(SimulatedArm, HalfATickOfDelayOnTheRigidBodyIsTwoSubstepsOldAndTwoNew) {
  const SystemConfig config = configWith(plus(kRigidBody, "plant.actuation_delay_us = 500"));
  SimulatedArm arm(simulatedArmConfig(config));
  const RigidBodyModel model(config.dynamics.rigid_body, config.dynamics.period_s, 4);
  JointVector old_torque = JointVector::Zero();
  for (int k = 0; k < 100; ++k) {
    JointState expected = arm.truth();
    model.substep(expected, old_torque);
    model.substep(expected, old_torque);
    model.substep(expected, torqueAt(k));
    model.substep(expected, torqueAt(k));
    driveOneTick(arm, torqueAt(k));
    expectSameState(arm.truth(), expected, atTick(k));  // each substep sees one torque: no arithmetic on it
    old_torque = torqueAt(k);
  }
}

TEST(SimulatedArm, ADelayInsideASubstepAveragesThatSubstepOnly) {
  // 300 us with 4 substeps of 250 us: the first substep has the old torque, the second 50 us of the old and
  // 200 us of the new, the last two the new.
  const SystemConfig config = configWith(plus(kRigidBody, "plant.actuation_delay_us = 300"));
  SimulatedArm arm(simulatedArmConfig(config));
  const RigidBodyModel model(config.dynamics.rigid_body, config.dynamics.period_s, 4);
  JointVector old_torque = JointVector::Zero();
  for (int k = 0; k < 50; ++k) {
    JointState expected = arm.truth();
    model.substep(expected, old_torque);
    model.substep(expected, 0.2 * old_torque + 0.8 * torqueAt(k));
    model.substep(expected, torqueAt(k));
    model.substep(expected, torqueAt(k));
    driveOneTick(arm, torqueAt(k));
    expectNearState(arm.truth(), expected, 1e-13, atTick(k));
    old_torque = torqueAt(k);
  }
}

// ---------------------------------------------------------------------------------------------
// appliedTorque: the torque in force at the end of the tick

TEST(SimulatedArm, AppliedTorqueIsTheOneInForceAtTheEndOfTheTick) {
  const JointVector a(1.0, 2.0, 0.1), b(-1.0, 3.0, 0.2);
  {
    SCOPED_TRACE("no delay: a command is in force at once");
    SimulatedArm arm(simulatedArmConfig(configWith(kSeed)));
    arm.command(a, arm.tick());
    EXPECT_EQ(arm.appliedTorque(), a);
    arm.step();
    EXPECT_EQ(arm.appliedTorque(), a);
  }
  {
    SCOPED_TRACE("half a tick: the new command from the middle of the tick on");
    SimulatedArm arm(simulatedArmConfig(configWith(plus(kSeed, "plant.actuation_delay_us = 500"))));
    driveOneTick(arm, a);
    EXPECT_EQ(arm.appliedTorque(), a);
    arm.command(b, arm.tick());
    EXPECT_EQ(arm.appliedTorque(), a) << "b is not in force before the middle of the tick";
    arm.step();
    EXPECT_EQ(arm.appliedTorque(), b);
  }
  {
    SCOPED_TRACE("a tick and a half: the command answering the previous state");
    SimulatedArm arm(simulatedArmConfig(configWith(plus(kSeed, "plant.actuation_delay_us = 1500"))));
    driveOneTick(arm, a);
    EXPECT_EQ(arm.appliedTorque(), JointVector::Zero());
    driveOneTick(arm, b);
    EXPECT_EQ(arm.appliedTorque(), a);
    driveOneTick(arm, JointVector::Zero());
    EXPECT_EQ(arm.appliedTorque(), b);
  }
  {
    SCOPED_TRACE("one tick: a command takes effect exactly at the end of the tick it answers");
    SimulatedArm arm(simulatedArmConfig(configWith(plus(kSeed, "plant.actuation_delay_us = 1000"))));
    driveOneTick(arm, a);
    EXPECT_EQ(arm.appliedTorque(), a);
    arm.command(b, arm.tick());
    EXPECT_EQ(arm.appliedTorque(), a);
    arm.step();
    EXPECT_EQ(arm.appliedTorque(), b);
  }
}

// ---------------------------------------------------------------------------------------------
// The delay must fit the arm's queue

TEST(SimulatedArm, RefusesADelayBeyondItsQueue) {
  // The config caps the delay at 50 ticks; the arm's own check (62 ticks at 1 kHz) guards a config built by hand.
  SystemConfig config = configWith(kSeed);
  config.plant.deviations.actuation_delay_us = 63000.0;
  try {
    SimulatedArm arm(simulatedArmConfig(config));
    ADD_FAILURE() << "63 ticks of delay accepted";
  } catch (const ConfigError& e) {
    EXPECT_NE(std::string(e.what()).find("'plant.actuation_delay_us'"), std::string::npos) << e.what();
    EXPECT_NE(std::string(e.what()).find("63000"), std::string::npos) << e.what();
  }
  config.plant.deviations.actuation_delay_us = 62500.0;
  EXPECT_THROW(SimulatedArm{simulatedArmConfig(config)}, ConfigError);
  config.plant.deviations.actuation_delay_us = 62000.0;
  EXPECT_NO_THROW(SimulatedArm{simulatedArmConfig(config)});
  // At 500 Hz a tick is 2 ms: the same queue holds 124 ms.
  config.loop.rate_hz = 500.0;
  config.plant.deviations.actuation_delay_us = 124000.0;
  EXPECT_NO_THROW(SimulatedArm{simulatedArmConfig(config)});
  config.plant.deviations.actuation_delay_us = 126000.0;
  EXPECT_THROW(SimulatedArm{simulatedArmConfig(config)}, ConfigError);
}

TEST(SimulatedArm, TheLongestDelayItAcceptsStillShiftsExactly) {
  // 62 ticks: the queue holds 62 pending commands and wraps around its 64 slots several times in 300 ticks.
  SystemConfig config = configWith(kSeed);
  config.plant.deviations.actuation_delay_us = 62000.0;
  SimulatedArm delayed(simulatedArmConfig(config));
  SimulatedArm undelayed(simulatedArmConfig(configWith(kSeed)));
  for (int k = 0; k < 300; ++k) {
    driveOneTick(delayed, torqueAt(k));
    driveOneTick(undelayed, k >= 62 ? torqueAt(k - 62) : JointVector::Zero());
    expectSameState(delayed.truth(), undelayed.truth(), atTick(k));
    if (HasFailure()) return;
  }
}

TEST(SimulatedArm, ThePhysicalArmFileBuildsADelayedRigidBody) {
  const SystemConfig config = loadConfigFile(ARM_PHYSICAL_CONFIG);
  SimulatedArm arm(simulatedArmConfig(config));
  EXPECT_STREQ(arm.modelName(), "rigid_body");
  // Its one tick of delay: the first command acts from the end of tick 0.
  arm.command(JointVector(1.0, 0.5, 0.1), 0);
  EXPECT_EQ(arm.appliedTorque(), JointVector::Zero());
  arm.step();
  EXPECT_EQ(arm.appliedTorque(), JointVector(1.0, 0.5, 0.1));
  // Stretched along +x with too little torque to hold it, the arm falls: gravity is along -y.
  for (int k = 0; k < 10; ++k) arm.step();
  EXPECT_LT(arm.truth().velocity_rad_s[0], 0.0);
}

}  // namespace
}  // namespace arm
