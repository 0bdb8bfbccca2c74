// arm-bridge's bring-up steps (scan, errors, calibrate, set-zero): operator requests, with the bridge disarmed.
#include "bridge_node.hpp"

namespace arm {
namespace {

constexpr int64_t kScan_ns = 500'000'000;  // five heartbeats of an ODrive at 10 Hz
constexpr int64_t kReadErrors_ns = 200'000'000;
constexpr int kScanIds = 64;               // ids 0 to 63, as can.node_ids allows

}  // namespace

bool BridgeNode::refuseWhileArmed(const std::string& action, int64_t now_ns) {
  if (state_ != BridgeState::Armed && state_ != BridgeState::Arming) return false;
  setState(state_, "refused: '" + action + "' is a bring-up step and needs the bridge disarmed (armctl bridge disarm)",
           now_ns);
  return true;
}

void BridgeNode::scan(int64_t now_ns) {
  if (refuseWhileArmed("scan", now_ns)) return;
  heard_.fill(false);
  bring_up_ = BringUp::Scan;
  bring_up_started_ns_ = now_ns;
  can::CanFrame frames[can::kMaxFramesPerStep];
  for (int id = 1; id < kScanIds; ++id) {
    const int n = protocol_->probeFrames(static_cast<uint8_t>(id), frames);
    for (int k = 0; k < n; ++k) send(frames[k], now_ns);
  }
  setState(state_, "scan: listening for the nodes on " + config_.can.interface, now_ns);
}

void BridgeNode::readErrors(int64_t now_ns) {
  if (refuseWhileArmed("errors", now_ns)) return;
  bring_up_ = BringUp::Errors;
  bring_up_started_ns_ = now_ns;
  can::CanFrame frames[can::kMaxFramesPerStep];
  for (int i = 0; i < kNumJoints; ++i) {
    const int n = protocol_->readErrorsFrames(axes_.axis(i).mapping.node_id, frames);
    for (int k = 0; k < n; ++k) send(frames[k], now_ns);
  }
  setState(state_, "errors: asking every axis", now_ns);
}

void BridgeNode::jointStep(const std::string& action, int joint, int (can::MotorProtocol::*frames_of)(uint8_t, can::CanFrame*) const,
                           const std::string& unsupported, const std::string& started, int64_t now_ns) {
  if (refuseWhileArmed(action, now_ns)) return;
  if (joint < 1 || joint > kNumJoints) return setState(state_, "refused: " + action + " needs a joint, 1 to 3", now_ns);
  can::CanFrame frames[can::kMaxFramesPerStep];
  const int n = (protocol_.get()->*frames_of)(axes_.axis(joint - 1).mapping.node_id, frames);
  if (n == 0) return setState(state_, std::string("refused: ") + protocol_->name() + " " + unsupported, now_ns);
  for (int k = 0; k < n; ++k) send(frames[k], now_ns);
  setState(state_, action + ": " + axes_.name(joint - 1) + " " + started, now_ns);
}

void BridgeNode::calibrate(int joint, int64_t now_ns) {
  jointStep("calibrate", joint, &can::MotorProtocol::calibrationFrames,
            "drives are not calibrated over CAN (MIT: in the vendor's tool)",
            "runs its full calibration sequence (the motor turns); it reports IDLE when done", now_ns);
}

void BridgeNode::setZero(int joint, int64_t now_ns) {
  jointStep("set-zero", joint, &can::MotorProtocol::setZeroFrames,
            "keeps its zero in its own config (ODrive: odrivetool), not over this bridge",
            "takes its present position as zero; it stops answering for about a second", now_ns);
}

void BridgeNode::finishBringUp(int64_t now_ns) {
  const int64_t took = bring_up_ == BringUp::Scan ? kScan_ns : kReadErrors_ns;
  if (bring_up_ == BringUp::None || now_ns - bring_up_started_ns_ < took) return;
  std::string text;
  if (bring_up_ == BringUp::Scan) {
    std::string heard, missing;
    for (int id = 0; id < static_cast<int>(heard_.size()); ++id) {
      if (heard_[static_cast<size_t>(id)]) heard += (heard.empty() ? "" : ", ") + std::to_string(id);
    }
    for (int i = 0; i < kNumJoints; ++i) {
      const int id = axes_.axis(i).mapping.node_id;
      if (!heard_[static_cast<size_t>(id)]) missing += (missing.empty() ? "" : ", ") + std::to_string(id);
    }
    text = "scan: nodes heard on " + config_.can.interface + ": " + (heard.empty() ? "none" : heard) +
           "; configured and silent: " + (missing.empty() ? "none" : missing);
  } else {
    text = "errors:";
    for (int i = 0; i < kNumJoints; ++i) {
      const AxisStatus& a = axes_.axis(i);
      text += (i > 0 ? ";" : "") + std::string(" ") + axes_.name(i) + " " +
              (a.last_feedback_ns < bring_up_started_ns_ ? std::string("did not answer")
                                                         : std::string(a.state_name) + ", errors " + a.error_text);
    }
  }
  bring_up_ = BringUp::None;
  setState(state_, text, now_ns);
}

}  // namespace arm
