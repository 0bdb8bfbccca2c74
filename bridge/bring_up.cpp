#include "bring_up.hpp"

namespace arm {
namespace {

constexpr int64_t kScan_ns = 500'000'000;  // five heartbeats of an ODrive at 10 Hz
constexpr int64_t kReadErrors_ns = 200'000'000;
constexpr int kScanIds = 64;               // ids 0 to 63, as can.node_ids allows

}  // namespace

std::string BringUp::scan(int64_t now_ns) {
  heard_.fill(false);
  step_ = Step::Scan;
  started_ns_ = now_ns;
  can::CanFrame frames[can::kMaxFramesPerStep];
  for (int id = 1; id < kScanIds; ++id) {
    const int n = protocol_.probeFrames(static_cast<uint8_t>(id), frames);
    for (int k = 0; k < n; ++k) link_.send(frames[k], now_ns);
  }
  return "scan: listening for the nodes on " + link_.interface();
}

std::string BringUp::readErrors(int64_t now_ns) {
  step_ = Step::Errors;
  started_ns_ = now_ns;
  can::CanFrame frames[can::kMaxFramesPerStep];
  for (int i = 0; i < kNumJoints; ++i) {
    const int n = protocol_.readErrorsFrames(axes_.axis(i).mapping.node_id, frames);
    for (int k = 0; k < n; ++k) link_.send(frames[k], now_ns);
  }
  return "errors: asking every axis";
}

std::string BringUp::jointStep(const std::string& action, int joint,
                               int (can::MotorProtocol::*frames_of)(uint8_t, can::CanFrame*) const,
                               const std::string& unsupported, const std::string& started, int64_t now_ns) {
  if (joint < 1 || joint > kNumJoints) return "refused: " + action + " needs a joint, 1 to 3";
  can::CanFrame frames[can::kMaxFramesPerStep];
  const int n = (protocol_.*frames_of)(axes_.axis(joint - 1).mapping.node_id, frames);
  if (n == 0) return std::string("refused: ") + protocol_.name() + " " + unsupported;
  for (int k = 0; k < n; ++k) link_.send(frames[k], now_ns);
  return action + ": " + axes_.name(joint - 1) + " " + started;
}

std::string BringUp::calibrate(int joint, int64_t now_ns) {
  return jointStep("calibrate", joint, &can::MotorProtocol::calibrationFrames,
                   "drives are not calibrated over CAN (MIT: in the vendor's tool)",
                   "runs its full calibration sequence (the motor turns); it reports IDLE when done", now_ns);
}

std::string BringUp::setZero(int joint, int64_t now_ns) {
  return jointStep("set-zero", joint, &can::MotorProtocol::setZeroFrames,
                   "keeps its zero in its own config (ODrive: odrivetool), not over this bridge",
                   "takes its present position as zero; it stops answering for about a second", now_ns);
}

std::optional<std::string> BringUp::finish(int64_t now_ns) {
  const int64_t takes = step_ == Step::Scan ? kScan_ns : kReadErrors_ns;
  if (step_ == Step::None || now_ns - started_ns_ < takes) return std::nullopt;
  std::string text = step_ == Step::Scan ? scanOutcome() : errorsOutcome();
  step_ = Step::None;
  return text;
}

std::string BringUp::scanOutcome() const {
  std::string heard, missing;
  for (int id = 0; id < static_cast<int>(heard_.size()); ++id) {
    if (heard_[static_cast<size_t>(id)]) heard += (heard.empty() ? "" : ", ") + std::to_string(id);
  }
  for (int i = 0; i < kNumJoints; ++i) {
    const int id = axes_.axis(i).mapping.node_id;
    if (!heard_[static_cast<size_t>(id)]) missing += (missing.empty() ? "" : ", ") + std::to_string(id);
  }
  return "scan: nodes heard on " + link_.interface() + ": " + (heard.empty() ? "none" : heard) +
         "; configured and silent: " + (missing.empty() ? "none" : missing);
}

std::string BringUp::errorsOutcome() const {
  std::string text = "errors:";
  for (int i = 0; i < kNumJoints; ++i) {
    const AxisStatus& a = axes_.axis(i);
    text += (i > 0 ? ";" : "") + std::string(" ") + axes_.name(i) + " " +
            (a.last_feedback_ns < started_ns_ ? std::string("did not answer")
                                              : std::string(a.state_name) + ", errors " + a.error_text);
  }
  return text;
}

}  // namespace arm
