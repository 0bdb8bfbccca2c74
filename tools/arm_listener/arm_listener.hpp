#pragma once
// A view of a running arm for tools and tests: the latest controller status, plant status and state, decoded
// without letting a bad message stop the tool.
#include <arm/bridge_status_t.hpp>
#include <arm/controller_status_t.hpp>
#include <arm/joint_state_t.hpp>
#include <arm/plant_status_t.hpp>

#include <cstdint>

#include "arm_lcm/channels.hpp"
#include "arm_lcm/lcm_bus.hpp"

namespace arm {

class ArmListener {
 public:
  ArmListener(LcmBus& bus, const Channels& channels);

  // Waits up to timeout_ms for messages and handles them. Returns false when the wait was interrupted.
  bool spinOnce(int timeout_ms);

  bool hasStatus() const { return status_count_ > 0; }
  bool hasState() const { return state_count_ > 0; }
  bool hasPlantStatus() const { return plant_status_count_ > 0; }
  bool hasBridgeStatus() const { return bridge_status_count_ > 0; }
  const arm::bridge_status_t& bridgeStatus() const { return bridge_status_; }
  int64_t statusCount() const { return status_count_; }
  const arm::controller_status_t& status() const { return status_; }
  const arm::joint_state_t& state() const { return state_; }
  const arm::plant_status_t& plantStatus() const { return plant_status_; }
  int64_t undecodable() const { return undecodable_; }

 private:
  template <class Message>
  bool decode(Message& message, const uint8_t* data, size_t size);

  LcmBus& bus_;
  arm::controller_status_t status_;
  arm::joint_state_t state_;
  arm::joint_state_t incoming_state_;  // where each arriving state is decoded and checked
  arm::plant_status_t plant_status_;
  arm::bridge_status_t bridge_status_;
  int64_t bridge_status_count_ = 0;
  int64_t status_count_ = 0;
  int64_t state_count_ = 0;
  int64_t plant_status_count_ = 0;
  int64_t undecodable_ = 0;
};

}  // namespace arm
