#pragma once
// MotorProtocol for MIT mode: the motors on the bus and their ranges.
#include <cstdint>
#include <memory>
#include <vector>

#include "arm_can/mit_mode.hpp"
#include "arm_can/motor_protocol.hpp"

namespace arm::can {

// MIT mode: each motor's id and the ranges its firmware maps onto, and which id the replies come on.
struct MitBus {
  struct Motor {
    uint8_t id = 1;
    mit::Ranges ranges;
  };
  std::vector<Motor> motors;
  bool reply_on_master = true;  // on master_id (the Katz firmware), or on the motor's own id
  uint32_t master_id = 0;  // an 11-bit id
};
std::unique_ptr<MotorProtocol> makeMitProtocol(const MitBus& bus);

// MIT mode's bus from the [can] section of the config (arm::CanConfig; a template so that this library does not
// depend on the config's).
template <class CanConfig>
MitBus mitBus(const CanConfig& can) {
  MitBus bus;
  for (size_t j = 0; j < can.node_ids.size(); ++j) {
    const auto i = static_cast<int>(j);
    const auto& m = can.mit;
    bus.motors.push_back({static_cast<uint8_t>(can.node_ids[j]),
                          {m.position_rad[i], m.velocity_rad_s[i], m.torque_Nm[i], m.kp_max[i], m.kd_max[i]}});
  }
  bus.reply_on_master = can.mit.reply_on_master;
  bus.master_id = static_cast<uint32_t>(can.mit.master_id);
  return bus;
}

}  // namespace arm::can
