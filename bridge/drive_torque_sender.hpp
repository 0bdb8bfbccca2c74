#pragma once
// ARM_DRIVE_TORQUE: each torque report a drive sends of its own accord (ODrive's Get_Torques), joint side, as it
// arrives, stamped on ARM_STATE's clock with the state it follows. Before the first state its state_seq is -1.
// It publishes from the bridge's loop: one message kept from report to report, an encoding buffer sized at start.
#include <arm/drive_torque_t.hpp>

#include <cstdint>
#include <string>

#include "arm_can/joint_mapping.hpp"
#include "arm_can/motor_protocol.hpp"
#include "arm_lcm/lcm_bus.hpp"

namespace arm {

class DriveTorqueSender {
 public:
  DriveTorqueSender(LcmBus& bus, std::string channel);

  // One report (DriveFeedback::Kind::Torque, motor side) of joint `joint`, received at `utime` on the states' clock,
  // after state `state_seq` (-1: none yet). False if it could not be published.
  bool send(int joint, const can::AxisMapping& mapping, const can::DriveFeedback& report, int64_t utime,
            int64_t state_seq);
  int64_t published() const { return published_; }

 private:
  arm::drive_torque_t message_{};
  Publisher<arm::drive_torque_t> publisher_;
  int64_t published_ = 0;
};

}  // namespace arm
