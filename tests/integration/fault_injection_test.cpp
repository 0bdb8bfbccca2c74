// Fault injection with the real processes over real LCM: a controller killed and restarted mid-move,
// processes stopped and resumed, two controllers at once. Each test checks that nothing crashes, that
// the safe state is reached when it should be, and that normal operation resumes when it should.
#include <arm/controller_status_t.hpp>
#include <arm/joint_command_t.hpp>
#include <arm/joint_state_t.hpp>
#include <arm/plant_status_t.hpp>
#include <gtest/gtest.h>
#include <signal.h>

#include <algorithm>
#include <cmath>
#include <limits>
#include <map>
#include <optional>

#include "arm_runtime/clock.hpp"
#include "arm_runtime/config.hpp"
#include "arm_runtime/message_checks.hpp"
#include "arm_system.hpp"
#include "message_recorder.hpp"

namespace arm::test {
namespace {

using namespace std::chrono_literals;

const std::vector<double> kFarTarget{0.6, 0.9, -0.7};
const std::vector<double> kNewTarget{0.2, -0.4, 0.3};

// The newest state with this seq that arrived before entry `before` (or anywhere, for SIZE_MAX).
const Recorded<arm::joint_state_t>* stateWithSeq(const std::vector<Recorded<arm::joint_state_t>>& states, int64_t seq,
                                                 size_t before = std::numeric_limits<size_t>::max()) {
  const Recorded<arm::joint_state_t>* found = nullptr;
  for (const auto& s : states) {
    if (s.index < before && s.message.seq == seq) found = &s;
  }
  return found;
}

bool reachedJointTarget(ArmSystem& arm, const std::vector<double>& q) {
  const int64_t id = arm.sendJointTarget(q);
  if (!arm.waitFor([&] { return arm.targetSettled(id); })) return false;
  const auto& s = arm.listener().status();
  if (s.mode != "holding" || s.target_utime != id) return false;
  for (int j = 0; j < 3; ++j) {
    if (std::abs(arm.listener().state().position[static_cast<size_t>(j)] - q[static_cast<size_t>(j)]) > 2e-3) return false;
  }
  return true;
}

// Handles LCM for a while without waiting for anything.
void pause(ArmSystem& arm, std::chrono::milliseconds how_long) {
  arm.waitFor([] { return false; }, how_long);
}

// What the recorder saw around a controller's restart: the state its first command answered, the
// state after it, and its commands by seq.
struct Restart {
  arm::joint_state_t s0, s1;
  std::map<int64_t, arm::joint_command_t> commands;
};

// How far a bumpless controller's torque may step from one command to the next in its first 50 ticks
// after starting on state s0, and whether a controller without bumpless start would step further.
//
// The hold point q_ref is constant, and the position loop unsaturated, so the velocity error
// e = kp_p (q_ref - q) - w changes per tick by -dt (kp_p w + a), a the joint's acceleration; the torque
// T = kp_v e + ki integral(e) then steps by
//   dT_k = -kp_v dt b_k + ki dt e_k,   b_k = kp_p w_k + a_k.
// b_0 follows from s0 alone: a_0 is what the plant's own torque gives there (the seed model stepped once;
// the first command repeats that torque). Through the seed model
//   b_{k+1} = (p + kp_p dt) b_k - kp_p^2 dt w_k + d_k,
// with the velocity loop's pole p = 1 - kp_v dt / (M L) (-1/3, -1/2 and 0 for the lecture's gains and
// masses) and d_k the change of gravity and damping (below 0.01 rad/s^2 per tick here). So
//   |b_k| <= |b_0| + (kp_p^2 dt W + 0.01) / (1 - |p| - kp_p dt),
// W the largest speed within the 50 ticks, at most |w0| + 0.01 (the arm brakes; it keeps a_0 for a
// few ticks only), and |e_k| <= 2 W whatever the hold point (e_0 = 0 for the velocity-continuous hold,
// -w0 for q_ref = q0). The bound takes 20 % on top for what the analysis rounds.
//
// Without bumpless start the first commands are the P term alone, within one bound of zero: they step
// away from the plant's torque by at least |T0| - bound. The check can tell where that is above the bound.
struct StepBound {
  JointVector torque_Nm;
  int telling_joints = 0;  // joints where a start without bumpless init would break the bound
};

StepBound stepBound(const arm::joint_state_t& s0) {
  const SystemConfig config = loadConfigFile(ARM_DEFAULT_CONFIG);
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
    const double zero_start_step = std::abs(s0.torque[i]) - out.torque_Nm[j];
    if (zero_start_step > out.torque_Nm[j]) ++out.telling_joints;
    std::printf("joint %d: w0 %.3f rad/s, torque %.3f N m, step bound %.3f N m, without bumpless start a step of %.3f\n",
                j + 1, w0, s0.torque[i], out.torque_Nm[j], zero_start_step);
  }
  return out;
}

// Every seq from `from` to the largest one is there.
template <class Seqs>
bool contiguous(const Seqs& seqs, int64_t from) {
  int64_t expected = from;
  for (const int64_t seq : seqs) {
    if (seq < from) continue;
    if (seq > expected) return false;
    if (seq == expected) ++expected;
  }
  return expected > from;
}

// Kills the controller while the arm moves to `target` and starts a new one. False when the recorder
// missed messages (its thread can starve on a loaded machine): the caller tries again.
bool killAndRestartMidMove(ArmSystem& arm, MessageRecorder& recorder, const std::vector<double>& target,
                           Restart& out) {
  const auto& ch = arm.channels();
  const int64_t old_target = arm.sendJointTarget(target);
  // Early in the move, every joint turning faster than 0.02 rad/s: slow enough that the plant's torque
  // (mostly gravity) dwarfs what the controller may change per tick, so the check below can tell.
  const bool moving = arm.waitFor([&] {
    const auto& w = arm.listener().state().velocity;
    return arm.listener().status().mode == "moving" && std::abs(w[0]) > 0.02 && std::abs(w[1]) > 0.02 &&
           std::abs(w[2]) > 0.02;
  });
  EXPECT_TRUE(moving) << arm.diagnostics();
  EXPECT_EQ(arm.listener().status().target_utime, old_target);
  arm.stopController(SIGKILL);
  // Lockstep: the plant freezes with nobody answering, and resends its state.
  EXPECT_TRUE(arm.waitFor([&] { return arm.listener().plantStatus().command_link == "timeout"; })) << arm.diagnostics();
  const int64_t frozen_seq = arm.listener().state().seq;
  recorder.clear();
  recorder.start();
  arm.startController();
  EXPECT_TRUE(arm.waitFor([&] {
    return arm.listener().plantStatus().command_link == "active" && arm.listener().status().mode == "idle";
  })) << arm.diagnostics();
  EXPECT_TRUE(arm.waitTicks(300));
  recorder.stop();

  const auto entries = recorder.entries();
  std::vector<int64_t> state_seqs, command_seqs;
  const auto states = decodeChannel<arm::joint_state_t>(entries, ch.state);
  for (const auto& r : states) state_seqs.push_back(r.message.seq);
  for (const auto& r : decodeChannel<arm::joint_command_t>(entries, ch.command)) {
    command_seqs.push_back(r.message.seq);
    if (out.commands.empty()) {
      // The first command answers the frozen state; the state after it shows what the plant applied.
      const auto* answered = stateWithSeq(states, r.message.state_seq, r.index);
      const auto* next = stateWithSeq(states, r.message.state_seq + 1);
      if (answered == nullptr || next == nullptr) return false;
      out.s0 = answered->message;
      out.s1 = next->message;
    }
    out.commands.emplace(r.message.seq, r.message);
  }
  std::sort(command_seqs.begin(), command_seqs.end());
  const bool complete = !command_seqs.empty() && contiguous(state_seqs, frozen_seq) &&
                        contiguous(command_seqs, command_seqs.front()) && out.commands.size() > 50;
  if (complete && stepBound(out.s0).telling_joints == 0) {
    std::printf("killed too fast for the step bound to tell: trying again\n");
    out.commands.clear();
    return false;
  }
  if (!complete) {
    std::printf("the recorder missed messages (%zu recorded, %lld heard, %zu states from seq %lld, %zu commands, frozen at %lld): "
                "trying again\n", entries.size(), static_cast<long long>(recorder.heard()), state_seqs.size(),
                static_cast<long long>(state_seqs.empty() ? -1 : state_seqs.front()), command_seqs.size(),
                static_cast<long long>(frozen_seq));
    out.commands.clear();
  }
  return complete;
}

TEST(FaultInjection, ControllerKilledMidMoveRestartsBumplesslyWithoutItsOldTarget) {
  ArmSystem arm("kill-restart", 7840);
  MessageRecorder recorder(arm.url(), {arm.channels().state, arm.channels().command});
  arm.startPlant(/*lockstep=*/true);  // the plant freezes while no controller answers: nothing moves unseen
  arm.startController();
  Restart restart;
  const std::vector<double> back{-0.4, -0.5, 0.4};
  const std::vector<double>* targets[] = {&kFarTarget, &kFarTarget, &back};
  bool recorded = false;
  for (const auto* target : targets) {
    if ((recorded = killAndRestartMidMove(arm, recorder, *target, restart)) || ::testing::Test::HasFailure()) break;
  }
  ASSERT_FALSE(::testing::Test::HasFailure());
  ASSERT_TRUE(recorded) << "the recorder missed messages in every attempt";
  ASSERT_EQ(restart.commands.begin()->first, 0) << "a new controller session counts its commands from 0";
  const arm::joint_command_t& first = restart.commands.begin()->second;
  const arm::joint_state_t& s0 = restart.s0;
  const arm::joint_state_t& s1 = restart.s1;

  // 1. The first command applies exactly the torque the plant applied last (the killed controller's).
  for (size_t j = 0; j < 3; ++j) {
    EXPECT_GT(std::abs(s0.velocity[j]), 0.01) << "joint " << j + 1 << " must be moving when the controller dies";
    EXPECT_NEAR(first.torque[j], s0.torque[j], 1e-9) << "joint " << j + 1;
    EXPECT_EQ(s1.torque[j], first.torque[j]) << "the plant applied the first command";
  }

  // 2. The following commands change smoothly (see stepBound), and that check can tell.
  const StepBound bound = stepBound(s0);
  ASSERT_GE(bound.telling_joints, 1);
  for (int64_t seq = 1; seq <= 50; ++seq) {
    const auto& now = restart.commands.at(seq).torque;
    const auto& before = restart.commands.at(seq - 1).torque;
    for (size_t j = 0; j < 3; ++j) {
      EXPECT_LE(std::abs(now[j] - before[j]), bound.torque_Nm[static_cast<int>(j)]) << "command " << seq << ", joint " << j + 1;
    }
  }

  // 3. Idle, holding where the arm was found, and the killed controller's target is gone: the arm comes
  // to rest within its braking distance |w0| / kp_p (the position loop's time constant) of s0.
  ASSERT_TRUE(arm.waitTicks(2000));
  const auto& status = arm.listener().status();
  EXPECT_EQ(status.mode, "idle");
  EXPECT_EQ(status.target_type, arm::controller_status_t::TARGET_NONE);
  EXPECT_EQ(status.target_utime, 0);
  const double kp = loadConfigFile(ARM_DEFAULT_CONFIG).controller.joint_control.position_kp[0];
  for (size_t j = 0; j < 3; ++j) {
    const auto& now = arm.listener().state();
    EXPECT_LT(std::abs(now.velocity[j]), 0.01) << "joint " << j + 1;
    EXPECT_NEAR(now.position[j], s0.position[j], std::abs(s0.velocity[j]) / kp + 2e-3) << "joint " << j + 1;
    EXPECT_NEAR(status.q_ref[j], s0.position[j], std::abs(s0.velocity[j]) / kp + 1e-9) << "joint " << j + 1;
  }
  // A restart is one controller, not two: no conflict, no lost commands.
  const auto& plant = arm.listener().plantStatus();
  EXPECT_EQ(plant.command_conflicts, 0);
  EXPECT_EQ(plant.commands_lost, 0);
  EXPECT_EQ(plant.command_link, "active");

  // 4. Normal operation: a new target is reached.
  EXPECT_TRUE(reachedJointTarget(arm, kNewTarget)) << arm.diagnostics();
  EXPECT_TRUE(arm.plant().running());
}

TEST(FaultInjection, StoppedPlantMakesTheControllerFaultStaleAndResumeItsMove) {
  ArmSystem arm("stop-plant", 7841);
  const auto& ch = arm.channels();
  MessageRecorder recorder(arm.url(), {ch.command});
  arm.startPlant(/*lockstep=*/true);
  arm.startController();
  const int64_t old_target = arm.sendJointTarget(kFarTarget);
  ASSERT_TRUE(arm.waitFor([&] { return arm.listener().hasState() && arm.listener().state().position[1] > 0.1; }))
      << arm.diagnostics();

  arm.plant().signal(SIGSTOP);
  const int64_t stopped_ns = monotonicNs();
  // Only bad states from now on: they must not count as fresh (and they get no answer).
  arm::joint_state_t bad = arm.listener().state();
  bad.seq += 1;
  bad.position[0] = std::numeric_limits<double>::quiet_NaN();
  std::vector<uint8_t> bad_bytes(static_cast<size_t>(bad.getEncodedSize()));
  bad.encode(bad_bytes.data(), 0, static_cast<int>(bad_bytes.size()));
  const int64_t nan_before = arm.listener().status().dropped_non_finite;
  const auto publishing_bad = [&] {
    arm.publishRaw(ch.state, bad_bytes);
    return arm.listener().status().mode == "fault";
  };
  ASSERT_TRUE(arm.waitFor(publishing_bad, 10s)) << arm.diagnostics();
  const auto fault = arm.listener().status();
  EXPECT_EQ(fault.message.rfind("stale state:", 0), 0u) << fault.message;
  EXPECT_GE(fault.state_timeouts, 1);
  recorder.start();
  while (monotonicNs() - stopped_ns < 500'000'000) {
    arm.publishRaw(ch.state, bad_bytes);
    pause(arm, 5ms);
  }
  recorder.stop();
  EXPECT_GT(arm.listener().status().dropped_non_finite, nan_before);
  EXPECT_EQ(arm.listener().status().mode, "fault");
  EXPECT_EQ(arm.listener().status().commands_sent, fault.commands_sent) << "no command while the state is stale";
  EXPECT_TRUE(recorder.entries().empty()) << recorder.entries().size() << " commands sent while the state was stale";

  arm.plant().signal(SIGCONT);
  ASSERT_TRUE(arm.waitFor([&] { return arm.listener().status().mode != "fault"; }, 10s)) << arm.diagnostics();
  const auto fresh = arm.listener().status();
  // Fresh states again: the unfinished move resumes on a new trajectory from the measured pose.
  EXPECT_EQ(fresh.mode, "moving") << fresh.message;
  EXPECT_EQ(fresh.target_utime, old_target) << "the target survives a stale fault";
  EXPECT_NE(fresh.message.find("fresh"), std::string::npos) << fresh.message;
  EXPECT_TRUE(arm.waitFor([&] { return arm.targetSettled(old_target); })) << arm.diagnostics();
  EXPECT_EQ(arm.listener().status().mode, "holding");
  EXPECT_TRUE(reachedJointTarget(arm, kNewTarget)) << arm.diagnostics();
  EXPECT_TRUE(arm.controller().running());
}

TEST(FaultInjection, StoppedControllerTimesOutThePlantAndBothResume) {
  ArmSystem arm("stop-controller", 7842);
  arm.startPlant(/*lockstep=*/true);
  arm.startController();
  const int64_t old_target = arm.sendJointTarget(kFarTarget);
  ASSERT_TRUE(arm.waitFor([&] { return arm.listener().hasState() && arm.listener().state().position[1] > 0.1; }))
      << arm.diagnostics();
  const int64_t timeouts_before = arm.listener().plantStatus().command_timeouts;

  arm.controller().signal(SIGSTOP);
  const int64_t stopped_ns = monotonicNs();
  ASSERT_TRUE(arm.waitFor([&] { return arm.listener().plantStatus().command_link == "timeout"; }))
      << arm.diagnostics();
  EXPECT_GT(arm.listener().plantStatus().command_timeouts, timeouts_before);
  while (monotonicNs() - stopped_ns < 500'000'000) pause(arm, 10ms);
  arm.controller().signal(SIGCONT);
  ASSERT_TRUE(arm.waitFor([&] { return arm.listener().plantStatus().command_link == "active"; }))
      << arm.diagnostics();

  // The controller heard no ARM_STATE for half a second: that is stale, whatever the reason. On fresh
  // states it resumes its move from where the arm now is, and finishes it.
  EXPECT_TRUE(arm.waitFor([&] { return arm.listener().status().state_timeouts >= 1; }, 5s)) << arm.diagnostics();
  EXPECT_TRUE(arm.waitFor([&] { return arm.targetSettled(old_target); })) << arm.diagnostics();
  EXPECT_EQ(arm.listener().status().mode, "holding");
  EXPECT_EQ(arm.listener().status().target_utime, old_target);
  EXPECT_TRUE(reachedJointTarget(arm, kNewTarget)) << arm.diagnostics();
  EXPECT_TRUE(arm.plant().running());
}

// Two controllers at once. The plant must brake and stay braked until every controller is silent.
void runTwoControllers(bool lockstep, int port) {
  ArmSystem arm(lockstep ? "two-controllers-lockstep" : "two-controllers", port);
  const auto& ch = arm.channels();
  MessageRecorder recorder(arm.url(), {ch.state, ch.plant_status});
  arm.startPlant(lockstep);
  arm.startController();
  arm.sendJointTarget(kFarTarget);
  ASSERT_TRUE(arm.waitFor([&] { return arm.listener().hasState() && arm.listener().state().position[1] > 0.1; }))
      << arm.diagnostics();
  ASSERT_EQ(arm.listener().plantStatus().command_conflicts, 0);

  auto second = arm.startExtraController("second-controller");
  ASSERT_TRUE(arm.waitFor([&] { return arm.listener().plantStatus().command_link == "conflict"; }))
      << arm.diagnostics() << "--- second controller ---\n" << second->log();
  EXPECT_GE(arm.listener().plantStatus().command_conflicts, 1);
  EXPECT_NE(arm.listener().plantStatus().message.find("controller"), std::string::npos)
      << arm.listener().plantStatus().message;
  recorder.start();
  // Both keep sending: the plant stays in conflict. Then one stops: still conflict while the other talks.
  pause(arm, 500ms);
  EXPECT_EQ(arm.listener().plantStatus().command_link, "conflict");
  second->signal(SIGTERM);
  EXPECT_EQ(second->wait(10s), 0);
  pause(arm, 500ms);
  EXPECT_EQ(arm.listener().plantStatus().command_link, "conflict") << "one controller still talks";
  recorder.stop();
  EXPECT_EQ(arm.listener().plantStatus().command_conflicts, 1) << "the conflict was left while controllers still talked";

  // Meanwhile the brakes held the arm: every state the plant published in conflict is still, with no
  // torque and no command applied. The plant publishes its status at once when the link changes, on the
  // socket it publishes its states on, so the recorder sees both in the order they were sent.
  // Only states after the first plant status in the recording count: the recorder may still take in states
  // that were on their way before the conflict began.
  std::string link = "unknown";
  std::optional<arm::joint_state_t> reference;
  int braked = 0;
  for (const auto& e : recorder.entries()) {
    if (e.channel == ch.plant_status) {
      if (const auto p = decodeEntry<arm::plant_status_t>(e)) link = p->command_link;
      continue;
    }
    const auto state = decodeEntry<arm::joint_state_t>(e);
    if (!state || link != "conflict") continue;
    const auto& s = *state;
    if (!reference) reference = s;
    for (size_t j = 0; j < 3; ++j) {
      EXPECT_EQ(s.position[j], reference->position[j]) << "state " << s.seq << ", joint " << j + 1;
      EXPECT_EQ(s.velocity[j], 0.0) << "state " << s.seq;
      EXPECT_EQ(s.torque[j], 0.0) << "state " << s.seq;
    }
    EXPECT_EQ(s.command_seq, -1) << "state " << s.seq;
    ++braked;
  }
  EXPECT_GE(braked, 20) << "too few states recorded during the conflict";

  // All controllers stopped: after the command timeout the plant waits for a fresh controller.
  arm.stopController(SIGTERM);
  ASSERT_TRUE(arm.waitFor([&] { return arm.listener().plantStatus().command_link == "waiting"; }))
      << arm.diagnostics();
  arm.startController();
  ASSERT_TRUE(arm.waitFor([&] { return arm.listener().plantStatus().command_link == "active"; }))
      << arm.diagnostics();
  EXPECT_TRUE(reachedJointTarget(arm, kNewTarget)) << arm.diagnostics();
  EXPECT_TRUE(arm.plant().running());
}

TEST(FaultInjection, TwoControllersMakeTheFreeRunningPlantBrakeUntilBothStop) { runTwoControllers(false, 7843); }

TEST(FaultInjection, TwoControllersMakeTheLockstepPlantBrakeUntilBothStop) { runTwoControllers(true, 7844); }

}  // namespace
}  // namespace arm::test
