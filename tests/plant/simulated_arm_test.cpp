// SimulatedArm (plant/simulated_arm.hpp): the [dynamics] model, and the [plant] deviations that make the
// simulated arm differ from it: payload, actuation delay (a fraction of a tick too), encoder resolution and
// seeded measurement noise. Without deviations the arm is its model bit for bit; each deviation is checked
// against the model driven by hand.
#include "simulated_arm.hpp"

#include <gtest/gtest.h>

#include <cmath>
#include <string>
#include <vector>

#include "arm_math/dynamics_config.hpp"
#include "arm_math/rigid_body_model.hpp"
#include "arm_math/seed_model.hpp"
#include "arm_runtime/config.hpp"

namespace arm {
namespace {

#ifndef ARM_PHYSICAL_CONFIG
#error "ARM_PHYSICAL_CONFIG must be the path of config/physical-arm.toml"
#endif

constexpr double kTwoPi = 6.283185307179586;

SystemConfig configWith(const std::vector<std::string>& overrides) { return parseConfig("", "test", overrides); }

const std::vector<std::string> kSeed = {"plant.initial_position_rad = [0.3, -0.5, 0.8]"};
const std::vector<std::string> kRigidBody = {"dynamics.model = \"rigid_body\"",
                                             "plant.initial_position_rad = [0.3, -0.5, 0.8]"};

std::vector<std::string> plus(std::vector<std::string> lines, const std::string& line) {
  lines.push_back(line);
  return lines;
}

// A torque that changes every tick, of the size that roughly holds the lecture's arm against gravity.
JointVector torqueAt(int k) {
  return {5.0 + 2.0 * std::sin(0.05 * k), 2.0 + std::cos(0.07 * k), 0.1 + 0.05 * std::sin(0.11 * k)};
}

// The command of an arm in lockstep: the torque answering the state of the tick about to be simulated.
void driveOneTick(SimulatedArm& arm, const JointVector& torque_Nm) {
  arm.command(torque_Nm, arm.tick());
  arm.step();
}

void expectSameState(const JointState& actual, const JointState& expected, const std::string& where) {
  for (int i = 0; i < kNumJoints; ++i) {
    EXPECT_EQ(actual.position_rad[i], expected.position_rad[i]) << where << ", joint " << i + 1;
    EXPECT_EQ(actual.velocity_rad_s[i], expected.velocity_rad_s[i]) << where << ", joint " << i + 1;
  }
}

void expectNearState(const JointState& actual, const JointState& expected, double tolerance, const std::string& where) {
  for (int i = 0; i < kNumJoints; ++i) {
    EXPECT_NEAR(actual.position_rad[i], expected.position_rad[i], tolerance) << where << ", joint " << i + 1;
    EXPECT_NEAR(actual.velocity_rad_s[i], expected.velocity_rad_s[i], tolerance) << where << ", joint " << i + 1;
  }
}

std::string atTick(int k) { return "tick " + std::to_string(k); }

// ---------------------------------------------------------------------------------------------
// (a) No deviations: the arm is its model, bit for bit

TEST(SimulatedArm, WithoutDeviationsTheSeedArmIsTheSeedModel) {
  const SystemConfig config = configWith(kSeed);
  SimulatedArm arm(config);
  EXPECT_STREQ(arm.modelName(), "seed");
  const SeedModel model(config.dynamics.seed);
  JointState expected;
  expected.position_rad = JointVector(0.3, -0.5, 0.8);
  expectSameState(arm.truth(), expected, "start");
  expectSameState(arm.measured(), expected, "start, measured");
  EXPECT_EQ(arm.tick(), 0);
  for (int k = 0; k < 100; ++k) {
    driveOneTick(arm, torqueAt(k));
    model.step(expected, torqueAt(k));
    expectSameState(arm.truth(), expected, atTick(k));
    expectSameState(arm.measured(), expected, atTick(k) + ", measured");  // exact encoders, no noise
    EXPECT_EQ(arm.appliedTorque(), torqueAt(k)) << atTick(k);
    EXPECT_EQ(arm.tick(), k + 1);
  }
  // The arm did move: the comparison is not of two arms at rest.
  EXPECT_GT((arm.truth().position_rad - JointVector(0.3, -0.5, 0.8)).norm(), 0.01);
}

TEST(SimulatedArm, WithoutDeviationsTheRigidBodyArmIsTheRigidBodyModel) {
  const SystemConfig config = configWith(kRigidBody);
  SimulatedArm arm(config);
  EXPECT_STREQ(arm.modelName(), "rigid_body");
  EXPECT_EQ(arm.model().substeps(), 4);
  const RigidBodyModel model(config.dynamics.rigid_body, config.dynamics.period_s, config.dynamics.substeps);
  JointState expected;
  expected.position_rad = JointVector(0.3, -0.5, 0.8);
  for (int k = 0; k < 100; ++k) {
    driveOneTick(arm, torqueAt(k));
    model.step(expected, torqueAt(k));
    expectSameState(arm.truth(), expected, atTick(k));
    expectSameState(arm.measured(), expected, atTick(k) + ", measured");
  }
  EXPECT_GT((arm.truth().position_rad - JointVector(0.3, -0.5, 0.8)).norm(), 0.01);
}

// ---------------------------------------------------------------------------------------------
// (b) A delay of whole ticks shifts the commands

// The delayed arm driven by c0, c1, ... is the undelayed arm driven by `ticks` zeros, then c0, c1, ...
void expectShiftedByWholeTicks(const std::vector<std::string>& base, int ticks, int total_ticks) {
  const SystemConfig delayed_config =
      configWith(plus(base, "plant.actuation_delay_us = " + std::to_string(ticks * 1000)));
  SimulatedArm delayed(delayed_config);
  SimulatedArm undelayed(configWith(base));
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
  SimulatedArm arm(configWith(plus(kSeed, "plant.actuation_delay_us = 1000")));
  arm.command(JointVector::Constant(3.0), 0);
  EXPECT_EQ(arm.appliedTorque(), JointVector::Zero()) << "the command acts one tick after the state it answers";
}

// ---------------------------------------------------------------------------------------------
// (c) A delay of a fraction of a tick: the torques are averaged over the tick (or each substep)

TEST(SimulatedArm, HalfATickOfDelayOnTheSeedModelIsTheMeanOfOldAndNewTorque) {
  const SystemConfig config = configWith(plus(kSeed, "plant.actuation_delay_us = 500"));
  SimulatedArm arm(config);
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
  SimulatedArm arm(config);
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
  SimulatedArm arm(config);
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
  SimulatedArm arm(config);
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
  SimulatedArm arm(config);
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
// (d) appliedTorque: the torque in force at the end of the tick

TEST(SimulatedArm, AppliedTorqueIsTheOneInForceAtTheEndOfTheTick) {
  const JointVector a(1.0, 2.0, 0.1), b(-1.0, 3.0, 0.2);
  {
    SCOPED_TRACE("no delay: a command is in force at once");
    SimulatedArm arm(configWith(kSeed));
    arm.command(a, arm.tick());
    EXPECT_EQ(arm.appliedTorque(), a);
    arm.step();
    EXPECT_EQ(arm.appliedTorque(), a);
  }
  {
    SCOPED_TRACE("half a tick: the new command from the middle of the tick on");
    SimulatedArm arm(configWith(plus(kSeed, "plant.actuation_delay_us = 500")));
    driveOneTick(arm, a);
    EXPECT_EQ(arm.appliedTorque(), a);
    arm.command(b, arm.tick());
    EXPECT_EQ(arm.appliedTorque(), a) << "b is not in force before the middle of the tick";
    arm.step();
    EXPECT_EQ(arm.appliedTorque(), b);
  }
  {
    SCOPED_TRACE("a tick and a half: the command answering the previous state");
    SimulatedArm arm(configWith(plus(kSeed, "plant.actuation_delay_us = 1500")));
    driveOneTick(arm, a);
    EXPECT_EQ(arm.appliedTorque(), JointVector::Zero());
    driveOneTick(arm, b);
    EXPECT_EQ(arm.appliedTorque(), a);
    driveOneTick(arm, JointVector::Zero());
    EXPECT_EQ(arm.appliedTorque(), b);
  }
  {
    SCOPED_TRACE("one tick: a command takes effect exactly at the end of the tick it answers");
    SimulatedArm arm(configWith(plus(kSeed, "plant.actuation_delay_us = 1000")));
    driveOneTick(arm, a);
    EXPECT_EQ(arm.appliedTorque(), a);
    arm.command(b, arm.tick());
    EXPECT_EQ(arm.appliedTorque(), a);
    arm.step();
    EXPECT_EQ(arm.appliedTorque(), b);
  }
}

// ---------------------------------------------------------------------------------------------
// (e) A late command acts from the tick now being simulated, never retroactively

TEST(SimulatedArm, ALateCommandActsFromTheCurrentTick) {
  const JointVector late(4.0, -1.0, 0.3);
  SimulatedArm arm(configWith(plus(kSeed, "plant.actuation_delay_us = 1000")));
  SimulatedArm reference(configWith(kSeed));  // no delay: torques given when they act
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
  SimulatedArm arm(config);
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
  SimulatedArm arm(config);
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
// (f) release and brake

TEST(SimulatedArm, ReleaseGivesZeroTorqueAndDropsPendingCommands) {
  const SystemConfig config = configWith(plus(kSeed, "plant.actuation_delay_us = 1000"));
  SimulatedArm arm(config);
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
    SimulatedArm arm(configWith(plus(base, "plant.actuation_delay_us = 1000")));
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

// ---------------------------------------------------------------------------------------------
// (g) Encoder resolution

TEST(SimulatedArm, EncoderCountsQuantiseThePositionsOnly) {
  const double count_rad = kTwoPi / 4096.0;
  SimulatedArm arm(configWith(plus(kSeed, "plant.encoder_counts_per_turn = 4096")));
  SimulatedArm exact(configWith(kSeed));
  int quantised = 0;
  for (int k = 0; k < 200; ++k) {
    driveOneTick(arm, torqueAt(k));
    driveOneTick(exact, torqueAt(k));
    expectSameState(arm.truth(), exact.truth(), atTick(k) + ": the encoders do not change the arm");
    for (int i = 0; i < kNumJoints; ++i) {
      const double measured = arm.measured().position_rad[i];
      const double truth = arm.truth().position_rad[i];
      const double counts = measured / count_rad;
      EXPECT_NEAR(counts, std::round(counts), 1e-9) << atTick(k) << ", joint " << i + 1 << ": " << measured;
      EXPECT_LE(std::abs(measured - truth), 0.5 * count_rad + 1e-15) << atTick(k) << ", joint " << i + 1;
      if (measured != truth) ++quantised;
      EXPECT_EQ(arm.measured().velocity_rad_s[i], arm.truth().velocity_rad_s[i]) << atTick(k);
    }
  }
  EXPECT_GT(quantised, 500) << "nearly every sample falls between two counts";
}

TEST(SimulatedArm, EncoderCountsHandNumbers) {
  // 4096 counts: one count is 1.5339807878856412e-3 rad. 0.3 rad is 195.57 counts, so it reads 196 counts;
  // -0.5 rad is -325.95 counts: -326; 0.8 rad is 521.52 counts: 522.
  SimulatedArm arm(configWith(plus(kSeed, "plant.encoder_counts_per_turn = 4096")));
  const double count_rad = kTwoPi / 4096.0;
  EXPECT_DOUBLE_EQ(arm.measured().position_rad[0], 196 * count_rad);
  EXPECT_DOUBLE_EQ(arm.measured().position_rad[1], -326 * count_rad);
  EXPECT_DOUBLE_EQ(arm.measured().position_rad[2], 522 * count_rad);
}

// ---------------------------------------------------------------------------------------------
// (h) Measurement noise

struct NoiseRun {
  std::vector<JointState> measured;
  std::vector<JointState> truth;
};

NoiseRun runNoisy(int seed, int ticks, double position_sigma, double velocity_sigma) {
  SimulatedArm arm(configWith({"plant.position_noise_rad = " + std::to_string(position_sigma),
                               "plant.velocity_noise_rad_s = " + std::to_string(velocity_sigma),
                               "plant.noise_seed = " + std::to_string(seed)}));
  NoiseRun run;
  run.measured.reserve(static_cast<size_t>(ticks));
  run.truth.reserve(static_cast<size_t>(ticks));
  for (int k = 0; k < ticks; ++k) {
    driveOneTick(arm, torqueAt(k));
    run.measured.push_back(arm.measured());
    run.truth.push_back(arm.truth());
  }
  return run;
}

TEST(SimulatedArm, NoiseIsTheSameForTheSameSeedAndDiffersForAnother) {
  const NoiseRun a = runNoisy(7, 1000, 1e-3, 2e-2);
  const NoiseRun b = runNoisy(7, 1000, 1e-3, 2e-2);
  const NoiseRun c = runNoisy(8, 1000, 1e-3, 2e-2);
  int same_as_other_seed = 0;
  for (size_t k = 0; k < a.measured.size(); ++k) {
    expectSameState(a.measured[k], b.measured[k], atTick(static_cast<int>(k)));
    expectSameState(a.truth[k], c.truth[k], atTick(static_cast<int>(k)) + ": the truth does not depend on the seed");
    for (int i = 0; i < kNumJoints; ++i) {
      if (a.measured[k].position_rad[i] == c.measured[k].position_rad[i]) ++same_as_other_seed;
      if (a.measured[k].velocity_rad_s[i] == c.measured[k].velocity_rad_s[i]) ++same_as_other_seed;
    }
    if (::testing::Test::HasFailure()) return;
  }
  EXPECT_EQ(same_as_other_seed, 0);
}

TEST(SimulatedArm, NoiseHasTheConfiguredSigmaAndLeavesTheTruthAlone) {
  constexpr int kTicks = 10000;
  const double position_sigma = 1e-3, velocity_sigma = 2e-2;
  const NoiseRun noisy = runNoisy(3, kTicks, position_sigma, velocity_sigma);
  const NoiseRun clean = runNoisy(3, kTicks, 0.0, 0.0);
  for (int i = 0; i < kNumJoints; ++i) {
    double sum_q = 0.0, sum_qq = 0.0, sum_w = 0.0, sum_ww = 0.0;
    for (int k = 0; k < kTicks; ++k) {
      const auto n = static_cast<size_t>(k);
      ASSERT_EQ(noisy.truth[n].position_rad[i], clean.truth[n].position_rad[i]) << atTick(k);
      ASSERT_EQ(noisy.truth[n].velocity_rad_s[i], clean.truth[n].velocity_rad_s[i]) << atTick(k);
      const double eq = noisy.measured[n].position_rad[i] - noisy.truth[n].position_rad[i];
      const double ew = noisy.measured[n].velocity_rad_s[i] - noisy.truth[n].velocity_rad_s[i];
      sum_q += eq;
      sum_qq += eq * eq;
      sum_w += ew;
      sum_ww += ew * ew;
    }
    const double mean_q = sum_q / kTicks, mean_w = sum_w / kTicks;
    const double std_q = std::sqrt((sum_qq - kTicks * mean_q * mean_q) / (kTicks - 1));
    const double std_w = std::sqrt((sum_ww - kTicks * mean_w * mean_w) / (kTicks - 1));
    EXPECT_NEAR(std_q, position_sigma, 0.05 * position_sigma) << "joint " << i + 1;
    EXPECT_NEAR(std_w, velocity_sigma, 0.05 * velocity_sigma) << "joint " << i + 1;
    // Unbiased: the mean of 10000 samples is within 4 standard errors (4 sigma / 100) of zero.
    EXPECT_NEAR(mean_q, 0.0, 0.04 * position_sigma) << "joint " << i + 1;
    EXPECT_NEAR(mean_w, 0.0, 0.04 * velocity_sigma) << "joint " << i + 1;
  }
}

TEST(SimulatedArm, PositionNoiseAloneLeavesTheVelocityExact) {
  const NoiseRun run = runNoisy(5, 100, 1e-3, 0.0);
  for (size_t k = 0; k < run.measured.size(); ++k) {
    EXPECT_EQ(run.measured[k].velocity_rad_s, run.truth[k].velocity_rad_s);
    EXPECT_NE(run.measured[k].position_rad, run.truth[k].position_rad);
  }
}

// ---------------------------------------------------------------------------------------------
// (i) Payload: an extra mass the [dynamics] model does not know

TEST(SimulatedArm, PayloadIsTheModelOfTheArmWithThePayload) {
  for (const auto& base : {kSeed, kRigidBody}) {
    const SystemConfig config = configWith(plus(base, "plant.payload_kg = 0.1"));
    SimulatedArm arm(config);
    SCOPED_TRACE(arm.modelName());
    const auto with_payload = makeDynamicsModel(config.dynamics.withPayload(0.1));
    const auto without = makeDynamicsModel(config.dynamics);  // the controller's model: no payload
    JointState expected, unloaded;
    expected.position_rad = unloaded.position_rad = config.plant.initial_position_rad;
    for (int k = 0; k < 100; ++k) {
      driveOneTick(arm, torqueAt(k));
      with_payload->step(expected, torqueAt(k));
      without->step(unloaded, torqueAt(k));
      expectSameState(arm.truth(), expected, atTick(k));
    }
    EXPECT_GT((arm.truth().position_rad - unloaded.position_rad).norm(), 1e-4) << "the payload has an effect";
  }
}

TEST(SimulatedArm, PayloadHandNumbers) {
  const JointVector q(0.3, -0.5, 0.8);
  {
    // Seed: Mend 0.5 + 0.1 = 0.6 lumps into every joint, M = (1.6, 1.1, 0.6), and M L = (0.32, 0.22, 0.012).
    SimulatedArm arm(configWith(plus(kSeed, "plant.payload_kg = 0.1")));
    const JointMatrix m = arm.model().massMatrix(q);
    EXPECT_NEAR(m(0, 0), 0.32, 1e-15);
    EXPECT_NEAR(m(1, 1), 0.22, 1e-15);
    EXPECT_NEAR(m(2, 2), 0.012, 1e-15);
  }
  {
    // Rigid body: the point mass at the end of link 3 becomes 0.6 kg, so joint 3 moves 0.6 * 0.02^2.
    SimulatedArm arm(configWith(plus(kRigidBody, "plant.payload_kg = 0.1")));
    EXPECT_NEAR(arm.model().massMatrix(q)(2, 2), 0.6 * 0.02 * 0.02, 1e-18);
    SimulatedArm unloaded(configWith(kRigidBody));
    EXPECT_NEAR(unloaded.model().massMatrix(q)(2, 2), 0.5 * 0.02 * 0.02, 1e-18);
  }
}

// ---------------------------------------------------------------------------------------------
// (j) The delay must fit the arm's queue

TEST(SimulatedArm, RefusesADelayBeyondItsQueue) {
  // The config caps the delay at 50 ticks; the arm's own check (62 ticks at 1 kHz) guards a config built by hand.
  SystemConfig config = configWith(kSeed);
  config.plant.deviations.actuation_delay_us = 63000.0;
  try {
    SimulatedArm arm(config);
    ADD_FAILURE() << "63 ticks of delay accepted";
  } catch (const ConfigError& e) {
    EXPECT_NE(std::string(e.what()).find("'plant.actuation_delay_us'"), std::string::npos) << e.what();
    EXPECT_NE(std::string(e.what()).find("63000"), std::string::npos) << e.what();
  }
  config.plant.deviations.actuation_delay_us = 62500.0;
  EXPECT_THROW(SimulatedArm{config}, ConfigError);
  config.plant.deviations.actuation_delay_us = 62000.0;
  EXPECT_NO_THROW(SimulatedArm{config});
  // At 500 Hz a tick is 2 ms: the same queue holds 124 ms.
  config.loop.rate_hz = 500.0;
  config.plant.deviations.actuation_delay_us = 124000.0;
  EXPECT_NO_THROW(SimulatedArm{config});
  config.plant.deviations.actuation_delay_us = 126000.0;
  EXPECT_THROW(SimulatedArm{config}, ConfigError);
}

TEST(SimulatedArm, TheLongestDelayItAcceptsStillShiftsExactly) {
  // 62 ticks: the queue holds 62 pending commands and wraps around its 64 slots several times in 300 ticks.
  SystemConfig config = configWith(kSeed);
  config.plant.deviations.actuation_delay_us = 62000.0;
  SimulatedArm delayed(config);
  SimulatedArm undelayed(configWith(kSeed));
  for (int k = 0; k < 300; ++k) {
    driveOneTick(delayed, torqueAt(k));
    driveOneTick(undelayed, k >= 62 ? torqueAt(k - 62) : JointVector::Zero());
    expectSameState(delayed.truth(), undelayed.truth(), atTick(k));
    if (HasFailure()) return;
  }
}

TEST(SimulatedArm, ThePhysicalArmFileBuildsADelayedRigidBody) {
  const SystemConfig config = loadConfigFile(ARM_PHYSICAL_CONFIG);
  SimulatedArm arm(config);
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
