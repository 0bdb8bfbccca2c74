#pragma once
// The newest good message of each channel the view reads, with when it came (the view's monotonic clock).
// Bytes that do not decode or do not pass the checks are counted and change nothing.
#include <arm/bridge_status_t.hpp>
#include <arm/controller_status_t.hpp>
#include <arm/joint_state_t.hpp>
#include <arm/joint_target_t.hpp>
#include <arm/plant_status_t.hpp>
#include <arm/pose_target_t.hpp>

#include <cstddef>
#include <cstdint>

namespace arm::view {

// One channel's newest message; received_ns is 0 until the first.
template <class Message>
struct Latest {
  Message message;
  int64_t received_ns = 0;
  int64_t count = 0;
  bool seen() const { return received_ns != 0; }
  double ageAt(int64_t now_ns) const { return static_cast<double>(now_ns - received_ns) * 1e-9; }
};

struct ArmSnapshot {
  Latest<arm::joint_state_t> state;
  Latest<arm::controller_status_t> controller;
  Latest<arm::plant_status_t> plant;
  Latest<arm::bridge_status_t> bridge;
  Latest<arm::pose_target_t> pose_target;
  Latest<arm::joint_target_t> joint_target;
  int64_t dropped = 0;  // messages that did not decode or did not pass the checks

  void onState(const uint8_t* data, size_t size, int64_t now_ns);
  void onControllerStatus(const uint8_t* data, size_t size, int64_t now_ns);
  void onPlantStatus(const uint8_t* data, size_t size, int64_t now_ns);
  void onBridgeStatus(const uint8_t* data, size_t size, int64_t now_ns);
  void onPoseTarget(const uint8_t* data, size_t size, int64_t now_ns);
  void onJointTarget(const uint8_t* data, size_t size, int64_t now_ns);
};

}  // namespace arm::view
