#include "bridge_fault.hpp"

#include <fmt/format.h>

#include "arm_can/can_errors.hpp"
#include "arm_can/socketcan_bus.hpp"
#include "axis_supervisor.hpp"

namespace arm {
namespace {

constexpr const char* kSentToIdle = "; every axis sent to IDLE. Recover with: armctl bridge arm";

std::string notArmed(const Fault& f, const AxisSupervisor& axes) {
  std::string missing;
  for (int i = 0; i < kNumJoints; ++i) {
    const char* state = f.not_armed[static_cast<size_t>(i)];
    if (state == nullptr) continue;
    if (!missing.empty()) missing += "; ";
    missing += axes.name(i) + (*state == '\0' ? std::string(" did not answer") : std::string(" is in ") + state);
  }
  return missing;
}

}  // namespace

std::string faultText(const Fault& f, const FaultWording& w) {
  const auto axis = [&] { return w.axes.name(f.axis); };
  const std::string ms = std::to_string(f.value);
  switch (f.code) {
    case FaultCode::None: return "";
    case FaultCode::AxisError:
      return axis() + " reports axis error " + w.axes.protocol().describeErrors(f.errors) + kSentToIdle;
    case FaultCode::AxisNoAnswer:
      return axis() + " went silent: no answer to the commands sent to it for more than " + ms + " ms" + kSentToIdle;
    case FaultCode::AxisNoHeartbeat:
      return axis() + " went silent: no heartbeat for more than " + ms + " ms" + kSentToIdle;
    case FaultCode::AxisNoEncoderEstimate:
      return axis() + " went silent: no encoder estimate for more than " + ms + " ms" + kSentToIdle;
    case FaultCode::AxisLeftClosedLoop:
      return axis() + " left closed-loop control: it reports " + f.axis_state + kSentToIdle;
    case FaultCode::ArmingTimeout: return "arming failed within " + ms + " ms: " + notArmed(f, w.axes) + kSentToIdle;
    case FaultCode::BusOff: return "CAN " + can::describeErrorFrame(f.frame) + kSentToIdle;
    case FaultCode::ControllerConflict:
      return "two controllers are publishing " + w.command_channel +
             " (seq going back, or two answers to one state); following neither. Stop every controller but one" +
             kSentToIdle;
    case FaultCode::CanDown:
      return "CAN interface " + w.interface + " is down (" + can::describeBusError(static_cast<int>(f.value)) +
             "): no frame reaches the drives, whose watchdogs stop them. When it is up again, re-arm with: armctl "
             "bridge arm";
    case FaultCode::CanUpAgain:
      return "CAN interface " + w.interface + " is up again after " +
             fmt::format("{:.1f}", static_cast<double>(f.value) * 1e-9) +
             " s down; every axis sent to IDLE. Re-arm with: armctl bridge arm";
  }
  return "unknown fault";
}

}  // namespace arm
