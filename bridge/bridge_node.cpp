#include "bridge_node.hpp"

#include <spdlog/spdlog.h>

#include <cmath>

#include "arm_can/can_errors.hpp"
#include "arm_lcm/message_conversions.hpp"
#include "arm_lcm/status_checks.hpp"
#include "arm_loop/clock.hpp"
#include "arm_loop/event_loop.hpp"
#include "arm_loop/latency_report.hpp"
#include "arm_loop/periodic_timer.hpp"

namespace arm {
namespace {

constexpr int kMaxFramesPerWake = 256;

CommandGateConfig gateConfig(const SystemConfig& config) {
  CommandGateConfig gate;
  gate.silence_ns = msToNs(config.bridge.command_timeout_ms);
  gate.conflict_window_ns = msToNs(config.safety.conflict_window_ms);
  // The answer to the newest state, and when the controller answers late the newest answer there is, once a state:
  // two rounds in a period at most, where every older answer would flood the bus. Without the late answer the drives
  // would keep an ever older torque while the host is slow: the loop delay the controller's loop_delay reflex measures.
  gate.newest_state_only = true;
  gate.late_answer_once_per_state = true;
  gate.guard_foreign_sessions = true;
  for (int i = 0; i < kNumJoints; ++i) gate.torque_limit_Nm[i] = can::axisMapping(config.can, i).torque_limit_Nm;
  gate.joint_limits = config.limits;
  gate.on_limit = config.safety.on_limit;
  return gate;
}

ArmingSupervisor::Config armingConfig(const SystemConfig& config) {
  ArmingSupervisor::Config arming;
  arming.startup_timeout_ns = msToNs(config.bridge.startup_timeout_ms);
  return arming;
}

}  // namespace

BridgeNode::BridgeNode(const SystemConfig& config, LcmBus& bus, can::CanBus& can,
                       std::unique_ptr<can::MotorProtocol> protocol, can::CandumpLog* can_log, const ClockSource& clock)
    : config_(config),
      channels_(Channels::withPrefix(config.lcm.channel_prefix)),
      bus_(bus),
      protocol_(std::move(protocol)),
      clock_(clock),
      state_publisher_(bus, channels_.state),
      status_publisher_(bus, channels_.bridge_status, kMaxStatusBytes),
      drive_torque_(bus, channels_.drive_torque),
      axes_(config.bridge, config.can, *protocol_),
      own_hold_(config),
      link_(can, can_log, clock_, config.can.interface, config.can.bitrate_bps),
      arming_(armingConfig(config)),
      bring_up_(*protocol_, axes_, link_),
      gate_(gateConfig(config)),
      period_ns_(std::llround(config.loop.period_s() * 1e9)),
      answer_wait_ns_(msToNs(config.bridge.answer_wait_ms)),
      round_trip_(static_cast<int64_t>(std::llround(config.loop.period_s() * 1e9))) {
  sizeForTheArm(state_msg_);
  sizeForTheArm(command_msg_);  // decoding into it then allocates nothing
  reserveStatus();
  // Every command is checked in order: a flood of bad ones cannot hide the controller's answer.
  bus_.subscribe(channels_.command, [this](const uint8_t* d, size_t n, int64_t) { onCommand(d, n); },
                 LcmBus::Delivery::Each);
  bus_.subscribe(channels_.bridge_command, [this](const uint8_t* d, size_t n, int64_t) { onBridgeCommand(d, n); });
}

void BridgeNode::setState(BridgeState state, const std::string& note, int64_t now_ns) {
  showChange(arming_.set(state, note), now_ns);
}

void BridgeNode::showChange(bool changed, int64_t now_ns) {
  if (!changed) return;
  message_ = arming_.showsFault() ? faultText(arming_.fault(), {axes_, config_.can.interface, channels_.command})
                                  : arming_.note();
  const BridgeState state = arming_.state();
  if (state == BridgeState::Fault) {
    spdlog::error("bridge {}: {}", toString(state), message_);
  } else {
    spdlog::info("bridge {}: {}", toString(state), message_);
  }
  publishStatus(now_ns);
}

void BridgeNode::sendArmFrames(int64_t now_ns, bool only_open_loop) {
  can::CanFrame frames[can::kMaxFramesPerStep];
  for (int i = 0; i < kNumJoints; ++i) {
    const AxisStatus& axis = axes_.axis(i);
    if (only_open_loop && axis.closed_loop) continue;
    const int n = protocol_->armFrames(axis.mapping.node_id, frames);
    for (int k = 0; k < n; ++k) send(frames[k], now_ns);
    axes_.armFramesSent(i);
  }
}

void BridgeNode::start(int64_t now_ns) {
  own_hold_.reset();
  axes_.restartArming();
  sendArmFrames(now_ns, /*only_open_loop=*/false);
  showChange(arming_.startArming(now_ns, "putting every axis into closed-loop torque control"), now_ns);
}

void BridgeNode::sendEveryAxisIdle(int64_t now_ns) {
  can::CanFrame frames[can::kMaxFramesPerStep];
  for (int i = 0; i < kNumJoints; ++i) {
    AxisStatus& axis = axes_.axis(i);
    const int n = protocol_->disarmFrames(axis.mapping.node_id, frames);
    for (int k = 0; k < n; ++k) send(frames[k], now_ns);
    axes_.disarmFramesSent(i);
    axis.commanded_torque_Nm = 0.0;
  }
  applied_command_seq_ = -1;
  own_hold_.reset();  // the drives are idle: nothing holds them
}

void BridgeNode::fault(int64_t now_ns, const Fault& why) {
  if (arming_.faulted()) return;  // the first cause is the one to fix
  sendEveryAxisIdle(now_ns);
  showChange(arming_.latch(why), now_ns);
}

can::MotorCommand BridgeNode::motorCommand(int i, const ActuatorCommand& c, const char** cut) const {
  const can::AxisMapping& m = axes_.axis(i).mapping;
  can::MotorCommand out;
  out.torque_Nm = can::motorTorque(m, c.torque_Nm[i]);
  if (c.hasImpedance(i)) {  // the reference of a pure torque means nothing: it stays 0
    out.position_turns = can::motorTurns(m, c.position_ref_rad[i]);
    out.velocity_turns_s = can::motorVelocity(m, c.velocity_ref_rad_s[i]);
    out.stiffness_Nm_turn = can::motorGain(m, c.stiffness_Nm_rad[i]);
    out.damping_Nm_s_turn = can::motorGain(m, c.damping_Nm_s_rad[i]);
  }
  const char* fitted = protocol_->fitToRange(m.node_id, out);
  if (cut != nullptr) *cut = fitted;
  return out;
}

const char* BridgeNode::beyondDriveRange(const ActuatorCommand& command) const {
  for (int i = 0; i < kNumJoints; ++i) {
    const char* cut = nullptr;
    motorCommand(i, command, &cut);
    if (cut != nullptr) return cut;
  }
  return nullptr;
}

const char* BridgeNode::unexpressible(const ActuatorCommand& command) const {
  for (int i = 0; i < kNumJoints; ++i) {
    if (const char* why = protocol_->cannotExpress(axes_.axis(i).mapping.node_id, motorCommand(i, command))) return why;
  }
  return nullptr;
}

void BridgeNode::sendCommands(int64_t now_ns, bool zero) {
  static const ActuatorCommand kZero;
  sendCommand(now_ns, zero ? kZero : command_, zero ? -1 : command_seq_);
}

void BridgeNode::sendCommand(int64_t now_ns, const ActuatorCommand& command, int64_t seq) {
  can::CanFrame frames[can::kMaxFramesPerStep];
  // What the drives give at the measured state, impedance included: the state's torque when a drive does not say.
  const JointVector effort = command.hasImpedance() ? command.effortAt(axes_.positions_rad(), axes_.velocities_rad_s())
                                                    : command.torque_Nm;
  for (int i = 0; i < kNumJoints; ++i) {
    AxisStatus& axis = axes_.axis(i);
    axis.commanded_torque_Nm = effort[i];
    const int n = protocol_->commandFrames(axis.mapping.node_id, motorCommand(i, command), frames);
    bool all_sent = true;
    for (int k = 0; k < n; ++k) all_sent = send(frames[k], now_ns) && all_sent;
    if (!all_sent) protocol_->frameLost(axis.mapping.node_id);
  }
  applied_command_seq_ = seq;
  sent_state_seq_ = seq >= 0 ? command_state_seq_ : -1;
}

void BridgeNode::sendRound(int64_t now_ns) {
  // A poll resends the command the drives had, checked again at the newest state; once it is older than the
  // command timeout, zero (every answer late: the controller is as good as silent).
  // The guard works on a copy: command_ stays what the controller sent, so gains scaled for one state do not
  // shrink again at the next poll.
  const bool stale = !command_applied_.armed() || command_applied_.expired(now_ns);
  if (stale || !command_.hasImpedance()) {
    sendCommands(now_ns, /*zero=*/stale);
  } else {
    sendCommand(now_ns, gate_.guard(command_, axes_.positions_rad(), axes_.velocities_rad_s()), command_seq_);
  }
  last_round_ns_ = now_ns;
  command_unsent_ = false;
}

void BridgeNode::checkAxes(int64_t now_ns) {
  if (!arming_.active()) return;
  const Fault why = axes_.fault(arming_.state() == BridgeState::Armed, now_ns);
  if (why.code != FaultCode::None) return fault(now_ns, why);
  if (arming_.state() != BridgeState::Arming) return;
  if (axes_.allArmed(now_ns)) return setState(BridgeState::Armed, "every axis in closed-loop torque control", now_ns);
  if (arming_.armingTimedOut(now_ns)) {
    return fault(now_ns, axes_.armingTimeout(static_cast<int>(config_.bridge.startup_timeout_ms), now_ns));
  }
  if (arming_.rearmDue(now_ns)) sendArmFrames(now_ns, /*only_open_loop=*/true);
}

void BridgeNode::checkCanLink(int64_t now_ns) {
  const LinkCheck link = link_.check(now_ns);
  // Refused while the link is down: the drives' own watchdogs stop them.
  if (link.went_down) sendEveryAxisIdle(now_ns);
  if (link.down_error) {
    Fault down;
    down.code = FaultCode::CanDown;
    down.value = link_.downError();
    showChange(arming_.replace(down), now_ns);
  }
  if (link.came_up) {
    sendEveryAxisIdle(now_ns);  // now they get through
    Fault up;
    up.code = FaultCode::CanUpAgain;
    up.value = link_.downtimeNs();
    showChange(arming_.replace(up), now_ns);
  }
}

void BridgeNode::onTick(int64_t now_ns) {
  checkCanLink(now_ns);
  finishBringUp(now_ns);
  updateGate(now_ns);
  checkAxes(now_ns);
  const BridgeState state = arming_.state();
  if (state == BridgeState::Arming) {
    // Zero torque to every axis while arming: it feeds the watchdogs of the axes already in closed loop, which
    // would otherwise expire (WATCHDOG_TIMER_EXPIRED) while another node is still arming or not answering.
    sendCommands(now_ns, /*zero=*/true);
  } else if (state == BridgeState::Armed) {
    // Silence of the followed controller since this arming counts: one heard before it does not disarm the
    // bridge at once, and commands refused (a foreign session, two controllers) do not keep it armed.
    const int64_t heard = followed_.armedAtNs();
    const bool follow = gate_.tickAction() == GateAction::Apply && heard >= arming_.armingStartedNs();
    // Answers that all come late keep the link alive but apply nothing: the last one applied ages out.
    const bool stale = !command_applied_.armed() || command_applied_.expired(now_ns);
    if (heard >= arming_.armingStartedNs() && followed_.expired(now_ns)) {
      disarm(now_ns, "no ARM_COMMAND for more than " + std::to_string(static_cast<int>(config_.bridge.idle_timeout_ms)) +
                         " ms: every axis sent to IDLE. Re-arm with: armctl bridge arm");
    } else if (own_hold_.holding()) {
      // The drives hold by themselves; the frames only feed their watchdogs (and poll drives that only answer).
      if (!axes_.answersOnly() || now_ns - last_round_ns_ >= period_ns_) sendHold(now_ns);
    } else if (!follow || (stale && !axes_.answersOnly())) {
      sendCommands(now_ns, /*zero=*/true);  // also feeds the drives' watchdogs
    } else if (axes_.answersOnly() && (command_unsent_ || now_ns - last_round_ns_ >= period_ns_ + answer_wait_ns_)) {
      sendRound(now_ns);  // the answer held back to keep the period, or a poll: the controller is late
    }
  } else if (axes_.answersOnly()) {
    sendCommands(now_ns, /*zero=*/true);  // disarmed or faulted, still polled: a zero command moves nothing
  }
}

void BridgeNode::updateGate(int64_t now_ns) {
  if (!gate_.update(now_ns)) return;
  if (gate_.previousState() == LinkState::Guarded) {
    spdlog::info("{} silent: the session that started before the bridge is over", channels_.command);
  }
  if (arming_.armingDeferred() && gate_.state() == LinkState::Waiting) clearErrorsAndStart(now_ns);
}

void BridgeNode::onCommand(const uint8_t* data, size_t size) {
  const int64_t now = lcm_now_ns_;
  if (const auto reason = decodeAndCheck(command_msg_, data, size)) return drops_.drop(channels_.command, *reason, now);
  round_trip_.commandArrived(command_msg_.state_seq, now);
  const GateDecision d = gate_.onCommand(command_msg_.seq, command_msg_.state_seq, toActuatorCommand(command_msg_),
                                         axes_.positions_rad(), axes_.velocities_rad_s(), now);
  if (d.link_changed && gate_.state() == LinkState::Guarded) {
    spdlog::warn("{} already carries commands from a controller session that started before the bridge (they answer "
                 "state {} of {} published): not following it", channels_.command, command_msg_.state_seq, seq_);
    publishStatus(now);
  }
  if (d.reason == GateReason::Conflict) {
    Fault conflict;
    conflict.code = FaultCode::ControllerConflict;
    return fault(now, conflict);
  }
  if (d.action == GateAction::Apply || d.reason == GateReason::Late) followed_.arm(now);
  if (d.action != GateAction::Apply) return;
  if (const char* why = unexpressible(d.command)) {
    link_.countUnexpressible();
    command_ = ActuatorCommand{};  // refused whole: zero torque, never part of it
    command_seq_ = -1;             // and the state says no command is followed
    command_state_seq_ = -1;
    int64_t suppressed = 0;
    if (unexpressible_warnings_.allow(now, suppressed)) {
      spdlog::warn("{} command refused, zero torque sent instead: {} ({} more since the last warning)",
                   protocol_->name(), why, suppressed);
    }
  } else {
    if (const char* cut = beyondDriveRange(d.command)) {
      link_.countFitted();
      int64_t suppressed = 0;
      if (fitted_warnings_.allow(now, suppressed)) {
        spdlog::warn("{} command cut to the drive's range: {} ({} more since the last warning)", protocol_->name(),
                     cut, suppressed);
      }
    }
    command_ = d.command;
    command_seq_ = command_msg_.seq;
    command_state_seq_ = command_msg_.state_seq;
    command_applied_.arm(now);
  }
  // Held, the commands are only watched for coming on time again.
  if (arming_.state() != BridgeState::Armed || own_hold_.holding()) return;
  if (!axes_.answersOnly()) return sendCommands(now, /*zero=*/false);
  // Its answers make the next state: at once if a period has passed since the last round, else at the next tick.
  command_unsent_ = true;
  if (now - last_round_ns_ >= period_ns_) sendRound(now);
}

void BridgeNode::onFrame(const can::CanFrame& frame, int64_t received_ns, int64_t now_ns) {
  if (frame.error) {
    link_.errorFrame(frame, now_ns);
    if (!can::isBusOff(frame)) return;
    Fault bus_off;
    bus_off.code = FaultCode::BusOff;
    bus_off.frame = frame;
    return fault(now_ns, bus_off);
  }
  can::DriveFeedback feedback;
  const can::DecodeResult result = protocol_->decode(frame, feedback);
  if (result == can::DecodeResult::NotOurs) return;
  bring_up_.heard(feedback.node_id);
  if (result == can::DecodeResult::Malformed) {
    if (axes_.find(feedback.node_id) == nullptr) return;
    return link_.malformedFrame(frame, feedback.node_id, now_ns);
  }
  if (!axes_.onFeedback(feedback, now_ns)) return;  // a node that is none of our axes
  if (feedback.kind == can::DriveFeedback::Kind::Torque) {
    const int joint = axes_.jointOf(feedback.node_id);
    // Stamped as the states are (publishStateIfComplete), after the last of them.
    drive_torque_.send(joint, axes_.axis(joint).mapping, feedback, clock_.utimeAt(received_ns), seq_ - 1);
  }
}

void BridgeNode::receiveFrames(int64_t now_ns) {
  can::CanFrame frame;
  int64_t received_ns = 0;
  for (int n = 0; n < kMaxFramesPerWake && link_.receive(frame, received_ns, now_ns); ++n) {
    onFrame(frame, received_ns, now_ns);
    publishStateIfComplete(now_ns, received_ns);
  }
  checkCanLink(now_ns);
}

void BridgeNode::handleLcm(int64_t now_ns) {
  lcm_now_ns_ = now_ns;
  bus_.handleReady();
}

int BridgeNode::run(int stop_fd, bool arm_on_start) {
  PeriodicTimer tick_timer(static_cast<int64_t>(std::llround(config_.loop.period_s() * 1e9)), &tick_jitter_);
  PeriodicTimer status_timer(static_cast<int64_t>(std::llround(1e9 / config_.bridge.status_rate_hz)));
  spdlog::info("arm-bridge: {} on {} at {:.0f} bit/s, nodes {}, {}, {}; {} Hz on {} / {}", protocol_->name(),
               config_.can.interface, config_.can.bitrate_bps, axes_.axis(0).mapping.node_id,
               axes_.axis(1).mapping.node_id, axes_.axis(2).mapping.node_id, config_.loop.rate_hz, channels_.state,
               channels_.command);
  if (arm_on_start) {
    arm(clock_.nowNs());
  } else {
    setState(BridgeState::Idle, "disarmed at start: arm every axis with: armctl bridge arm", clock_.nowNs());
  }
  EventLoop loop(clock_);
  loop.watch(link_.fd(), [this](int64_t now) { receiveFrames(now); });
  // Its CAN tick sends the newest command: every command waiting is taken in first (the bus's catch-up age 0).
  loop.watch(bus_, [this](int64_t now) { handleLcm(now); });
  loop.every(tick_timer, [this](uint64_t, int64_t now) { onTick(now); });
  loop.every(status_timer, [this](uint64_t, int64_t now) { publishStatus(now); });
  const int status = loop.run(stop_fd);
  disarm(clock_.nowNs(), "arm-bridge stopped");
  if (can::CandumpLog* log = link_.log(); log != nullptr) {
    log->flush();
    if (log->dropped() > 0) spdlog::warn("--can-log: {} frames dropped from the log (its disk fell behind)", log->dropped());
  }
  spdlog::info("arm-bridge: stopping; {} frames sent, {} received, {} send failures, {} error frames, {} states, "
               "{} torque reports, {} commands, {} handler failures", link_.counters().frames_sent,
               link_.counters().frames_received, link_.counters().send_failures, link_.counters().error_frames,
               states_published_, drive_torque_.published(), gate_.counters().received, bus_.handlerFailures());
  spdlog::info("arm-bridge: {}; tick wake-up jitter {}", describeRoundTrip(round_trip_), describeLatency(tick_jitter_));
  return status;
}

}  // namespace arm
