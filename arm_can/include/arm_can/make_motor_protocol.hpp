#pragma once
// The motor protocol the config names: ODrive CAN Simple or MIT mode.
#include <memory>

#include "arm_can/mit_protocol.hpp"
#include "arm_can/motor_protocol.hpp"

namespace arm::can {

// The protocol the config names (can.protocol, checked when the config was read).
template <class CanConfig>
std::unique_ptr<MotorProtocol> makeMotorProtocol(const CanConfig& can) {
  return can.protocol == "mit" ? makeMitProtocol(mitBus(can)) : makeOdriveProtocol();
}

}  // namespace arm::can
