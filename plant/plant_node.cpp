#include "plant_node.hpp"

#include <spdlog/spdlog.h>

#include <algorithm>
#include <cmath>

#include "arm_lcm/status_checks.hpp"
#include "arm_lcm/message_conversions.hpp"
#include "arm_loop/clock.hpp"
#include "arm_loop/event_loop.hpp"
#include "arm_loop/latency_report.hpp"
#include "arm_loop/periodic_timer.hpp"
#include "arm_signing/message_auth.hpp"
#include "fallback_check.hpp"

namespace arm {
namespace {

CommandGateConfig gateConfig(const SystemConfig& config) {
  CommandGateConfig gate;
  gate.silence_ns = msToNs(config.plant.command_timeout_ms);
  gate.conflict_window_ns = msToNs(config.safety.conflict_window_ms);
  gate.torque_limit_Nm = config.plant.torque_limit_Nm;
  gate.joint_limits = config.limits;
  gate.on_limit = config.safety.on_limit;
  return gate;
}

}  // namespace

PlantNode::PlantNode(const SystemConfig& config, const PlantOptions& options, LcmBus& bus, const ClockSource& clock)
    : config_(config),
      options_(options),
      channels_(Channels::withPrefix(config.lcm.channel_prefix)),
      bus_(bus),
      clock_(clock),
      arm_(simulatedArmConfig(config)),
      state_publisher_(bus, channels_.state),
      status_publisher_(bus, channels_.plant_status, kMaxStatusBytes),
      gate_(gateConfig(config)),
      loop_watch_(peerLoopWatch(config)),
      round_trip_(static_cast<int64_t>(std::llround(config.loop.period_s() * 1e9))) {
  sizeForTheArm(state_msg_);
  sizeForTheArm(command_msg_);  // decoding into it then allocates nothing
  const std::string timeout = std::to_string(static_cast<int>(config_.plant.command_timeout_ms)) + " ms";
  link_notes_ = {
      "waiting for the first command on " + channels_.command + "; brakes hold the arm",
      "commands arriving on " + channels_.command,
      "command timeout: no command for more than " + timeout + ", zero torque applied",
      "conflict: two controllers are publishing " + channels_.command +
          " (seq going back, or two answers to one state); brakes hold the arm. Stop every controller but one: "
          "after " + timeout + " of silence the next command starts a fresh session",
      "conflict over: " + channels_.command + " silent; waiting for the first command of a fresh session, brakes "
          "hold the arm",
      "loop_delay: more than " + std::to_string(loop_watch_.config().late_or_lost_limit) + " of the last " +
          std::to_string(loop_watch_.config().window_ticks) + " ticks ran on a command answering a state more than " +
          std::to_string(loop_watch_.config().worst_case_delay_ticks) +
          " ticks old (the delay the controller's loops are proven stable with): the brakes hold the arm until commands "
          "come on time for " +
          std::to_string(loop_watch_.config().window_ticks) + " ticks",
      "loop on time again: " + std::to_string(loop_watch_.config().window_ticks) +
          " ticks on commands within the worst-case delay; the brakes are off"};
  size_t longest = 0;
  for (const std::string& text : link_notes_) longest = std::max(longest, text.size());
  status_msg_.message.reserve(longest);  // publishing any of them then allocates nothing
  // Every command is checked in order: a flood of bad ones cannot hide the controller's answer.
  bus_.subscribe(channels_.command, [this](const uint8_t* d, size_t n, int64_t) { onCommand(d, n); },
                 LcmBus::Delivery::Each);
}

void PlantNode::note(LinkNote note, int64_t now_ns) {
  note_ = note;
  publishStatus(now_ns);
}

int PlantNode::handleLcm(int64_t now_ns, int max_messages) {
  lcm_now_ns_ = now_ns;
  return bus_.handleReady(max_messages);
}

void PlantNode::onCommand(const uint8_t* data, size_t size) {
  const int64_t now = lcm_now_ns_;
  if (const auto reason = decodeAndCheck(command_msg_, data, size)) return drops_.drop(channels_.command, *reason, now);
  round_trip_.commandArrived(command_msg_.state_seq, now);
  const JointState& measured = arm_.measured();
  const GateDecision d = gate_.onCommand(command_msg_.seq, command_msg_.state_seq, toActuatorCommand(command_msg_),
                                         measured.position_rad, measured.velocity_rad_s, now);
  if (d.link_changed) onLinkChanged(now);
  if (d.action != GateAction::Apply) return;
  command_seq_ = command_msg_.seq;
  command_state_seq_ = command_msg_.state_seq;
  arm_.command(d.command, command_msg_.state_seq);
  if (options_.lockstep && command_msg_.state_seq == seq_) {
    step(command_seq_);
    publishState(now);
  }
}

void PlantNode::onLinkChanged(int64_t now_ns) {
  switch (gate_.state()) {
    case LinkState::Active: return note(LinkNote::Active, now_ns);
    case LinkState::Timeout:
      spdlog::warn("{}", text(LinkNote::Timeout));
      return note(LinkNote::Timeout, now_ns);
    case LinkState::Conflict:
      holdStill();
      publishState(now_ns);
      spdlog::error("two controllers are publishing {}: following neither, brakes hold the arm", channels_.command);
      return note(LinkNote::Conflict, now_ns);
    case LinkState::Waiting:
      spdlog::info("{} silent after the conflict: waiting for a fresh controller session", channels_.command);
      return note(LinkNote::ConflictOver, now_ns);
    case LinkState::Guarded: return;  // the plant does not guard sessions
  }
}

void PlantNode::step(int64_t command_seq) {
  arm_.step();
  applied_command_seq_ = command_seq;
  ++seq_;
  ++ticks_;
}

void PlantNode::holdStill() {
  arm_.brake();
  applied_command_seq_ = -1;
  ++seq_;
  ++ticks_;
}

void PlantNode::onTick(uint64_t expirations, int64_t now_ns) {
  if (expirations > 1) overruns_ += static_cast<int64_t>(expirations - 1);
  if (gate_.update(now_ns)) onLinkChanged(now_ns);
  if (options_.lockstep) {
    // Simulated time waits for the controller; a silent link only gets the same state again.
    if (now_ns - last_publish_ns_ > msToNs(config_.plant.lockstep_resend_ms)) publishState(now_ns);
    return;
  }
  switch (gate_.tickAction()) {
    case GateAction::Brake:
      // A tick braked for the link (no controller yet, a conflict) answers no command: the loop's window starts
      // again when commands do, or the braked ticks would count as states lost, late with the first command after
      // them. A hold the watch latched stays.
      loop_watch_.tick(seq_, -1);
      holdStill();
      break;
    case GateAction::Zero:
      arm_.release();
      step(-1);
      command_state_seq_ = -1;
      loop_watch_.reset();  // the brakes are off: the state must not say that they hold the arm
      break;
    case GateAction::Apply:
    case GateAction::Refuse: stepOrBrake(now_ns); break;
  }
  publishState(now_ns);
}

void PlantNode::stepOrBrake(int64_t now_ns) {
  const bool was_braking = loop_watch_.holding();
  const bool brake = loop_watch_.tick(seq_, command_state_seq_);
  if (brake) {
    holdStill();
  } else {
    step(command_seq_);
  }
  if (brake == was_braking) return;
  if (brake) spdlog::error("{}", text(LinkNote::LoopDelay));
  else spdlog::info("{}", text(LinkNote::LoopOnTime));
  note(brake ? LinkNote::LoopDelay : LinkNote::LoopOnTime, now_ns);
}

void PlantNode::publishState(int64_t now_ns) {
  auto& m = state_msg_;
  m.seq = seq_;
  // Simulated time: one period per tick from the start, whatever the loop's own timing.
  m.utime = start_utime_ + static_cast<int64_t>(std::llround(static_cast<double>(seq_) * config_.loop.period_s() * 1e6));
  m.command_seq = applied_command_seq_;
  m.reflex_hold = loop_watch_.holding();
  const JointState& measured = arm_.measured();
  const JointVector torque = arm_.measuredTorque();
  for (int i = 0; i < kNumJoints; ++i) {
    const auto j = static_cast<size_t>(i);
    m.position[j] = measured.position_rad[i];
    m.velocity[j] = measured.velocity_rad_s[i];
    m.torque[j] = torque[i];
  }
  round_trip_.statePublished(m.seq, now_ns);
  state_publisher_.publish(m);
  gate_.statePublished(seq_);
  last_publish_ns_ = now_ns;
}

void PlantNode::publishStatus(int64_t now_ns) {
  auto& s = status_msg_;
  s.utime = clock_.utimeAt(now_ns);
  s.model = arm_.modelName();
  s.lockstep = options_.lockstep;
  s.command_link = toString(gate_.state());
  s.message = text(note_);  // into its reserved capacity
  s.reflex = loop_watch_.holding() ? "loop_delay" : "";  // within the short string's own buffer
  s.reflex_value = loop_watch_.holding() ? loop_watch_.lateAtTrip() : 0.0;
  s.reflex_threshold = loop_watch_.config().late_or_lost_limit;
  s.loop_delay_trips = loop_watch_.trips();
  s.ticks = ticks_;
  s.overruns = overruns_;
  s.sim_time_s = static_cast<double>(seq_) * config_.loop.period_s();
  gate_.report(s);
  s.command_timeouts = gate_.counters().timeouts;
  const int64_t age = gate_.ageNs(now_ns);
  s.last_command_age_us = age < 0 ? -1 : age / 1000;
  drops_.report(s);
  reportRoundTrip(s, round_trip_);
  reportWakeupJitter(s, tick_jitter_);
  fillAuthStatus(s, messageAuthOf(bus_));
  status_publisher_.publish(s);
}

void PlantNode::start(int64_t now_ns) {
  start_utime_ = clock_.utimeAt(now_ns);
  publishState(now_ns);
  publishStatus(now_ns);
}

int PlantNode::run(int stop_fd) {
  const auto period_ns = static_cast<int64_t>(std::llround(config_.loop.period_s() * 1e9));
  PeriodicTimer tick_timer(period_ns, &tick_jitter_);
  PeriodicTimer status_timer(static_cast<int64_t>(std::llround(1e9 / config_.plant.status_rate_hz)));
  spdlog::info("arm-plant: {}, {} Hz{}, publishing {} and listening on {}", arm_.describe(), config_.loop.rate_hz,
               options_.lockstep ? ", lockstep" : "", channels_.state, channels_.command);
  start(clock_.nowNs());
  EventLoop loop(clock_);
  // In lockstep the commands drive the plant: a fresh one is acted on at once. Free-running, its tick applies
  // the newest command, so every command waiting is taken in first (catch-up age 0).
  if (options_.lockstep) bus_.setCatchUpAge(config_.loop.catchUpAgeUs());
  loop.watch(bus_, [this](int64_t now) { handleLcm(now); });
  loop.every(tick_timer, [this](uint64_t expirations, int64_t now) { onTick(expirations, now); });
  loop.every(status_timer, [this](uint64_t, int64_t now) { publishStatus(now); });
  const int status = loop.run(stop_fd);
  const CommandCounters& c = gate_.counters();
  spdlog::info("arm-plant: stopping after {} ticks ({:.3f} s simulated), {} overruns, {} commands, {} stale, "
               "{} timeouts, {} lost, {} conflicts, {} limited, {} refused, {} messages dropped, {} handler failures", ticks_,
               static_cast<double>(seq_) * config_.loop.period_s(), overruns_, c.received, c.stale, c.timeouts, c.lost,
               c.conflicts, c.limited, c.refused, drops_.counters().total(), bus_.handlerFailures());
  spdlog::info("arm-plant: {}; tick wake-up jitter {}", describeRoundTrip(round_trip_), describeLatency(tick_jitter_));
  return status;
}

}  // namespace arm
