#pragma once
// What the message-check tests share: the allocation counter (tests/allocation_counter), lcm-gen's encoding of a
// message as bytes, big-endian reads and writes into it, and messages whose fields have bit patterns that differ
// in every 4-byte window.
#include <arm/joint_command_t.hpp>
#include <arm/joint_state_t.hpp>
#include <arm/joint_target_t.hpp>
#include <arm/pose_target_t.hpp>
#include <gtest/gtest.h>

#include <cstddef>
#include <cstdint>
#include <vector>

#include "allocation_counter.hpp"

namespace arm {

using test::CountAllocations;

constexpr size_t kHugeAllocation = 1 << 20;  // 1 MiB: no message of this project comes near it

using Bytes = std::vector<uint8_t>;

template <class Message>
Bytes encode(const Message& message) {
  const int size = message.getEncodedSize();
  Bytes bytes(static_cast<size_t>(size));
  EXPECT_EQ(message.encode(bytes.data(), 0, size), size);
  return bytes;
}

inline int32_t readBe32(const Bytes& bytes, size_t offset) {
  uint32_t v = 0;
  for (size_t i = 0; i < 4; ++i) v = v << 8 | bytes.at(offset + i);
  return static_cast<int32_t>(v);
}

inline void writeBe32(Bytes& bytes, size_t offset, int32_t value) {
  const auto v = static_cast<uint32_t>(value);
  for (size_t i = 0; i < 4; ++i) bytes.at(offset + i) = static_cast<uint8_t>(v >> (24 - 8 * i));
}

inline void writeBe64(Bytes& bytes, size_t offset, int64_t value) {
  const auto v = static_cast<uint64_t>(value);
  for (size_t i = 0; i < 8; ++i) bytes.at(offset + i) = static_cast<uint8_t>(v >> (56 - 8 * i));
}

inline std::vector<double> ramp(int n, double start) {
  std::vector<double> v;
  for (int i = 0; i < n; ++i) v.push_back(start + 0.25 * i);
  return v;
}

// Fixed fields with bit patterns that differ in every 4-byte window, so a wrong count offset shows.
inline arm::joint_state_t makeState(int n) {
  arm::joint_state_t m;
  m.utime = 1'700'000'000'123'456;
  m.seq = 0x1122334455667788;
  m.command_seq = -0x0123456789ABCDEF;
  m.num_joints = n;
  m.position = ramp(n, 0.5);
  m.velocity = ramp(n, -1.5);
  m.torque = ramp(n, 7.0);
  m.reflex_hold = true;
  return m;
}

inline arm::joint_command_t makeCommand(int n) {
  arm::joint_command_t m;
  m.utime = 1'700'000'000'654'321;
  m.seq = 0x0A0B0C0D0E0F1011;
  m.state_seq = -0x7EDCBA9876543210;
  m.num_joints = n;
  m.torque = ramp(n, -3.0);
  m.position_ref = ramp(n, 0.25);
  m.velocity_ref = ramp(n, -0.75);
  m.stiffness = ramp(n, 40.0);  // positive: a valid gain
  m.damping = ramp(n, 2.0);
  return m;
}

inline arm::joint_target_t makeJointTarget(int n) {
  arm::joint_target_t m;
  m.utime = 0x0102030405060708;
  m.num_joints = n;
  m.position = ramp(n, 0.1);
  return m;
}

inline arm::pose_target_t makePoseTarget() {
  arm::pose_target_t m;
  m.utime = 42;
  m.x = 0.3;
  m.y = 0.1;
  m.alpha = 0.5;
  m.elbow = arm::pose_target_t::ELBOW_DOWN;
  return m;
}

}  // namespace arm
