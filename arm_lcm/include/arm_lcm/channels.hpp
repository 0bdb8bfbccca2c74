#pragma once
// The LCM channel names of DESIGN.md's contract, behind an optional prefix for several arms on one network.
#include <string>

namespace arm {

struct Channels {
  std::string state;
  std::string command;
  std::string pose_target;
  std::string joint_target;
  std::string controller_status;
  std::string plant_status;
  std::string bridge_status;
  std::string bridge_command;
  std::string motion;   // stop, pause, resume, speed override
  std::string program;  // a program of moves
  std::string excitation;  // an excitation trajectory (identification)
  std::string drive_torque;  // each torque a drive reports (arm-bridge, ODrive's Get_Torques)

  static Channels withPrefix(const std::string& prefix) {
    return {prefix + "ARM_STATE",        prefix + "ARM_COMMAND",           prefix + "ARM_TARGET",
            prefix + "ARM_JOINT_TARGET", prefix + "ARM_CONTROLLER_STATUS", prefix + "ARM_PLANT_STATUS",
            prefix + "ARM_BRIDGE_STATUS", prefix + "ARM_BRIDGE_COMMAND",     prefix + "ARM_MOTION",
            prefix + "ARM_PROGRAM",      prefix + "ARM_EXCITATION",        prefix + "ARM_DRIVE_TORQUE"};
  }
};

}  // namespace arm
