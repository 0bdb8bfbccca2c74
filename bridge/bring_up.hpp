#pragma once
// arm-bridge's bring-up steps (scan, errors, calibrate, set-zero): operator requests, with the bridge disarmed
// (the node refuses them otherwise). Each sends its frames at once; scan and errors then listen for a while, and
// finish() gives their outcome in words when that time is over. Every step's text is the status's message.
#include <array>
#include <cstdint>
#include <optional>
#include <string>

#include "arm_can/motor_protocol.hpp"
#include "axis_supervisor.hpp"
#include "can_link.hpp"

namespace arm {

class BringUp {
 public:
  BringUp(const can::MotorProtocol& protocol, const AxisSupervisor& axes, CanLink& link)
      : protocol_(protocol), axes_(axes), link_(link) {}

  // Each returns the text to show now.
  std::string scan(int64_t now_ns);        // probes every node id, then listens for who answers
  std::string readErrors(int64_t now_ns);  // asks every axis for its errors, then listens
  std::string calibrate(int joint, int64_t now_ns);  // joint 1 to 3
  std::string setZero(int joint, int64_t now_ns);

  // A frame from this node arrived (an MIT reply's byte 0): the scan hears it.
  void heard(uint8_t node_id) {
    if (step_ == Step::Scan) heard_[node_id] = true;
  }
  // The outcome of a step that listened, once its time is over; nothing before, or when none runs.
  std::optional<std::string> finish(int64_t now_ns);

 private:
  enum class Step { None, Scan, Errors };
  // A step on one joint: the protocol's frames for it, or its refusal when it has none.
  std::string jointStep(const std::string& action, int joint,
                        int (can::MotorProtocol::*frames_of)(uint8_t, can::CanFrame*) const,
                        const std::string& unsupported, const std::string& started, int64_t now_ns);
  std::string scanOutcome() const;
  std::string errorsOutcome() const;

  const can::MotorProtocol& protocol_;
  const AxisSupervisor& axes_;
  CanLink& link_;
  Step step_ = Step::None;  // a step that listens for a while
  int64_t started_ns_ = 0;
  std::array<bool, 256> heard_{};  // scan: the node ids that sent something
};

}  // namespace arm
