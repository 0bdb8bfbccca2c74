// SimulatedArm's commands: a late one acts from the tick now being simulated, repeats replace each other, and
// release and brake drop what is pending.
#include "simulated_arm.hpp"

#include <gtest/gtest.h>

#include "arm_math/seed_model.hpp"
#include "simulated_arm_test_support.hpp"

namespace arm {
namespace {

// ---------------------------------------------------------------------------------------------
// A late command acts from the tick now being simulated, never retroactively

TEST(SimulatedArm, ALateCommandActsFromTheCurrentTick) {
  const JointVector late(4.0, -1.0, 0.3);
  SimulatedArm arm(simulatedArmConfig(configWith(plus(kSeed, "plant.actuation_delay_us = 1000"))));
  SimulatedArm reference(simulatedArmConfig(configWith(kSeed)));  // no delay: torques given when they act
  for (int k = 0; k < 10; ++k) {
    arm.step();
    reference.step();
  }
  expectSameState(arm.truth(), reference.truth(), "before the late command");
  const JointState before = arm.truth();
  arm.command(late, 5);  // answers tick 5; with one tick of delay it should have acted from tick 6
  expectSameState(arm.truth(), before, "the command does not change the past");
  EXPECT_EQ(arm.appliedTorque(), late) << "it is in force from the tick now being simulated";
  arm.step();
  driveOneTick(reference, late);  // the whole of tick 10 under the late torque, nothing before it
  expectSameState(arm.truth(), reference.truth(), "tick 10");
  for (int k = 11; k < 20; ++k) {
    arm.step();
    reference.step();
    expectSameState(arm.truth(), reference.truth(), atTick(k) + ": the late torque stays in force");
  }
}

TEST(SimulatedArm, ALateCommandOnAFractionalDelayActsForTheWholeTick) {
  const SystemConfig config = configWith(plus(kSeed, "plant.actuation_delay_us = 500"));
  const JointVector late(4.0, -1.0, 0.3);
  SimulatedArm arm(simulatedArmConfig(config));
  const SeedModel model(config.dynamics.seed);
  for (int k = 0; k < 10; ++k) arm.step();
  JointState expected = arm.truth();
  arm.command(late, 9);  // due at 9.5 ticks, arrives in tick 10
  arm.step();
  model.step(expected, late);  // not the mean of zero and `late`
  expectSameState(arm.truth(), expected, "tick 10");
}

TEST(SimulatedArm, RepeatedCommandsForOneStateReplaceEachOther) {
  // More repeats than the queue has slots: each replaces the last, none acts early, the newest acts.
  const SystemConfig config = configWith(plus(kSeed, "plant.actuation_delay_us = 1000"));
  SimulatedArm arm(simulatedArmConfig(config));
  const SeedModel model(config.dynamics.seed);
  driveOneTick(arm, torqueAt(0));
  JointState expected = arm.truth();
  for (int r = 0; r < 100; ++r) arm.command(torqueAt(r + 1), arm.tick());
  EXPECT_EQ(arm.appliedTorque(), torqueAt(0)) << "no repeat acts before its time";
  arm.step();
  model.step(expected, torqueAt(0));
  expectSameState(arm.truth(), expected, "tick 1");
  EXPECT_EQ(arm.appliedTorque(), torqueAt(100)) << "the newest repeat is the one that acts";
}

// ---------------------------------------------------------------------------------------------
// Release and brake

TEST(SimulatedArm, ReleaseGivesZeroTorqueAndDropsPendingCommands) {
  const SystemConfig config = configWith(plus(kSeed, "plant.actuation_delay_us = 1000"));
  SimulatedArm arm(simulatedArmConfig(config));
  const SeedModel model(config.dynamics.seed);
  for (int k = 0; k < 10; ++k) driveOneTick(arm, torqueAt(k));
  ASSERT_EQ(arm.appliedTorque(), torqueAt(9));
  arm.command(torqueAt(10), arm.tick());  // pending: due at the end of this tick
  arm.release();
  EXPECT_EQ(arm.appliedTorque(), JointVector::Zero());
  JointState expected = arm.truth();
  for (int k = 10; k < 15; ++k) {
    arm.step();
    model.step(expected, JointVector::Zero());
    expectSameState(arm.truth(), expected, atTick(k));
    EXPECT_EQ(arm.appliedTorque(), JointVector::Zero()) << atTick(k) << ": the pending command was dropped";
  }
}

TEST(SimulatedArm, BrakeStopsTheArmWhereItIs) {
  for (const auto& base : {kSeed, kRigidBody}) {
    SimulatedArm arm(simulatedArmConfig(configWith(plus(base, "plant.actuation_delay_us = 1000"))));
    SCOPED_TRACE(arm.modelName());
    for (int k = 0; k < 20; ++k) driveOneTick(arm, torqueAt(k));
    ASSERT_GT(arm.truth().velocity_rad_s.norm(), 0.1) << "the arm must be moving for this test";
    const JointVector position = arm.truth().position_rad;
    arm.command(torqueAt(20), arm.tick());  // pending when the brakes close
    arm.brake();
    EXPECT_EQ(arm.tick(), 21);
    EXPECT_EQ(arm.truth().position_rad, position);
    EXPECT_EQ(arm.truth().velocity_rad_s, JointVector::Zero());
    EXPECT_EQ(arm.measured().velocity_rad_s, JointVector::Zero());
    EXPECT_EQ(arm.appliedTorque(), JointVector::Zero());
    for (int k = 0; k < 5; ++k) arm.brake();
    EXPECT_EQ(arm.truth().position_rad, position) << "held by the brakes, gravity does not move it";
    EXPECT_EQ(arm.tick(), 26);
    // Released from the brakes, nothing pending acts: the first tick is a fall from rest under zero torque.
    JointState expected = arm.truth();
    arm.model().step(expected, JointVector::Zero());
    arm.step();
    expectSameState(arm.truth(), expected, "first tick after the brakes");
  }
}

}  // namespace
}  // namespace arm
