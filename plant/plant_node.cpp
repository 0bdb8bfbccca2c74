#include "plant_node.hpp"

#include <poll.h>
#include <spdlog/spdlog.h>

#include <cerrno>
#include <cmath>
#include <cstring>

#include "arm_math/torque_guard.hpp"
#include "arm_runtime/clock.hpp"
#include "arm_runtime/latency_report.hpp"
#include "arm_runtime/periodic_timer.hpp"

namespace arm {
namespace {

int64_t msToNs(double ms) { return static_cast<int64_t>(std::llround(ms * 1e6)); }

}  // namespace

PlantNode::PlantNode(const SystemConfig& config, const PlantOptions& options, LcmBus& bus)
    : config_(config),
      options_(options),
      channels_(Channels::withPrefix(config.lcm.channel_prefix)),
      bus_(bus),
      arm_(config),
      state_publisher_(bus, channels_.state),
      status_publisher_(bus, channels_.plant_status),
      link_(msToNs(config.plant.command_timeout_ms)),
      session_({msToNs(config.plant.command_timeout_ms), msToNs(config.safety.conflict_window_ms), 2}),
      round_trip_(static_cast<int64_t>(std::llround(config.loop.period_s() * 1e9))) {
  state_msg_.num_joints = kNumJoints;
  state_msg_.position.assign(kNumJoints, 0.0);
  state_msg_.velocity.assign(kNumJoints, 0.0);
  state_msg_.torque.assign(kNumJoints, 0.0);
  command_msg_.torque.reserve(kNumJoints);
  message_ = "waiting for the first command on " + channels_.command + "; brakes hold the arm";
  // Every command is checked in order: a flood of bad ones cannot hide the controller's answer.
  bus_.subscribe(channels_.command, [this](const uint8_t* d, size_t n, int64_t) { onCommand(d, n); },
                 LcmBus::Delivery::Each);
}

void PlantNode::setMessage(const std::string& message) {
  message_ = message;
  publishStatus();
}

void PlantNode::onCommand(const uint8_t* data, size_t size) {
  const int64_t now = monotonicNs();
  if (const auto reason = decodeAndCheck(command_msg_, data, size)) return drops_.drop(channels_.command, *reason, now);
  round_trip_.commandArrived(command_msg_.state_seq, now);
  // An answer to a state never sent is not a command of ours at all.
  if (command_msg_.state_seq > seq_) {
    ++commands_stale_;
    return;
  }
  // A silence that ended a session counts before this command; a conflict ends only on the tick's own check,
  // so that commands queued while the plant was descheduled are not taken for silence.
  if (link_.state() != LinkState::Conflict) updateLink(now);
  link_.heard(now);
  switch (session_.onCommand(command_msg_.seq, command_msg_.state_seq, now)) {
    case CommandSession::Verdict::Refuse: return;
    case CommandSession::Verdict::Conflict: return enterConflict(now);
    case CommandSession::Verdict::Follow:
    case CommandSession::Verdict::Repeat: break;
  }
  if (link_.state() == LinkState::Conflict) return;  // the session ended but the link's silence did not yet
  // Only an answer to the newest state counts; older answers are stale.
  if (command_msg_.state_seq < command_state_seq_) {
    ++commands_stale_;
    return;
  }
  ++commands_received_;
  guard(toJointVector(command_msg_.torque));
  command_seq_ = command_msg_.seq;
  command_state_seq_ = command_msg_.state_seq;
  command_pending_ = true;
  arm_.command(command_torque_, command_state_seq_);
  if (link_.commandArrived(now)) setMessage("commands arriving on " + channels_.command);

  if (options_.lockstep && command_state_seq_ == seq_) {
    step(command_seq_);
    publishState();
  }
}

bool PlantNode::guard(const JointVector& requested) {
  const JointState& measured = arm_.measured();
  const GuardedTorque g = guardTorque(requested, config_.plant.torque_limit_Nm, config_.limits, measured.position_rad,
                                      measured.velocity_rad_s, config_.safety.on_limit);
  command_torque_ = g.torque_Nm;
  if (g.clamped) ++commands_clamped_;
  if (g.limited) ++commands_limited_;
  if (g.refused) ++commands_refused_;
  return !g.refused;
}

void PlantNode::enterConflict(int64_t now_ns) {
  link_.conflict(now_ns);
  command_pending_ = false;
  command_torque_.setZero();
  holdStill();  // brakes
  publishState();
  spdlog::error("two controllers are publishing {}: following neither, brakes hold the arm", channels_.command);
  setMessage("conflict: two controllers are publishing " + channels_.command +
             " (seq going back, or two answers to one state); brakes hold the arm. Stop every controller but one: "
             "after " + std::to_string(static_cast<int>(config_.plant.command_timeout_ms)) +
             " ms of silence the next command starts a fresh session");
}

void PlantNode::step(int64_t command_seq) {
  arm_.step();
  applied_command_seq_ = command_seq;
  command_pending_ = false;
  ++seq_;
  ++ticks_;
}

void PlantNode::holdStill() {
  arm_.brake();
  applied_command_seq_ = -1;
  ++seq_;
  ++ticks_;
}

void PlantNode::updateLink(int64_t now_ns) {
  session_.update(now_ns);
  const bool was_conflict = link_.state() == LinkState::Conflict;
  if (!link_.update(now_ns)) return;
  if (was_conflict) {
    spdlog::info("{} silent after the conflict: waiting for a fresh controller session", channels_.command);
    setMessage("conflict over: " + channels_.command + " silent; waiting for the first command of a fresh session, "
               "brakes hold the arm");
  } else {
    spdlog::warn("no command for more than {} ms: applying zero torque", config_.plant.command_timeout_ms);
    setMessage("command timeout: no command for more than " + std::to_string(config_.plant.command_timeout_ms) +
               " ms, zero torque applied");
  }
}

void PlantNode::onTick(uint64_t expirations) {
  if (expirations > 1) overruns_ += static_cast<int64_t>(expirations - 1);
  const int64_t now = monotonicNs();
  updateLink(now);
  if (options_.lockstep) {
    // Simulated time waits for the controller; a silent link only gets the same state again.
    if (now - last_publish_ns_ > msToNs(config_.plant.lockstep_resend_ms)) publishState();
    return;
  }
  switch (link_.state()) {
    case LinkState::Waiting:
    case LinkState::Conflict: holdStill(); break;
    case LinkState::Timeout:
      arm_.release();
      step(-1);
      break;
    case LinkState::Active: step(command_seq_); break;
  }
  publishState();
}

void PlantNode::publishState() {
  auto& m = state_msg_;
  m.seq = seq_;
  m.utime = start_utime_ + static_cast<int64_t>(std::llround(static_cast<double>(seq_) * config_.loop.period_s() * 1e6));
  m.command_seq = applied_command_seq_;
  const JointState& measured = arm_.measured();
  for (int i = 0; i < kNumJoints; ++i) {
    const auto j = static_cast<size_t>(i);
    m.position[j] = measured.position_rad[i];
    m.velocity[j] = measured.velocity_rad_s[i];
    m.torque[j] = arm_.appliedTorque()[i];
  }
  round_trip_.statePublished(m.seq, monotonicNs());
  state_publisher_.publish(m);
  session_.statePublished(seq_);
  last_publish_ns_ = monotonicNs();
}

void PlantNode::publishStatus() {
  auto& s = status_msg_;
  const int64_t now = monotonicNs();
  s.utime = wallUtime();
  s.model = arm_.modelName();
  s.lockstep = options_.lockstep;
  s.command_link = toString(link_.state());
  s.message = message_;
  s.ticks = ticks_;
  s.overruns = overruns_;
  s.sim_time_s = static_cast<double>(seq_) * config_.loop.period_s();
  s.commands_received = commands_received_;
  s.commands_stale = commands_stale_;
  s.commands_clamped = commands_clamped_;
  s.command_timeouts = link_.timeouts();
  s.commands_lost = session_.lost();
  s.command_conflicts = session_.conflicts();
  s.commands_limited = commands_limited_;
  s.commands_refused = commands_refused_;
  const int64_t age = link_.ageNs(now);
  s.last_command_age_us = age < 0 ? -1 : age / 1000;
  drops_.report(s);
  reportRoundTrip(s, round_trip_);
  reportWakeupJitter(s, tick_jitter_);
  status_publisher_.publish(s);
}

int PlantNode::run(int stop_fd) {
  const auto period_ns = static_cast<int64_t>(std::llround(config_.loop.period_s() * 1e9));
  PeriodicTimer tick_timer(period_ns, &tick_jitter_);
  PeriodicTimer status_timer(static_cast<int64_t>(std::llround(1e9 / config_.plant.status_rate_hz)));
  start_utime_ = wallUtime();
  spdlog::info("arm-plant: {}, {} Hz{}, publishing {} and listening on {}", arm_.describe(), config_.loop.rate_hz,
               options_.lockstep ? ", lockstep" : "", channels_.state, channels_.command);
  publishState();
  publishStatus();
  pollfd fds[4] = {{stop_fd, POLLIN, 0}, {bus_.fileno(), POLLIN, 0}, {tick_timer.fd(), POLLIN, 0},
                   {status_timer.fd(), POLLIN, 0}};
  while (true) {
    if (poll(fds, 4, -1) < 0) {
      if (errno == EINTR) continue;
      spdlog::error("poll failed: {}", std::strerror(errno));
      return 1;
    }
    if (fds[0].revents != 0) break;
    if (fds[1].revents != 0) bus_.handleReady();
    if (fds[2].revents != 0) {
      const uint64_t expirations = tick_timer.consumeExpirations();
      if (expirations > 0) onTick(expirations);
    }
    if (fds[3].revents != 0 && status_timer.consumeExpirations() > 0) publishStatus();
  }
  spdlog::info("arm-plant: stopping after {} ticks ({:.3f} s simulated), {} overruns, {} commands, {} stale, "
               "{} timeouts, {} lost, {} conflicts, {} limited, {} refused, {} messages dropped", ticks_,
               static_cast<double>(seq_) * config_.loop.period_s(), overruns_, commands_received_, commands_stale_,
               link_.timeouts(), session_.lost(), session_.conflicts(), commands_limited_, commands_refused_,
               drops_.counters().total());
  spdlog::info("arm-plant: {}; tick wake-up jitter {}", describeRoundTrip(round_trip_), describeLatency(tick_jitter_));
  return 0;
}

}  // namespace arm
