#include "controller_node.hpp"

#include <spdlog/spdlog.h>

#include <algorithm>
#include <cmath>

#include "arm_lcm/message_conversions.hpp"
#include "arm_lcm/status_checks.hpp"
#include "arm_loop/clock.hpp"
#include "arm_loop/event_loop.hpp"
#include "arm_loop/latency_report.hpp"
#include "fallback_check.hpp"

namespace arm {

ControllerNode::ControllerNode(const SystemConfig& config, LcmBus& bus, const ClockSource& clock)
    : config_(config),
      channels_(Channels::withPrefix(config.lcm.channel_prefix)),
      bus_(bus),
      clock_(clock),
      controller_(motionControllerConfig(config)),
      reflexes_(config.controller.reflexes, motionControllerConfig(config), toleratedDelayTicks(config)),
      intake_(channels_, controller_, drops_),
      motion_(channels_, controller_, intake_, reflexes_, drops_),
      status_(config, channels_, bus, clock_,
              {controller_, intake_, motion_, reflexes_, drops_, handler_latency_, counters_}),
      command_publisher_(bus, channels_.command) {
  sizeForTheArm(command_msg_);
  state_msg_.position.reserve(kNumJoints);
  // Every state is checked, so that a flood of bad ones cannot hide a good one; the newest good one is
  // answered once the waiting messages are taken in.
  bus_.subscribe(channels_.state, [this](const uint8_t* d, size_t n, int64_t) { onState(d, n); },
                 LcmBus::Delivery::Each);
  // The newest target or program of a wake-up is taken (a program is planned whole: one per wake-up at most),
  // after every motion command of that wake-up; what arrived before a stop is refused.
  bus_.subscribe(channels_.pose_target,
                 [this](const uint8_t* d, size_t n, int64_t t) { onTarget(TargetKind::Pose, d, n, t); });
  bus_.subscribe(channels_.joint_target,
                 [this](const uint8_t* d, size_t n, int64_t t) { onTarget(TargetKind::Joint, d, n, t); });
  bus_.subscribe(channels_.program,
                 [this](const uint8_t* d, size_t n, int64_t t) { onTarget(TargetKind::Program, d, n, t); });
  bus_.subscribe(channels_.excitation,
                 [this](const uint8_t* d, size_t n, int64_t t) { onTarget(TargetKind::Excitation, d, n, t); });
  // Every motion command is taken in: garbage on the channel must not hide a stop behind it.
  bus_.subscribe(channels_.motion, [this](const uint8_t* d, size_t n, int64_t t) { onMotion(d, n, t); },
                 LcmBus::Delivery::Each);
}

int ControllerNode::handleLcm(int64_t now_ns, int max_messages) {
  lcm_now_ns_ = now_ns;
  intake_.startWake();
  const int handled = bus_.handleReady(max_messages);
  answerWakeUp();  // also what another node's handleLcm() took in for this one, on a bus they share
  return handled;
}

void ControllerNode::answerWakeUp() {
  // Guarded as the handlers are: nothing the answer throws ends the process.
  bus_.guarded(channels_.state.c_str(), [this] {
    answerNewestState();
    if (motion_.ackDue()) publishStatus(lcm_now_ns_);  // the motion commands of this wake-up, answered at once
  });
}

void ControllerNode::onState(const uint8_t* data, size_t size) {
  const int64_t now = lcm_now_ns_;
  if (const auto reason = decodeAndCheck(incoming_state_, data, size)) return drops_.drop(channels_.state, *reason, now);
  const int64_t previous_seq = state_order_.lastSeq();
  const StreamOrder::Verdict order = state_order_.next(incoming_state_.seq, incoming_state_.utime);
  if (order == StreamOrder::Verdict::OutOfOrder) return drops_.drop(channels_.state, DropReason::NotIncreasing, now);
  if (order == StreamOrder::Verdict::New && previous_seq >= 0) {
    counters_.states_lost += incoming_state_.seq - previous_seq - 1;
  }
  std::swap(state_msg_, incoming_state_);  // swaps the arrays: nothing allocates
  state_pending_ = true;
  state_is_new_ = state_is_new_ || order == StreamOrder::Verdict::New;
  ++counters_.states_received;
  state_deadline_.arm(now);
  if (state_stale_) {
    state_stale_ = false;
    status_.noteStateFreshAgain((now - stale_since_ns_) / 1'000'000);
    spdlog::info("{}", status_.words());
  }
}

void ControllerNode::onTarget(TargetKind kind, const uint8_t* data, size_t size, int64_t recv_utime) {
  answerTarget(intake_.take(kind, data, size, recv_utime, lcm_now_ns_, state_stale_, latchedReflex()));
}

void ControllerNode::answerTarget(TargetIntake::Outcome outcome) {
  if (outcome == TargetIntake::Outcome::Nothing) return;
  if (outcome == TargetIntake::Outcome::Decided) {
    if (intake_.pauseDue()) motion_.pauseAfterTarget();
    status_.noteDecision(intake_.decision(), lcm_now_ns_);
  }
  publishStatus(lcm_now_ns_);  // a repeat is answered again
}

void ControllerNode::onMotion(const uint8_t* data, size_t size, int64_t recv_utime) {
  if (motion_.take(data, size, recv_utime, lcm_now_ns_) != MotionCommands::Outcome::Taken) return;
  // The status names one command: the one before this, taken in this wake-up, is answered first.
  if (motion_.answerFirst()) publishStatus(lcm_now_ns_);
  motion_.commit(lcm_now_ns_);
  if (motion_.changesMessage()) status_.noteWords(motion_.reply());
  status_.noteMotionCommand();
}

void ControllerNode::answerNewestState() {
  if (!state_pending_) return;
  state_pending_ = false;
  const bool is_new = state_is_new_;
  state_is_new_ = false;
  // A repeated sample (the plant resending in lockstep) gets the same answer again.
  if (is_new || counters_.commands_sent == 0) {
    ObservedState state;
    state.position_rad = toJointVector(state_msg_.position);
    state.velocity_rad_s = toJointVector(state_msg_.velocity);
    state.torque_Nm = toJointVector(state_msg_.torque);
    state.seq = state_msg_.seq;
    state.command_seq = state_msg_.command_seq;
    state.reflex_hold = state_msg_.reflex_hold;
    state.utime = state_msg_.utime;
    if (reflexes_.tick(controller_, state, is_new, static_cast<double>(state_msg_.utime) * 1e-6) !=
        ReflexGuard::Event::None) {
      onReflex();
    }
    command_msg_.utime = clock_.utimeAt(lcm_now_ns_);
    command_msg_.seq = command_seq_++;
    command_msg_.state_seq = state_msg_.seq;
    fill(command_msg_, reflexes_.command(controller_));
    reflexes_.sent(command_msg_.seq, command_msg_.state_seq);
    status_.noteMotionProgress();
  }
  if (command_publisher_.publish(command_msg_)) ++counters_.commands_sent;
  handler_latency_.record(clock_.nowNs() - lcm_now_ns_);  // from the wake-up that took the state in
  if (intake_.hasDeferred()) {
    answerTarget(intake_.replayDeferred(lcm_now_ns_));
    if (intake_.deferredPauseDue()) controller_.pause();
  }
  if (status_.changed(lcm_now_ns_)) publishStatus(lcm_now_ns_);
  publishStatusIfDue(lcm_now_ns_, 0);
}

void ControllerNode::onReflex() {
  intake_.forgetDeferred();
  status_.noteReflex();
  const size_t length = describeReflex(reflexes_, reflex_text_.data(), reflex_text_.size());
  const ReflexResult& r = reflexes_.result();
  // One line with everything needed afterwards; the log is asynchronous and the line's arguments fit its buffer.
  spdlog::error("{} (state seq {}, utime {}; external torque {:.3f} {:.3f} {:.3f} N m)",
                std::string_view(reflex_text_.data(), length), state_msg_.seq, state_msg_.utime,
                r.external_torque_Nm[0], r.external_torque_Nm[1], r.external_torque_Nm[2]);
  publishStatus(lcm_now_ns_);  // at once, not at the next periodic status
}

void ControllerNode::publishStatusIfDue(int64_t now_ns, int64_t late_ns) {
  if (status_period_ns_ == 0 || now_ns < next_status_ns_ + late_ns) return;
  publishStatus(now_ns);
  while (next_status_ns_ <= now_ns) next_status_ns_ += status_period_ns_;  // absolute deadlines: no drift
}

void ControllerNode::publishStatus(int64_t now_ns) {
  motion_.answered();
  status_.publish(now_ns);
}

int ControllerNode::checkStateFresh(int64_t now_ns) {
  if (!state_deadline_.armed() || state_stale_) return -1;
  if (!state_deadline_.expired(now_ns)) return static_cast<int>(state_deadline_.remaining(now_ns) / 1'000'000) + 1;
  state_stale_ = true;
  stale_since_ns_ = state_deadline_.armedAtNs();
  ++counters_.state_timeouts;
  state_order_.reset();  // a plant started again counts its seq from 0
  intake_.forgetDeferred();
  controller_.enterFault();
  status_.noteStateStale((now_ns - stale_since_ns_) / 1'000'000);
  spdlog::error("{}", status_.words());
  publishStatus(now_ns);
  return -1;
}

void ControllerNode::startStatusSchedule(int64_t now_ns) {
  status_period_ns_ = static_cast<int64_t>(std::llround(1e9 / config_.controller.status_rate_hz));
  next_status_ns_ = now_ns;
}

int ControllerNode::onWake(int64_t now_ns) {
  // Before the states that woke it: a stopped controller sees its own silence first. A status waits a loop
  // period past due for a state to send it after; no timer of its own wakes the loop.
  const int fresh_ms = checkStateFresh(now_ns);
  const auto late_ns = static_cast<int64_t>(std::llround(config_.loop.period_s() * 1e9));
  publishStatusIfDue(now_ns, late_ns);
  const int status_ms = static_cast<int>((next_status_ns_ + late_ns - now_ns + 999'999) / 1'000'000);
  return fresh_ms < 0 ? status_ms : std::min(fresh_ms, status_ms);
}

int ControllerNode::run(int stop_fd) {
  startStatusSchedule(clock_.nowNs());
  spdlog::info("arm-controller: listening on {}, commanding on {}", channels_.state, channels_.command);
  EventLoop loop(clock_);
  // Each wake-up: the freshness check and a status that is due, then the messages waiting, the newest state's
  // answer and the statuses it calls for. In its own loop a fresh state is answered at once.
  loop.onWake([this](int64_t now) { return onWake(now); });
  bus_.setCatchUpAge(config_.loop.catchUpAgeUs());
  loop.watch(bus_, [this](int64_t now) { handleLcm(now); });
  const int status = loop.run(stop_fd);
  spdlog::info("arm-controller: stopping; {} states received, {} commands sent, {} targets accepted, {} rejected, "
               "{} messages dropped, {} states lost, {} state timeouts, {} handler failures",
               counters_.states_received, counters_.commands_sent, intake_.accepted(), intake_.rejected(),
               drops_.counters().total(), counters_.states_lost, counters_.state_timeouts, bus_.handlerFailures());
  spdlog::info("arm-controller: state to command {}", describeLatency(handler_latency_));
  return status;
}

}  // namespace arm
