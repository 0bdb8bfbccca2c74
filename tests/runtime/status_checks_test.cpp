// Status checks: the layout walk accepts exactly what lcm-gen's encoder writes, and rejects truncations,
// hostile array and string lengths and embedded NULs without throwing or allocating much.
#include "arm_lcm/status_checks.hpp"

#include <gtest/gtest.h>

#include <string>
#include <vector>

#include "allocation_counter.hpp"

namespace arm {
namespace {

using Bytes = std::vector<uint8_t>;

template <class Message>
Bytes encode(const Message& message) {
  Bytes bytes(static_cast<size_t>(message.getEncodedSize()));
  EXPECT_EQ(message.encode(bytes.data(), 0, static_cast<int>(bytes.size())), static_cast<int>(bytes.size()));
  return bytes;
}

void writeBe32(Bytes& bytes, size_t offset, int32_t value) {
  for (size_t i = 0; i < 4; ++i) bytes.at(offset + i) = static_cast<uint8_t>(static_cast<uint32_t>(value) >> (24 - 8 * i));
}

arm::bridge_status_t bridgeStatus() {
  arm::bridge_status_t s;
  s.utime = 1;
  s.state = "armed";
  s.message = "every axis in closed-loop torque control";
  s.protocol = "odrive";
  s.can_interface = "vcan0";
  s.num_axes = 3;
  s.node_id = {1, 2, 3};
  s.axis_state = {"CLOSED_LOOP_CONTROL", "CLOSED_LOOP_CONTROL", "IDLE"};
  s.axis_error = {0, 0, 0x800};
  s.axis_error_text = {"none", "none", "WATCHDOG_TIMER_EXPIRED"};
  s.feedback_age_us = {10, 20, -1};
  s.last_error_frame = "no ACK on transmission";
  s.bus_load = 0.69;
  s.bitrate_bps = 1e6;
  return s;
}

arm::controller_status_t controllerStatus() {
  arm::controller_status_t s;
  s.mode = "moving";
  s.message = "accepted";
  s.last_rejection = "";
  s.num_joints = 3;
  s.target_q = s.q_ref = s.q = s.q_error = s.torque = s.external_torque = {0.1, 0.2, 0.3};
  return s;
}

arm::plant_status_t plantStatus() {
  arm::plant_status_t s;
  s.model = "seed";
  s.command_link = "active";
  s.message = "commands arrive";
  return s;
}

arm::bridge_command_t bridgeCommand() {
  arm::bridge_command_t c;
  c.utime = 5;
  c.action = "arm";
  return c;
}

// Accepted as lcm-gen wrote it, decoded equal; every shorter prefix, and one byte more, rejected.
template <class Message>
void expectExactlyTheEncoding(const Message& original) {
  const Bytes bytes = encode(original);
  Message decoded;
  ASSERT_TRUE(decodeChecked(decoded, bytes.data(), bytes.size()));
  EXPECT_EQ(encode(decoded), bytes);
  for (size_t n = 0; n < bytes.size(); ++n) {
    Message m;
    EXPECT_FALSE(decodeChecked(m, bytes.data(), n)) << n << " of " << bytes.size() << " bytes";
  }
  Bytes longer = bytes;
  longer.push_back(0);
  EXPECT_FALSE(decodeChecked(decoded, longer.data(), longer.size()));
}

TEST(StatusChecks, AcceptExactlyWhatLcmGenEncodes) {
  expectExactlyTheEncoding(bridgeStatus());
  expectExactlyTheEncoding(controllerStatus());
  expectExactlyTheEncoding(plantStatus());
  expectExactlyTheEncoding(bridgeCommand());
}

// The offset of num_axes in an encoded bridge_status_t: after the fingerprint, utime and four strings.
size_t numAxesOffset(const arm::bridge_status_t& s) {
  return 8 + 8 + (4 + s.state.size() + 1) + (4 + s.message.size() + 1) + 8 + (4 + s.protocol.size() + 1) +
         (4 + s.can_interface.size() + 1);
}

TEST(StatusChecks, AHostileAxisCountIsRejectedWithoutAllocating) {
  // LCM's own decoder would resize four arrays to 2^31 - 1 elements (about 50 GB) before noticing.
  const arm::bridge_status_t original = bridgeStatus();
  for (const int32_t count : {0x7FFFFFFF, -1, 0, 4, 2}) {
    Bytes bytes = encode(original);
    writeBe32(bytes, numAxesOffset(original), count);  // the rest as it was: only the count is wrong
    arm::bridge_status_t m;
    bool accepted = true;
    size_t largest = 0;
    {
      test::CountAllocations allocations;
      accepted = decodeChecked(m, bytes.data(), bytes.size());
      largest = allocations.largest();
    }
    EXPECT_FALSE(accepted) << count;
    EXPECT_LT(largest, size_t{4096}) << "num_axes " << count;
  }
}

TEST(StatusChecks, HostileStringLengthsAreRejectedWithoutThrowing) {
  const arm::bridge_command_t original = bridgeCommand();
  for (const int32_t length : {0, -1, -100, 0x7FFFFFFF, 5, 3}) {  // 4 is right ("arm" and its NUL)
    Bytes bytes = encode(original);
    writeBe32(bytes, 16, length);
    arm::bridge_command_t m;
    EXPECT_NO_THROW(EXPECT_FALSE(decodeChecked(m, bytes.data(), bytes.size())) << length);
  }
  Bytes embedded_nul = encode(original);
  embedded_nul.at(21) = 0;  // "a\0m"
  arm::bridge_command_t m;
  EXPECT_FALSE(decodeChecked(m, embedded_nul.data(), embedded_nul.size()));
}

TEST(StatusChecks, LongStringsAreRejectedPastTheLimit) {
  arm::plant_status_t s = plantStatus();
  s.message = std::string(kMaxStatusString, 'x');
  Bytes bytes = encode(s);
  arm::plant_status_t m;
  EXPECT_TRUE(decodeChecked(m, bytes.data(), bytes.size()));
  s.message += 'x';
  bytes = encode(s);
  EXPECT_FALSE(decodeChecked(m, bytes.data(), bytes.size()));
}

TEST(StatusChecks, OtherThanThreeJointsIsRejected) {
  arm::controller_status_t s = controllerStatus();
  s.num_joints = 2;
  s.target_q = s.q_ref = s.q = s.q_error = s.torque = {0.1, 0.2};
  const Bytes bytes = encode(s);
  arm::controller_status_t m;
  EXPECT_FALSE(decodeChecked(m, bytes.data(), bytes.size()));
}

}  // namespace
}  // namespace arm
