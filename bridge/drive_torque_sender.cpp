#include "drive_torque_sender.hpp"

#include <utility>

namespace arm {

DriveTorqueSender::DriveTorqueSender(LcmBus& bus, std::string channel)
    : publisher_(bus, std::move(channel), static_cast<size_t>(message_.getEncodedSize())) {}  // fixed size

bool DriveTorqueSender::send(int joint, const can::AxisMapping& mapping, const can::DriveFeedback& report,
                             int64_t utime, int64_t state_seq) {
  message_.utime = utime;
  message_.state_seq = state_seq;
  message_.joint = joint;
  message_.torque = can::jointTorque(mapping, report.torque_Nm);
  message_.torque_target = can::jointTorque(mapping, report.torque_target_Nm);
  if (!publisher_.publish(message_)) return false;
  ++published_;
  return true;
}

}  // namespace arm
