// The command gate, as the plant and the bridge use it: one controller followed, two refused, silence, late
// answers, sessions that began before the node, and the torque limits, with the time passed in by hand.
#include "arm_safety/command_gate.hpp"

#include <gtest/gtest.h>

namespace arm {
namespace {

constexpr int64_t kMs = 1'000'000;
const JointVector kTorque(1.0, -2.0, 0.25);
const JointVector kAtRest = JointVector::Zero();

CommandGateConfig plantGate() {
  CommandGateConfig c;
  c.silence_ns = 50 * kMs;
  c.conflict_window_ns = 100 * kMs;
  c.torque_limit_Nm = JointVector(10.0, 10.0, 0.5);
  return c;
}

CommandGateConfig bridgeGate() {
  CommandGateConfig c = plantGate();
  c.newest_state_only = true;
  c.late_answer_once_per_state = true;
  c.guard_foreign_sessions = true;
  return c;
}

GateDecision command(CommandGate& g, int64_t seq, int64_t state_seq, int64_t now_ns, const JointVector& torque = kTorque) {
  return g.onCommand(seq, state_seq, ActuatorCommand::pureTorque(torque), kAtRest, kAtRest, now_ns);
}

TEST(CommandGate, OneControllerAnsweringEveryStateIsAppliedWithItsTorqueLimited) {
  CommandGate g(plantGate());
  EXPECT_EQ(g.state(), LinkState::Waiting);
  EXPECT_EQ(g.tickAction(), GateAction::Brake) << "no controller yet: the brakes hold the arm";
  for (int64_t n = 0; n < 100; ++n) {
    g.statePublished(n);
    const GateDecision d = command(g, 1000 + n, n, n * kMs);
    ASSERT_EQ(d.action, GateAction::Apply) << n;
    EXPECT_EQ(d.reason, GateReason::Fresh);
    EXPECT_EQ(d.link_changed, n == 0) << "the link becomes active with the first command only";
    EXPECT_EQ(d.command.torque_Nm, kTorque) << "within the limits";
  }
  EXPECT_EQ(g.state(), LinkState::Active);
  EXPECT_EQ(g.tickAction(), GateAction::Apply);
  const CommandCounters& c = g.counters();
  EXPECT_EQ(c.received, 100);
  EXPECT_EQ(c.lost, 0);
  EXPECT_EQ(c.conflicts, 0);
  EXPECT_EQ(c.sessions, 1);
  EXPECT_EQ(c.clamped, 0);
}

TEST(CommandGate, ATorqueBeyondTheLimitIsCutAndCounted) {
  CommandGate g(plantGate());
  g.statePublished(0);
  const GateDecision d = command(g, 0, 0, 0, JointVector(25.0, -11.0, 0.75));
  ASSERT_EQ(d.action, GateAction::Apply);
  EXPECT_EQ(d.command.torque_Nm, JointVector(10.0, -10.0, 0.5));
  EXPECT_EQ(g.counters().clamped, 1);
}

TEST(CommandGate, GapsInTheSeqAreLostCommands) {
  CommandGate g(plantGate());
  g.statePublished(0);
  command(g, 10, 0, 0);
  for (int64_t n = 1; n <= 3; ++n) g.statePublished(n);
  EXPECT_EQ(command(g, 13, 3, 3 * kMs).action, GateAction::Apply);
  EXPECT_EQ(g.counters().lost, 2);
}

TEST(CommandGate, AnAnswerToAStatePublishedAgainIsARepeatNotAConflict) {
  CommandGate g(plantGate());
  g.statePublished(5);
  EXPECT_EQ(command(g, 7, 5, 0).reason, GateReason::Fresh);
  for (int k = 1; k <= 2; ++k) {
    g.statePublished(5);  // lockstep: resent because the answer was lost or late
    const GateDecision d = command(g, 7, 5, k * 20 * kMs);
    EXPECT_EQ(d.action, GateAction::Apply);
    EXPECT_EQ(d.reason, GateReason::Repeat);
  }
  EXPECT_EQ(g.state(), LinkState::Active);
}

TEST(CommandGate, ARestartedControllerWithinTheTimeoutIsNotAConflict) {
  CommandGate g(plantGate());
  int64_t t = 0;
  for (int64_t n = 0; n < 10; ++n, t += kMs) {
    g.statePublished(n);
    command(g, 500 + n, n, t);
  }
  for (int64_t n = 10; n < 20; ++n, t += kMs) {  // the new process counts from 0
    g.statePublished(n);
    EXPECT_EQ(command(g, n - 10, n, t).action, GateAction::Apply) << n;
  }
  EXPECT_EQ(g.counters().regressions, 1);
  EXPECT_EQ(g.counters().conflicts, 0);
}

TEST(CommandGate, TwoInterleavedControllersBrakeTheArmUntilBothFallSilent) {
  CommandGate g(plantGate());
  int64_t t = 0;
  GateDecision last;
  for (int64_t n = 0; n < 5 && last.reason != GateReason::Conflict; ++n, t += kMs) {
    g.statePublished(n);
    command(g, 1000 + n, n, t);    // controller A
    last = command(g, 3 + n, n, t);  // controller B, its own seq
  }
  EXPECT_EQ(last.action, GateAction::Brake);
  EXPECT_TRUE(last.link_changed);
  EXPECT_EQ(g.state(), LinkState::Conflict);
  EXPECT_EQ(g.tickAction(), GateAction::Brake);
  EXPECT_EQ(g.counters().conflicts, 1);
  g.statePublished(10);
  EXPECT_EQ(command(g, 2000, 10, t).reason, GateReason::InConflict);
  EXPECT_FALSE(g.update(t + 40 * kMs));
  EXPECT_EQ(command(g, 2001, 10, t + 40 * kMs).action, GateAction::Refuse) << "commands keep the conflict alive";
  EXPECT_EQ(command(g, 2002, 10, t + 200 * kMs).reason, GateReason::InConflict)
      << "only the tick's check ends a conflict: commands queued while the node slept are not silence";
  EXPECT_FALSE(g.update(t + 250 * kMs));
  EXPECT_TRUE(g.update(t + 251 * kMs));
  EXPECT_EQ(g.state(), LinkState::Waiting);
  EXPECT_EQ(g.previousState(), LinkState::Conflict);
  g.statePublished(11);
  EXPECT_EQ(command(g, 0, 11, t + 260 * kMs).action, GateAction::Apply) << "a fresh session after the silence";
  EXPECT_EQ(g.counters().sessions, 2);
}

TEST(CommandGate, TwoControllersWithTheSameSeqAreSeenByTheirAnswerCount) {
  // Started together, both count from 0 and answer every state with the same seq.
  CommandGate g(plantGate());
  GateDecision last;
  for (int64_t n = 0; n < 5 && last.reason != GateReason::Conflict; ++n) {
    g.statePublished(n);
    command(g, n, n, n * kMs);
    last = command(g, n, n, n * kMs);
  }
  EXPECT_EQ(last.reason, GateReason::Conflict);
}

TEST(CommandGate, SilenceTimesTheLinkOutToZeroTorqueAndTheNextCommandStartsASession) {
  CommandGate g(plantGate());
  g.statePublished(0);
  command(g, 10, 0, 0);
  EXPECT_FALSE(g.update(50 * kMs));
  EXPECT_TRUE(g.update(51 * kMs));
  EXPECT_EQ(g.state(), LinkState::Timeout);
  EXPECT_EQ(g.tickAction(), GateAction::Zero);
  EXPECT_EQ(g.counters().timeouts, 1);
  EXPECT_EQ(g.ageNs(51 * kMs), 51 * kMs);
  g.statePublished(1);
  const GateDecision d = command(g, 0, 1, 60 * kMs);
  EXPECT_EQ(d.action, GateAction::Apply);
  EXPECT_TRUE(d.link_changed);
  EXPECT_EQ(g.counters().lost, 0) << "a new session's seq is not compared with the old one's";
  EXPECT_EQ(g.counters().sessions, 2);
}

TEST(CommandGate, ACommandAfterSilenceEndsTheOldSessionFirstEvenBeforeTheTick) {
  CommandGate g(plantGate());
  g.statePublished(0);
  command(g, 500, 0, 0);
  g.statePublished(1);
  EXPECT_EQ(command(g, 0, 1, 80 * kMs).action, GateAction::Apply);
  EXPECT_EQ(g.counters().timeouts, 1);
  EXPECT_EQ(g.counters().regressions, 0) << "seq 0 begins a new session; it does not go back in the old one";
}

TEST(CommandGate, ThePlantTakesALateAnswerButNotOneOlderThanTheNewestAnswered) {
  CommandGate g(plantGate());
  for (int64_t n = 0; n <= 3; ++n) g.statePublished(n);
  EXPECT_EQ(command(g, 0, 2, 0).action, GateAction::Apply) << "a tick late is still the newest answer";
  const GateDecision older = command(g, 1, 1, kMs);
  EXPECT_EQ(older.action, GateAction::Refuse);
  EXPECT_EQ(older.reason, GateReason::Late);
  EXPECT_EQ(g.counters().stale, 1);
}

TEST(CommandGate, ALateCommandAfterSilenceOpensNoSessionAndTheBrakesStayOn) {
  CommandGate g(plantGate());
  for (int64_t n = 0; n <= 5; ++n) g.statePublished(n);
  command(g, 0, 5, 0);
  EXPECT_TRUE(g.update(51 * kMs));
  ASSERT_EQ(g.state(), LinkState::Timeout);
  // A replay of an old answer (lcm-logplayer on the live network, say) arrives after the silence.
  const GateDecision d = command(g, 3, 2, 60 * kMs);
  EXPECT_EQ(d.reason, GateReason::Late);
  EXPECT_FALSE(d.link_changed);
  EXPECT_EQ(g.state(), LinkState::Timeout) << "still zero torque, no session";
  EXPECT_EQ(g.tickAction(), GateAction::Zero);
  EXPECT_EQ(g.counters().sessions, 1);
}

TEST(CommandGate, TheBridgeTakesOnlyTheAnswerToTheNewestState) {
  CommandGate g(bridgeGate());
  g.statePublished(0);
  EXPECT_EQ(command(g, 0, 0, 0).action, GateAction::Apply);
  g.statePublished(1);
  const GateDecision late = command(g, 1, 0, kMs);
  EXPECT_EQ(late.reason, GateReason::Late) << "a second round of torques for an old state";
  EXPECT_EQ(g.state(), LinkState::Active) << "a late answer still shows the controller alive";
  EXPECT_EQ(g.lastHeardNs(), kMs);
}

// A controller that answers late (a slow host): a late answer is the freshest torque there is, and goes to the drives,
// one a state; a second late one in the same state's period waits, and an answer not newer than one taken never goes.
TEST(CommandGate, TheBridgeTakesALateAnswerOnceAStateWhenItIsTheNewestThereIs) {
  CommandGate g(bridgeGate());
  g.statePublished(0);
  ASSERT_EQ(command(g, 0, 0, 0).action, GateAction::Apply);
  g.statePublished(1);
  g.statePublished(2);
  EXPECT_EQ(command(g, 1, 0, kMs).reason, GateReason::Late) << "not newer than the answer taken";
  g.statePublished(3);
  EXPECT_EQ(command(g, 2, 1, kMs).action, GateAction::Apply) << "two ticks late, and nothing since state 3";
  const GateDecision second = command(g, 3, 2, kMs);
  EXPECT_EQ(second.reason, GateReason::Late) << "newer than the one taken, but one late answer a state";
  EXPECT_EQ(command(g, 4, 3, 2 * kMs).action, GateAction::Apply) << "the answer to the newest state always goes";
  g.statePublished(4);
  EXPECT_EQ(command(g, 5, 2, 3 * kMs).reason, GateReason::Late) << "older than the newest taken";
  EXPECT_EQ(g.counters().stale, 3);
}

TEST(CommandGate, TheBridgeStartsASessionOnlyOnTheAnswerToTheNewestState) {
  CommandGate g(bridgeGate());
  g.statePublished(0);
  g.statePublished(1);
  EXPECT_EQ(command(g, 0, 0, 0).reason, GateReason::Late) << "a late answer opens no session";
  EXPECT_EQ(g.state(), LinkState::Waiting);
  EXPECT_EQ(command(g, 1, 1, 0).action, GateAction::Apply);
  EXPECT_EQ(g.state(), LinkState::Active);
}

TEST(CommandGate, AnAnswerToAStateNeverPublishedIsRefusedAndKeepsNoSessionAlive) {
  CommandGate g(plantGate());
  g.statePublished(0);
  command(g, 0, 0, 0);
  const GateDecision d = command(g, 1, 7, 10 * kMs);
  EXPECT_EQ(d.reason, GateReason::Unpublished);
  EXPECT_EQ(g.counters().stale, 1);
  EXPECT_EQ(g.lastHeardNs(), 0);
  EXPECT_TRUE(g.update(51 * kMs));
}

TEST(CommandGate, TheBridgeNeverFollowsASessionThatBeganBeforeIt) {
  CommandGate g(bridgeGate());
  // A controller already running answers states of another node: seq far ahead of this one's.
  GateDecision d = command(g, 4000, 3999, 0);
  EXPECT_EQ(d.reason, GateReason::Foreign);
  EXPECT_TRUE(d.link_changed);
  EXPECT_EQ(g.state(), LinkState::Guarded);
  g.statePublished(0);
  EXPECT_EQ(command(g, 4001, 0, kMs).reason, GateReason::Foreign) << "it stays refused, even answering our state";
  EXPECT_EQ(g.tickAction(), GateAction::Brake);
  EXPECT_FALSE(g.update(51 * kMs));
  EXPECT_TRUE(g.update(52 * kMs));
  EXPECT_EQ(g.state(), LinkState::Waiting);
  g.statePublished(1);
  EXPECT_EQ(command(g, 0, 1, 60 * kMs).action, GateAction::Apply) << "a fresh session is followed";
}

TEST(CommandGate, UnderTheRefusePolicyACommandPastAJointLimitBecomesZeroTorque) {
  CommandGateConfig c = plantGate();
  c.on_limit = LimitPolicy::Refuse;
  c.joint_limits.max_rad = JointVector::Constant(0.5);
  CommandGate g(c);
  g.statePublished(0);
  const GateDecision d = g.onCommand(0, 0, ActuatorCommand::pureTorque(JointVector(1.0, 0.0, 0.0)), JointVector(0.6, 0.0, 0.0), kAtRest, 0);
  ASSERT_EQ(d.action, GateAction::Apply);
  EXPECT_EQ(d.command.torque_Nm, JointVector::Zero());
  EXPECT_EQ(g.counters().refused, 1);
}

}  // namespace
}  // namespace arm
