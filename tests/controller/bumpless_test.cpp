// A controller that starts on a running arm, or one that is not followed for a while, takes over without a
// torque jump and without winding up: its first torque is the one the arm already gets.
#include <gtest/gtest.h>

#include <algorithm>
#include <cmath>

#include "closed_loop_sim.hpp"

namespace arm {
namespace {

SystemConfig defaults() { return parseConfig("", "defaults"); }
const Pose2d kTarget{0.25, 0.2, 0.9};

// The largest per-tick torque change over the next `ticks` ticks, starting from `before`.
double largestStep(Sim& sim, JointVector before, int ticks) {
  double worst = 0.0;
  for (int i = 0; i < ticks; ++i) {
    sim.step();
    worst = std::max(worst, (sim.lastCommand() - before).cwiseAbs().maxCoeff());
    before = sim.lastCommand();
  }
  return worst;
}

TEST(Bumpless, ARestartedControllerStartsWithTheTorqueTheArmHolds) {
  const SystemConfig config = defaults();
  Sim sim(config, JointVector{0.3, 0.5, -0.2});
  sim.run(2.0);  // holding against gravity: joint 1 needs about M1 L1 g cos(0.3) = 2.8 N m
  const JointVector holding = sim.applied();
  ASSERT_GT(holding.cwiseAbs().maxCoeff(), 1.0);
  // A controller without the bumpless start: empty integrators, so its first torque is kp e = 0 at rest.
  JointControl naive(config.controller.joint_control);
  const JointVector naive_first = naive.update(sim.q(), sim.q(), sim.w(), config.loop.period_s());

  sim.restartController();
  sim.step();
  EXPECT_LT((sim.lastCommand() - holding).cwiseAbs().maxCoeff(), 1e-12);
  EXPECT_GT((naive_first - holding).cwiseAbs().maxCoeff(), 1.0) << "the jump the bumpless start avoids";
  // At rest nothing changes: the new controller holds where the arm is, with the same torque.
  const double step = largestStep(sim, sim.lastCommand(), 500);
  EXPECT_LT(step, 0.01) << "N m per tick";
  EXPECT_EQ(sim.controller().mode(), ControllerMode::Idle);
  EXPECT_EQ(sim.controller().targetKind(), TargetKind::None);
}

TEST(Bumpless, ARestartMidMoveStopsTheArmWithoutAJumpAndForgetsTheTarget) {
  const SystemConfig config = defaults();
  Sim sim(config);
  sim.run(0.05);
  ASSERT_TRUE(sim.controller().setPoseTarget(kTarget, ElbowChoice::Default, 3).accepted);
  sim.run(0.8);  // accelerating along the line
  ASSERT_EQ(sim.controller().mode(), ControllerMode::Moving);
  const JointVector w_at_restart = sim.w();
  ASSERT_GT(w_at_restart.cwiseAbs().maxCoeff(), 0.2);
  const JointVector before = sim.applied();
  const JointVector q_at_restart = sim.q();

  sim.restartController();
  sim.step();
  EXPECT_LT((sim.lastCommand() - before).cwiseAbs().maxCoeff(), 1e-12) << "first torque = the torque applied";
  // The velocity reference starts at the measured velocity, so the torque then changes by about
  // kp_v * kp_p * |w| * dT per tick (400 * 50 * |w| * 1 ms) as the position loop brakes the arm.
  const double bound = config.controller.joint_control.velocity.kp.maxCoeff() *
                       config.controller.joint_control.position_kp.maxCoeff() * w_at_restart.cwiseAbs().maxCoeff() *
                       config.loop.period_s();
  const double step = largestStep(sim, sim.lastCommand(), 50);
  EXPECT_LT(step, bound) << "N m per tick";
  sim.run(1.0);
  EXPECT_LT(sim.w().cwiseAbs().maxCoeff(), 0.01) << "the arm comes to rest";
  EXPECT_LT((sim.q() - q_at_restart).cwiseAbs().maxCoeff(), 0.1) << "near where it was: it did not go on to the target";
  EXPECT_EQ(sim.controller().targetKind(), TargetKind::None);
  EXPECT_EQ(sim.controller().mode(), ControllerMode::Idle);
}

TEST(Bumpless, WhileNotFollowedTheControllerTracksAndDoesNotWindUp) {
  const SystemConfig config = defaults();
  Sim sim(config);
  sim.run(1.0);
  sim.setFollowed(false);  // e.g. the plant's command link timed out: zero torque, the arm falls
  sim.run(0.3);
  EXPECT_EQ(sim.lastCommand(), JointVector::Zero()) << "the command tracks the applied torque";
  EXPECT_LT(sim.q()[0], -0.05) << "the arm fell";
  const JointVector w = sim.w();
  sim.setFollowed(true);
  sim.step();
  // One tick on from the tracked state (torque 0), the velocity error has changed by the position loop's
  // kp_p |w| dT and by what gravity added in that tick, at most g dT: the torque by kp_v times that. A
  // wound-up integrator would instead start at the torque limit.
  const auto& jc = config.controller.joint_control;
  for (int i = 0; i < kNumJoints; ++i) {
    const double bound = jc.velocity.kp[i] * config.loop.period_s() *
                         (jc.position_kp[i] * std::abs(w[i]) + config.dynamics.seed.gravity_m_s2);
    EXPECT_LT(std::abs(sim.lastCommand()[i]), bound) << "joint " << i + 1 << " at " << w[i] << " rad/s";
    EXPECT_LT(std::abs(sim.lastCommand()[i]), jc.velocity.torque_max_Nm[i]) << "not saturated: no wind-up";
  }
  sim.run(2.0);
  EXPECT_LT(sim.w().cwiseAbs().maxCoeff(), 0.01) << "it catches the arm and holds it";
}

TEST(Bumpless, AMoveNotFollowedStartsAgainFromWhereTheArmIs) {
  const SystemConfig config = defaults();
  Sim sim(config);
  sim.run(0.05);
  ASSERT_TRUE(sim.controller().setPoseTarget(kTarget, ElbowChoice::Default, 4).accepted);
  sim.setFollowed(false);
  sim.run(0.5);
  EXPECT_EQ(sim.controller().mode(), ControllerMode::Moving);
  EXPECT_EQ(sim.controller().trajectoryProgress(), 0.0) << "the trajectory waits at its start";
  sim.setFollowed(true);
  ASSERT_GT(sim.runUntilHolding(20.0), 0.0);
  EXPECT_EQ(sim.controller().targetsDropped(), 0) << sim.controller().dropReason();
  const Pose2d tool = sim.pose();
  EXPECT_NEAR(tool.x, kTarget.x, 1e-3);
  EXPECT_NEAR(tool.y, kTarget.y, 1e-3);
}

// The move after a fault is planned again by prepare(), before the tick; update() itself never plans, and holds
// until it is.
TEST(Bumpless, AfterAFaultTheMoveIsPlannedAgainByPrepareNotByTheTick) {
  MotionController c(motionControllerConfig(defaults()));
  const JointVector zero = JointVector::Zero();
  const double dt = defaults().loop.period_s();
  c.update(zero, zero, zero, true, 0.0);
  ASSERT_TRUE(c.setPoseTarget(kTarget, ElbowChoice::Default, 5).accepted);
  c.update(zero, zero, zero, true, dt);
  c.enterFault();
  c.update(zero, zero, zero, true, 2 * dt);  // fresh again: the first state holds
  const double held = c.trajectoryProgress();
  for (int i = 3; i < 10; ++i) c.update(zero, zero, zero, true, i * dt);
  EXPECT_EQ(c.mode(), ControllerMode::Moving);
  EXPECT_EQ(c.trajectoryProgress(), held) << "not prepared: the tick holds instead of planning";
  EXPECT_EQ(c.qRef(), zero);
  c.prepare(zero, true);
  for (int i = 10; i < 100; ++i) c.update(zero, zero, zero, true, i * dt);
  EXPECT_GT(c.trajectoryProgress(), 0.0) << "prepared: the move plays on from where the arm is";
  EXPECT_NE(c.qRef(), zero);
  EXPECT_EQ(c.targetsDropped(), 0);
}

TEST(Bumpless, AFaultKeepsTheTargetAndResumesItFromTheMeasuredPose) {
  const SystemConfig config = defaults();
  Sim sim(config);
  sim.run(0.05);
  ASSERT_TRUE(sim.controller().setPoseTarget(kTarget, ElbowChoice::Default, 5).accepted);
  sim.run(1.0);
  const JointVector before = sim.applied();
  sim.controller().enterFault();  // ARM_STATE went stale
  EXPECT_EQ(sim.controller().mode(), ControllerMode::Fault);
  sim.step();  // states are fresh again
  EXPECT_LT((sim.lastCommand() - before).cwiseAbs().maxCoeff(), 1e-12);
  EXPECT_EQ(sim.controller().mode(), ControllerMode::Moving);
  EXPECT_EQ(sim.controller().targetId(), 5);
  ASSERT_GT(sim.runUntilHolding(20.0), 0.0);
  EXPECT_NEAR(sim.pose().x, kTarget.x, 1e-3);
  EXPECT_NEAR(sim.pose().y, kTarget.y, 1e-3);
}

// Computed torque on the rigid body, with a tick of actuation delay (config/physical-arm.toml's arm): the
// restart is as bumpless, the integrators taking the share of the torque that the model does not explain.
SystemConfig physicalArm() {
  return parseConfig("", "physical", {"dynamics.model = \"rigid_body\"", "controller.law = \"computed_torque\"",
                                      "plant.actuation_delay_us = 1000.0"});
}

TEST(Bumpless, ComputedTorqueRestartedMidMoveStartsWithTheAppliedTorqueAndBrakesSmoothly) {
  const SystemConfig config = physicalArm();
  Sim sim(config);
  sim.run(0.05);
  ASSERT_TRUE(sim.controller().setPoseTarget(kTarget, ElbowChoice::Default, 3).accepted);
  sim.run(0.8);
  ASSERT_EQ(sim.controller().mode(), ControllerMode::Moving);
  const JointVector w_at_restart = sim.w();
  ASSERT_GT(w_at_restart.cwiseAbs().maxCoeff(), 0.2);
  const JointVector before = sim.applied();
  const JointVector q_at_restart = sim.q();

  sim.restartController();
  sim.step();
  EXPECT_LT((sim.lastCommand() - before).cwiseAbs().maxCoeff(), 1e-12) << "first torque = the torque applied";
  // The velocity reference starts at the measured velocity; the position loop then changes the wanted
  // acceleration by kv kp |w| dT a tick, and the torque by at most the mass matrix's row sum times that.
  const auto model = makeDynamicsModel(config.dynamics);
  const JointMatrix mass = model->massMatrix(sim.q());
  const ComputedTorqueConfig& ct = config.controller.computed_torque;
  const double bound = 2.0 * mass.cwiseAbs().rowwise().sum().maxCoeff() * ct.velocityGain().maxCoeff() *
                       ct.positionGain().maxCoeff() * w_at_restart.cwiseAbs().maxCoeff() * config.loop.period_s();
  const double step = largestStep(sim, sim.lastCommand(), 50);
  EXPECT_LT(step, bound) << "N m per tick";
  sim.run(1.5);
  EXPECT_LT(sim.w().cwiseAbs().maxCoeff(), 0.01) << "the arm comes to rest";
  EXPECT_LT((sim.q() - q_at_restart).cwiseAbs().maxCoeff(), 0.2) << "near where it was";
  EXPECT_EQ(sim.controller().targetKind(), TargetKind::None);
}

TEST(Bumpless, ComputedTorqueNotFollowedTracksAndCatchesTheFallingArm) {
  const SystemConfig config = physicalArm();
  Sim sim(config);
  sim.run(1.0);
  sim.setFollowed(false);
  sim.run(0.2);
  EXPECT_EQ(sim.lastCommand(), JointVector::Zero()) << "the command tracks the applied torque";
  sim.setFollowed(true);
  sim.step();
  EXPECT_LT(sim.lastCommand().cwiseAbs().maxCoeff(), config.controller.joint_control.velocity.torque_max_Nm.minCoeff())
      << "no wind-up: not on the limit";
  sim.run(3.0);
  EXPECT_LT(sim.w().cwiseAbs().maxCoeff(), 0.01) << "it catches the arm and holds it";
}

}  // namespace
}  // namespace arm
