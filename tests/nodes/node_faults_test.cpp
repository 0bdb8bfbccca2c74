// The plant's and the controller's safety logic in-process, on a test clock: a controller killed and restarted
// mid-move, a plant or a controller stopped and resumed, two controllers at once, a forged command. Every run
// is the same: the moments of each fault are chosen by the arm's own state, not by the machine's speed.
#include <gtest/gtest.h>

#include <cmath>
#include <limits>

#include "arm_lcm/message_conversions.hpp"
#include "arm_math/seed_model.hpp"
#include "hostile_messages.hpp"
#include "in_process_arm.hpp"

namespace arm::test {
namespace {

const JointVector kFarTarget(0.6, 0.9, -0.7);
const JointVector kNewTarget(0.2, -0.4, 0.3);

bool reachJointTarget(InProcessArm& arm, const JointVector& q) {
  const int64_t id = arm.sendJointTarget(q);
  if (!arm.tickUntil([&] { return arm.targetSettled(id); })) return false;
  const auto& s = arm.status();
  if (s.mode != "holding" || s.target_utime != id) return false;
  for (int j = 0; j < 3; ++j) {
    if (std::abs(arm.state().position[static_cast<size_t>(j)] - q[j]) > 2e-3) return false;
  }
  return true;
}

bool everyJointFasterThan(const arm::joint_state_t& s, double w) {
  for (size_t j = 0; j < 3; ++j) {
    if (std::abs(s.velocity[j]) <= w) return false;
  }
  return true;
}

// How far a bumpless controller's torque may step from one command to the next in its first 50 ticks after
// starting on state s0. The hold point q_ref is constant and the position loop unsaturated, so the velocity
// error e = kp_p (q_ref - q) - w changes per tick by -dt (kp_p w + a); the torque T = kp_v e + ki integral(e)
// then steps by dT_k = -kp_v dt b_k + ki dt e_k, with b_k = kp_p w_k + a_k. b_0 follows from s0 alone (the
// seed model stepped once under s0's torque), and through the seed model
//   |b_k| <= |b_0| + (kp_p^2 dt W + 0.01) / (1 - |p| - kp_p dt),
// p = 1 - kp_v dt / (M L) the velocity loop's pole, W the largest speed within the 50 ticks (at most
// |w0| + 0.01: the arm brakes), and |e_k| <= 2 W. The bound takes 20 % on top for what the analysis rounds.
// Without bumpless start the first commands are the P term alone: they step away from the plant's torque by
// at least |T0| - bound, which the check can tell from the bound where that is larger.
struct StepBound {
  JointVector torque_Nm;
  int telling_joints = 0;
};

StepBound stepBound(const SystemConfig& config, const arm::joint_state_t& s0) {
  const auto& gains = config.controller.joint_control;
  const double dt = config.loop.period_s();
  const SeedModel model(config.dynamics.seed);
  JointState next{toJointVector(s0.position), toJointVector(s0.velocity)};
  model.step(next, toJointVector(s0.torque));
  StepBound out;
  for (int j = 0; j < 3; ++j) {
    const auto i = static_cast<size_t>(j);
    const double pole = 1.0 - gains.velocity.kp[j] * dt / (model.lumpedMass_kg()[j] * config.dynamics.seed.link_lengths_m[i]);
    const double decay = 1.0 - std::abs(pole) - gains.position_kp[j] * dt;
    EXPECT_GT(decay, 0.3) << "the bound assumes a fast, stable velocity loop, joint " << j + 1;
    const double w0 = s0.velocity[i];
    const double b0 = gains.position_kp[j] * w0 + (next.velocity_rad_s[j] - w0) / dt;
    const double w_max = std::abs(w0) + 0.01;
    const double b_max = std::abs(b0) + (gains.position_kp[j] * gains.position_kp[j] * dt * w_max + 0.01) / decay;
    out.torque_Nm[j] = 1.2 * (gains.velocity.kp[j] * dt * b_max + gains.velocity.ki[j] * dt * 2.0 * w_max) + 1e-4;
    if (std::abs(s0.torque[i]) - out.torque_Nm[j] > out.torque_Nm[j]) ++out.telling_joints;
  }
  return out;
}

TEST(NodeFaults, AControllerKilledMidMoveRestartsBumplesslyWithoutItsOldTarget) {
  InProcessArm arm(/*lockstep=*/true);  // the plant freezes while nobody answers: nothing moves unseen
  arm.startController();
  arm.sendJointTarget(kFarTarget);
  // Early in the move, every joint turning faster than 0.02 rad/s: slow enough that the plant's torque (mostly
  // gravity) dwarfs what the controller may change per tick, so the step check below can tell.
  ASSERT_TRUE(arm.tickUntil([&] { return arm.status().mode == "moving" && everyJointFasterThan(arm.state(), 0.02); }));
  arm.killController();
  ASSERT_TRUE(arm.tickUntil([&] { return arm.plantStatus().command_link == "timeout"; }));
  const arm::joint_state_t s0 = arm.state();  // frozen: the plant resends it
  arm.clearRecording();
  arm.startController();
  ASSERT_TRUE(arm.tickUntil([&] { return arm.seen().commands.size() > 60; }));

  const auto& commands = arm.seen().commands;
  ASSERT_EQ(commands.front().seq, 0) << "a new controller session counts its commands from 0";
  ASSERT_EQ(commands.front().state_seq, s0.seq) << "the first command answers the frozen state";
  // 1. The first command applies exactly the torque the plant applied last (the killed controller's), and
  // the plant applies it.
  const arm::joint_state_t* s1 = nullptr;
  for (const auto& s : arm.seen().states) {
    if (s.state.seq == s0.seq + 1) s1 = &s.state;
  }
  ASSERT_NE(s1, nullptr);
  for (size_t j = 0; j < 3; ++j) {
    EXPECT_GT(std::abs(s0.velocity[j]), 0.01) << "joint " << j + 1 << " must be moving when the controller dies";
    EXPECT_NEAR(commands.front().torque[j], s0.torque[j], 1e-9) << "joint " << j + 1;
    EXPECT_EQ(s1->torque[j], commands.front().torque[j]) << "the plant applied the first command";
  }
  // 2. The following commands change smoothly, and that check can tell.
  const StepBound bound = stepBound(arm.config(), s0);
  ASSERT_GE(bound.telling_joints, 1);
  for (size_t k = 1; k <= 50; ++k) {
    ASSERT_EQ(commands[k].seq, static_cast<int64_t>(k)) << "one command per state, none lost";
    for (size_t j = 0; j < 3; ++j) {
      EXPECT_LE(std::abs(commands[k].torque[j] - commands[k - 1].torque[j]), bound.torque_Nm[static_cast<int>(j)])
          << "command " << k << ", joint " << j + 1;
    }
  }
  // 3. Idle, holding where the arm was found; the killed controller's target is gone. The arm comes to rest
  // within its braking distance |w0| / kp_p of s0.
  arm.ticks(2000);
  const auto& status = arm.status();
  EXPECT_EQ(status.mode, "idle");
  EXPECT_EQ(status.target_type, arm::controller_status_t::TARGET_NONE);
  const double kp = arm.config().controller.joint_control.position_kp[0];
  for (size_t j = 0; j < 3; ++j) {
    EXPECT_LT(std::abs(arm.state().velocity[j]), 0.01) << "joint " << j + 1;
    EXPECT_NEAR(arm.state().position[j], s0.position[j], std::abs(s0.velocity[j]) / kp + 2e-3) << "joint " << j + 1;
  }
  // A restart is one controller, not two: no conflict, no lost commands.
  EXPECT_EQ(arm.plantStatus().command_conflicts, 0);
  EXPECT_EQ(arm.plantStatus().commands_lost, 0);
  EXPECT_EQ(arm.plantStatus().command_link, "active");
  // 4. Normal operation: a new target is reached.
  EXPECT_TRUE(reachJointTarget(arm, kNewTarget));
}

TEST(NodeFaults, AStoppedPlantFaultsTheControllerStaleAndItsMoveResumesOnFreshStates) {
  InProcessArm arm(/*lockstep=*/true);
  arm.startController();
  const int64_t target = arm.sendJointTarget(kFarTarget);
  ASSERT_TRUE(arm.tickUntil([&] { return !arm.seen().states.empty() && arm.state().position[1] > 0.1; }));
  arm.setPlantStopped(true);
  // Only bad states from now on: they must not count as fresh, and they get no answer.
  arm::joint_state_t bad = arm.state();
  bad.seq += 1;
  bad.position[0] = std::numeric_limits<double>::quiet_NaN();
  const Bytes bad_bytes = encode(bad);
  const int64_t nan_before = arm.status().dropped_non_finite;
  const size_t commands_before = arm.seen().commands.size();
  const int timeout_ticks = static_cast<int>(arm.config().controller.state_timeout_ms);
  for (int i = 0; i < 500; ++i) {
    arm.publishAsIntruder(arm.channels().state, bad_bytes);
    arm.tick();
    // A fault is published at once, so the newest status tells.
    if (i == timeout_ticks - 2) {
      EXPECT_NE(arm.status().mode, "fault") << "faulted before the state timeout";
    }
  }
  EXPECT_EQ(arm.status().mode, "fault");
  EXPECT_EQ(arm.status().message.rfind("stale state:", 0), 0u) << arm.status().message;
  EXPECT_EQ(arm.status().state_timeouts, 1);
  EXPECT_GT(arm.status().dropped_non_finite, nan_before);
  // The commands in flight when the plant stopped reach the recording; none after the fault.
  EXPECT_LE(arm.seen().commands.size(), commands_before + 1) << "commands sent while the state was stale";

  arm.setPlantStopped(false);
  ASSERT_TRUE(arm.tickUntil([&] { return arm.status().mode != "fault"; }, 200));
  EXPECT_EQ(arm.status().mode, "moving") << arm.status().message;
  EXPECT_EQ(arm.status().target_utime, target) << "the target survives a stale fault";
  EXPECT_NE(arm.status().message.find("fresh"), std::string::npos) << arm.status().message;
  ASSERT_TRUE(arm.tickUntil([&] { return arm.targetSettled(target); }));
  EXPECT_TRUE(reachJointTarget(arm, kNewTarget));
}

TEST(NodeFaults, AStoppedControllerTimesThePlantOutAndBothResume) {
  InProcessArm arm(/*lockstep=*/true);
  arm.startController();
  const int64_t target = arm.sendJointTarget(kFarTarget);
  ASSERT_TRUE(arm.tickUntil([&] { return !arm.seen().states.empty() && arm.state().position[1] > 0.1; }));
  arm.setControllerStopped(true);
  const int timeout_ticks = static_cast<int>(arm.config().plant.command_timeout_ms);
  arm.ticks(timeout_ticks - 1);
  EXPECT_EQ(arm.plant().gate().state(), LinkState::Active) << "timed out before plant.command_timeout_ms";
  ASSERT_TRUE(arm.tickUntil([&] { return arm.plant().gate().state() == LinkState::Timeout; }, 5));
  arm.ticks(500);
  EXPECT_EQ(arm.plant().gate().counters().timeouts, 1);
  arm.setControllerStopped(false);
  // Half a second without ARM_STATE is stale, whatever the reason: the controller sees its own silence first,
  // then the states waiting for it, and resumes its move from where the arm now is.
  ASSERT_TRUE(arm.tickUntil([&] { return arm.plant().gate().state() == LinkState::Active; }, 100));
  ASSERT_TRUE(arm.tickUntil([&] { return arm.status().state_timeouts == 1; }, 200));
  ASSERT_TRUE(arm.tickUntil([&] { return arm.targetSettled(target); }));
  EXPECT_EQ(arm.status().target_utime, target);
  EXPECT_TRUE(reachJointTarget(arm, kNewTarget));
}

// Two controllers at once: the plant brakes and stays braked until every controller is silent.
void runTwoControllers(bool lockstep) {
  InProcessArm arm(lockstep);
  arm.startController(0);
  arm.sendJointTarget(kFarTarget);
  ASSERT_TRUE(arm.tickUntil([&] { return !arm.seen().states.empty() && arm.state().position[1] > 0.1; }));
  ASSERT_EQ(arm.plant().gate().counters().conflicts, 0);

  arm.startController(1);
  ASSERT_TRUE(arm.tickUntil([&] { return arm.plant().gate().state() == LinkState::Conflict; }, 100));
  arm.ticks(2);
  arm.clearRecording();
  // Both keep sending: the plant stays in conflict. Then one stops: still conflict while the other talks.
  arm.ticks(500);
  EXPECT_EQ(arm.plant().gate().state(), LinkState::Conflict);
  arm.killController(1);
  arm.ticks(500);
  EXPECT_EQ(arm.plant().gate().state(), LinkState::Conflict) << "one controller still talks";
  EXPECT_EQ(arm.plant().gate().counters().conflicts, 1) << "the conflict was left while controllers still talked";
  EXPECT_NE(arm.plantStatus().message.find("two controllers"), std::string::npos) << arm.plantStatus().message;

  // Meanwhile the brakes held the arm: every state is still, with no torque and no command applied.
  const auto& states = arm.seen().states;
  ASSERT_GE(states.size(), lockstep ? 40u : 900u) << "lockstep resends its state every plant.lockstep_resend_ms";
  const arm::joint_state_t& reference = states.front().state;
  for (const auto& s : states) {
    for (size_t j = 0; j < 3; ++j) {
      ASSERT_EQ(s.state.position[j], reference.position[j]) << "state " << s.state.seq << ", joint " << j + 1;
      ASSERT_EQ(s.state.velocity[j], 0.0) << "state " << s.state.seq;
      ASSERT_EQ(s.state.torque[j], 0.0) << "state " << s.state.seq;
    }
    ASSERT_EQ(s.state.command_seq, -1) << "state " << s.state.seq;
  }

  // All controllers stopped: after the command timeout the plant waits for a fresh controller.
  arm.killController(0);
  ASSERT_TRUE(arm.tickUntil([&] { return arm.plant().gate().state() == LinkState::Waiting; }, 100));
  arm.startController(0);
  ASSERT_TRUE(arm.tickUntil([&] { return arm.plant().gate().state() == LinkState::Active; }, 100));
  EXPECT_TRUE(reachJointTarget(arm, kNewTarget));
}

TEST(NodeFaults, TwoControllersMakeTheFreeRunningPlantBrakeUntilBothStop) { runTwoControllers(false); }

TEST(NodeFaults, TwoControllersMakeTheLockstepPlantBrakeUntilBothStop) { runTwoControllers(true); }

TEST(NodeFaults, AForgedWellFormedCommandIsASecondControllerAndTheBrakesHold) {
  InProcessArm arm(/*lockstep=*/true);
  arm.startController();
  ASSERT_TRUE(arm.tickUntil([&] { return arm.plant().gate().state() == LinkState::Active; }));
  arm.ticks(100);
  // Someone else answers the plant's newest state, with a seq of its own.
  ASSERT_TRUE(arm.tickUntil([&] {
    arm.publishAsIntruder(arm.channels().command, encode(forgedCommand(3, arm.plant().seq())));
    return arm.plant().gate().state() == LinkState::Conflict;
  }, 10));
  arm.ticks(30);
  EXPECT_EQ(arm.state().command_seq, -1);
  for (size_t j = 0; j < 3; ++j) {
    EXPECT_EQ(arm.state().velocity[j], 0.0);
    EXPECT_EQ(arm.state().torque[j], 0.0);
  }
  // The real controller still talks, so the brakes stay on until it stops too.
  arm.killController();
  ASSERT_TRUE(arm.tickUntil([&] { return arm.plant().gate().state() == LinkState::Waiting; }, 100));
  arm.startController();
  EXPECT_TRUE(reachJointTarget(arm, kFarTarget));
}

TEST(NodeTargets, ATargetAcceptedRightAfterARejectionIsWhatTheStatusSays) {
  InProcessArm arm(/*lockstep=*/true);
  arm.startController();
  ASSERT_TRUE(arm.tickUntil([&] { return arm.plant().gate().state() == LinkState::Active; }));
  const int64_t unreachable = arm.sendJointTarget(JointVector(9.0, 0.0, 0.0));
  ASSERT_TRUE(arm.tickUntil([&] { return arm.status().last_rejected_utime == unreachable; }, 10));
  EXPECT_EQ(arm.status().mode, "rejected");
  const std::string rejection = arm.status().message;
  const int64_t reachable = arm.sendJointTarget(kNewTarget);
  ASSERT_TRUE(arm.tickUntil([&] { return arm.status().target_utime == reachable; }, 10));
  EXPECT_EQ(arm.status().mode, "moving") << "well within controller.rejected_display_s of the rejection";
  EXPECT_NE(arm.status().message, rejection);
  EXPECT_EQ(arm.status().last_rejected_utime, unreachable) << "the rejection stays on record";
}

}  // namespace
}  // namespace arm::test
