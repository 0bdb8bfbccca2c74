// arm-bridge's operator requests (ARM_BRIDGE_COMMAND): arm and disarm, and the bring-up steps, which need the
// bridge disarmed.
#include <spdlog/spdlog.h>

#include "bridge_node.hpp"

namespace arm {

void BridgeNode::arm(int64_t now_ns) {
  const LinkState link = gate_.state();
  if (link == LinkState::Guarded || link == LinkState::Conflict) {
    arming_.deferArming();
    const std::string why = link == LinkState::Guarded
                                ? "commands from a controller session that started before the bridge are arriving"
                                : "two controllers are publishing " + channels_.command;
    const BridgeState keep = arming_.faulted() ? BridgeState::Fault : BridgeState::Idle;
    return setState(keep, "arming deferred: " + why + " on " + channels_.command +
                              "; the bridge arms once they stop (silent for " +
                              std::to_string(static_cast<int>(config_.bridge.command_timeout_ms)) +
                              " ms), and then follows only a fresh controller session", now_ns);
  }
  clearErrorsAndStart(now_ns);
}

void BridgeNode::clearErrorsAndStart(int64_t now_ns) {
  arming_.clearDeferredArming();
  can::CanFrame frames[can::kMaxFramesPerStep];
  for (int i = 0; i < kNumJoints; ++i) {
    const int n = protocol_->clearErrorsFrames(axes_.axis(i).mapping.node_id, frames);
    for (int k = 0; k < n; ++k) send(frames[k], now_ns);
  }
  axes_.clearErrors();
  start(now_ns);
}

void BridgeNode::disarm(int64_t now_ns, const std::string& why) {
  sendEveryAxisIdle(now_ns);
  setState(BridgeState::Idle, why, now_ns);
}

void BridgeNode::onBridgeCommand(const uint8_t* data, size_t size) {
  if (!decodeChecked(bridge_command_msg_, data, size)) {  // status_checks.hpp: never throws nor over-allocates
    drops_.count(DropReason::Undecodable);
    return;
  }
  const int64_t now = lcm_now_ns_;
  if (bridge_command_msg_.utime == operator_command_utime_) return publishStatus(now);  // a repeat
  operator_command_utime_ = bridge_command_msg_.utime;
  if (bridge_command_msg_.action == "arm") {
    spdlog::info("operator: arm (clear errors and re-arm every axis)");
    arm(now);
  } else if (bridge_command_msg_.action == "disarm") {
    spdlog::info("operator: disarm");
    disarm(now, "disarmed by the operator");
  } else if (bridge_command_msg_.action == "scan") {
    scan(now);
  } else if (bridge_command_msg_.action == "errors") {
    readErrors(now);
  } else if (bridge_command_msg_.action == "calibrate") {
    calibrate(bridge_command_msg_.joint, now);
  } else if (bridge_command_msg_.action == "set-zero") {
    setZero(bridge_command_msg_.joint, now);
  } else {
    spdlog::warn("ignored bridge command '{}': expected \"arm\", \"disarm\", \"scan\", \"errors\", "
                 "\"calibrate\" or \"set-zero\"", bridge_command_msg_.action);
    publishStatus(now);  // acknowledged, so that the sender stops repeating it
  }
}

bool BridgeNode::refuseWhileArmed(const std::string& action, int64_t now_ns) {
  if (!arming_.active()) return false;
  setState(arming_.state(),
           "refused: '" + action + "' is a bring-up step and needs the bridge disarmed (armctl bridge disarm)", now_ns);
  return true;
}

void BridgeNode::scan(int64_t now_ns) {
  if (!refuseWhileArmed("scan", now_ns)) setState(arming_.state(), bring_up_.scan(now_ns), now_ns);
}

void BridgeNode::readErrors(int64_t now_ns) {
  if (!refuseWhileArmed("errors", now_ns)) setState(arming_.state(), bring_up_.readErrors(now_ns), now_ns);
}

void BridgeNode::calibrate(int joint, int64_t now_ns) {
  if (!refuseWhileArmed("calibrate", now_ns)) setState(arming_.state(), bring_up_.calibrate(joint, now_ns), now_ns);
}

void BridgeNode::setZero(int joint, int64_t now_ns) {
  if (!refuseWhileArmed("set-zero", now_ns)) setState(arming_.state(), bring_up_.setZero(joint, now_ns), now_ns);
}

void BridgeNode::finishBringUp(int64_t now_ns) {
  if (const auto outcome = bring_up_.finish(now_ns)) setState(arming_.state(), *outcome, now_ns);
}

}  // namespace arm
