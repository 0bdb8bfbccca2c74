#include "can_plant_node.hpp"

#include <spdlog/spdlog.h>

#include <cmath>
#include <cstdio>

#include "mit_emulator.hpp"
#include "odrive_emulator.hpp"
#include "arm_loop/clock.hpp"
#include "arm_loop/event_loop.hpp"
#include "arm_lcm/status_checks.hpp"
#include "arm_loop/latency_report.hpp"
#include "arm_loop/periodic_timer.hpp"
#include "arm_signing/message_auth.hpp"

namespace arm {
namespace {

std::unique_ptr<EmulatedDrives> makeDrives(const SystemConfig& config, can::CanBus& can) {
  if (config.can.protocol == "mit") {
    return std::make_unique<MitEmulator>(config.plant.can, config.can, can, config.plant.torque_limit_Nm);
  }
  return std::make_unique<OdriveEmulator>(config.plant.can, config.can, can, config.limits.velocity_max_rad_s);
}

}  // namespace

CanPlantNode::CanPlantNode(const SystemConfig& config, const CanPlantOptions& options, LcmBus& bus, can::CanBus& can,
                           const ClockSource& clock)
    : config_(config),
      options_(options),
      channels_(Channels::withPrefix(config.lcm.channel_prefix)),
      bus_(bus),
      can_(can),
      clock_(clock),
      arm_(simulatedArmConfig(config)),
      drives_(makeDrives(config, can)),
      status_publisher_(bus, channels_.plant_status, kMaxStatusBytes),
      period_ns_(std::llround(config.loop.period_s() * 1e9)) {}

void CanPlantNode::onTick(uint64_t expirations, int64_t now_ns) {
  if (expirations > 1) overruns_ += static_cast<int64_t>(expirations - 1);
  if (options_.silence_joint >= 0 && !drives_->silent(options_.silence_joint) &&
      now_ns - start_ns_ >= static_cast<int64_t>(options_.silence_after_s * 1e9)) {
    drives_->silence(options_.silence_joint);
    spdlog::warn("test aid: the driver of joint {} (node {}) goes silent", options_.silence_joint + 1,
                 drives_->nodeId(options_.silence_joint));
  }
  if (options_.lockstep) {
    // Simulated time waits for the bridge's torques; the watchdogs and heartbeats run in real time. With
    // no axis armed there is nothing to wait for: the arm stands still and its estimates are repeated.
    // With an axis armed they are not: an estimate answered twice would apply a torque a step late.
    drives_->actuation(now_ns);
    sendHeartbeatsWhenDue(now_ns);
    if (!drives_->stepsOnRounds() && now_ns - last_estimates_ns_ > msToNs(config_.plant.lockstep_resend_ms)) {
      drives_->sendStreamedFeedback(arm_.measured());
      last_estimates_ns_ = now_ns;
    }
    return;
  }
  step(now_ns);
  sendHeartbeatsWhenDue(now_ns);
}

void CanPlantNode::step(int64_t now_ns) {
  // The drives' torques act from this tick on, after the configured actuation delay.
  arm_.command(drives_->actuation(now_ns), arm_.tick());
  arm_.step();
  drives_->stepped(arm_.measured());
  ++ticks_;
  // Encoder estimates at their own rate (every step in lockstep).
  encoder_credit_ += options_.lockstep ? 1.0 : config_.plant.can.encoder_rate_hz * config_.loop.period_s();
  if (encoder_credit_ >= 1.0) {
    encoder_credit_ -= 1.0;
    drives_->sendStreamedFeedback(arm_.measured());
    last_estimates_ns_ = now_ns;
  }
  // After the estimates: the bridge stamps a report after the state it follows.
  drives_->sendTorqueReports(arm_.measuredTorque(), period_ns_);
  if (options_.lockstep) drives_->sendAnswers(arm_.measured());  // lockstep: the answers carry the new state
}

void CanPlantNode::sendHeartbeatsWhenDue(int64_t now_ns) {
  if (now_ns >= next_heartbeat_ns_) {
    const auto period = static_cast<int64_t>(1e9 / config_.plant.can.heartbeat_rate_hz);
    next_heartbeat_ns_ = next_heartbeat_ns_ == 0 ? now_ns + period : next_heartbeat_ns_ + period;  // no drift
    drives_->sendHeartbeats();
  }
}

void CanPlantNode::publishStatus(int64_t now_ns) {
  auto& s = status_msg_;
  s.utime = clock_.utimeAt(now_ns);
  s.model = arm_.modelName();
  s.lockstep = options_.lockstep;
  // Written into a fixed buffer: the status goes out from the loop, which must not allocate.
  char text[512];
  int used = std::snprintf(text, sizeof text, "CAN %s: ", config_.can.interface.c_str());
  for (int i = 0; i < kNumJoints; ++i) {
    if (i > 0) used += std::snprintf(text + std::min<size_t>(static_cast<size_t>(used), sizeof text),
                                     used < static_cast<int>(sizeof text) ? sizeof text - static_cast<size_t>(used) : 0,
                                     "; ");
    const size_t room = used < static_cast<int>(sizeof text) ? sizeof text - static_cast<size_t>(used) : 0;
    used += drives_->describeAxis(i, text + (sizeof text - room), room);
  }
  const int armed = drives_->armedAxes();
  s.command_link = armed == kNumJoints ? "active" : "waiting";
  s.message = text;
  s.ticks = ticks_;
  s.overruns = overruns_;
  s.sim_time_s = static_cast<double>(ticks_) * config_.loop.period_s();
  s.commands_received = drives_->framesReceived();
  s.last_command_age_us = -1;
  reportWakeupJitter(s, tick_jitter_);
  fillAuthStatus(s, messageAuthOf(bus_));
  status_publisher_.publish(s);
}

void CanPlantNode::start(int64_t now_ns) { start_ns_ = now_ns; }

void CanPlantNode::receiveFrames(int64_t now_ns) {
  can::CanFrame frame;
  for (int n = 0; n < 256 && can_.receive(frame); ++n) {
    drives_->onFrame(frame, now_ns);
    if (!options_.lockstep) {
      drives_->sendAnswers(arm_.measured());  // free-running: at once, with the state of the last tick
    } else if (drives_->stepsOnRounds() && drives_->commandRoundComplete()) {
      step(now_ns);
    }
  }
}

int CanPlantNode::run(int stop_fd) {
  PeriodicTimer tick_timer(static_cast<int64_t>(std::llround(config_.loop.period_s() * 1e9)), &tick_jitter_);
  PeriodicTimer status_timer(static_cast<int64_t>(std::llround(1e9 / config_.plant.status_rate_hz)));
  start(clock_.nowNs());
  spdlog::info("arm-plant: {}, {} Hz, emulating {} drives (nodes {}, {}, {}) on {}", arm_.describe(),
               config_.loop.rate_hz, drives_->protocolName(), config_.can.node_ids[0], config_.can.node_ids[1], config_.can.node_ids[2],
               config_.can.interface);
  EventLoop loop(clock_);
  loop.watch(can_.fd(), [this](int64_t now) { receiveFrames(now); });
  loop.every(tick_timer, [this](uint64_t expirations, int64_t now) { onTick(expirations, now); });
  loop.every(status_timer, [this](uint64_t, int64_t now) { publishStatus(now); });
  const int status = loop.run(stop_fd);
  spdlog::info("arm-plant: stopping after {} ticks, {} overruns; CAN {} frames sent, {} received, {} send failures",
               ticks_, overruns_, drives_->framesSent(), drives_->framesReceived(), drives_->sendFailures());
  spdlog::info("arm-plant: tick wake-up jitter {}", describeLatency(tick_jitter_));
  return status;
}

}  // namespace arm
