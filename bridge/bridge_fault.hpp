#pragma once
// Why the bridge faulted, as a code with the few numbers that explain it (as moteus's errc): latched by the
// ArmingSupervisor and compared as values on the tick; put into words (faultText) only where it is shown, in the
// status and the log.
#include <array>
#include <cstdint>
#include <string>

#include "arm_can/can_frame.hpp"
#include "arm_math/types.hpp"

namespace arm {

class AxisSupervisor;

enum class FaultCode : uint8_t {
  None,
  AxisError,             // axis: the drive reports `errors`
  AxisNoAnswer,          // axis: a drive that only answers stopped answering for `value` ms
  AxisNoHeartbeat,       // axis: no heartbeat for `value` ms
  AxisNoEncoderEstimate, // axis: no encoder estimate for `value` ms
  AxisLeftClosedLoop,    // axis: it reports `axis_state`
  ArmingTimeout,         // not every axis armed within `value` ms; `not_armed` says which and why
  BusOff,                // `frame`: the controller's error frame
  ControllerConflict,    // two controllers publish ARM_COMMAND
  CanDown,               // the interface is down; `value`: the errno
  CanUpAgain,            // the interface is up after `value` ns down
};

struct Fault {
  FaultCode code = FaultCode::None;
  int axis = -1;
  uint32_t errors = 0;
  const char* axis_state = "";  // static text from the codec
  int64_t value = 0;
  // ArmingTimeout: for each axis, nullptr once armed, else the state it reports ("" when it never answered).
  std::array<const char*, kNumJoints> not_armed{};
  can::CanFrame frame;

  bool operator==(const Fault&) const = default;
};

// The fault in words, as the status's message carries it.
struct FaultWording {
  const AxisSupervisor& axes;
  const std::string& interface;
  const std::string& command_channel;
};
std::string faultText(const Fault& fault, const FaultWording& wording);

}  // namespace arm
