// Golden frames for the ODrive CAN Simple codec (firmware 0.6): what its decoders reject (wrong command id, short,
// remote, error, oversized and non-finite frames).
// Every expected id and byte below was worked out by hand from ODrive's documentation (CAN Protocol page and the
// odrive-cansimple DBC), never by running the codec: id = node_id << 5 | cmd_id (11 bits), payloads
// little-endian, floats IEEE 754 binary32.
#include <gtest/gtest.h>

#include <array>
#include <cstddef>
#include <cstdint>
#include <limits>
#include <string>

#include "arm_can/odrive_cansimple.hpp"
#include "odrive_cansimple_test_support.hpp"

namespace {

using arm::can::CanFrame;
using arm::can::testing::dataFrame;
using namespace arm::can::odrive;

// Each message's valid frame, and the bytes its signals need.
struct Case {
  const char* name;
  CanFrame frame;
  uint8_t needs;
  bool (*decodes)(const CanFrame&);
};

std::array<Case, 8> validCases() {
  return {{
      {"heartbeat", encodeHeartbeat(3, {0, AxisState::Idle, 0, false}), 7,
       [](const CanFrame& f) { return decodeHeartbeat(f).has_value(); }},
      {"encoder", encodeEncoderEstimates(3, {1.0f, 2.0f}), 8,
       [](const CanFrame& f) { return decodeEncoderEstimates(f).has_value(); }},
      {"error status", encodeErrorStatus(3, {1, 2}), 8,
       [](const CanFrame& f) { return decodeErrorStatus(f).has_value(); }},
      {"axis state", encodeSetAxisState(3, AxisState::Idle), 4,
       [](const CanFrame& f) { return decodeSetAxisState(f).has_value(); }},
      {"torque", encodeSetInputTorque(3, 1.0f), 4,
       [](const CanFrame& f) { return decodeSetInputTorque(f).has_value(); }},
      {"controller mode", encodeSetControllerMode(3, ControlMode::TorqueControl, InputMode::Passthrough), 8,
       [](const CanFrame& f) { return decodeSetControllerMode(f).has_value(); }},
      {"clear errors", encodeClearErrors(3, true), 1,
       [](const CanFrame& f) { return decodeClearErrors(f).has_value(); }},
      {"torques", encodeTorques(3, {1.0f, -1.0f}), 8, [](const CanFrame& f) { return decodeTorques(f).has_value(); }},
  }};
}

TEST(OdriveReject, EncodedLengthsAreOdrives) {
  for (const auto& c : validCases()) {
    SCOPED_TRACE(c.name);
    EXPECT_TRUE(c.decodes(c.frame));
  }
  EXPECT_EQ(encodeHeartbeat(0, {}).len, 8);
  EXPECT_EQ(encodeEncoderEstimates(0, {}).len, 8);
  EXPECT_EQ(encodeErrorStatus(0, {}).len, 8);
  EXPECT_EQ(encodeSetAxisState(0, AxisState::Idle).len, 4);
  EXPECT_EQ(encodeSetControllerMode(0, ControlMode::TorqueControl, InputMode::Passthrough).len, 8);
  EXPECT_EQ(encodeSetInputTorque(0, 0.0f).len, 4);
  EXPECT_EQ(encodeClearErrors(0).len, 1);
  EXPECT_EQ(encodeEstop(0).len, 0);
  EXPECT_EQ(encodeGetErrorRequest(0).len, 0);
  EXPECT_EQ(encodeTorques(0, {}).len, 8);
  EXPECT_EQ(encodeGetTorquesRequest(0).len, 0);
}

TEST(OdriveReject, WrongCommandId) {
  const auto cases = validCases();
  for (std::size_t i = 0; i < cases.size(); ++i) {
    for (std::size_t j = 0; j < cases.size(); ++j) {
      if (i == j) continue;
      const Case& decoder = cases[i];
      const Case& other = cases[j];
      // Give the other message's frame every byte, so only the command id can make it fail.
      CanFrame f = other.frame;
      f.len = 8;
      SCOPED_TRACE(std::string(decoder.name) + " given " + other.name);
      EXPECT_FALSE(decoder.decodes(f));
    }
  }
  // Heartbeat bytes under the Get_Encoder_Estimates id 0x009 (node 0) are not a heartbeat.
  EXPECT_FALSE(decodeHeartbeat(dataFrame(0x009, {0, 0, 0, 0, 1, 0, 0, 0})));
}

TEST(OdriveReject, ShortLength) {
  for (const auto& c : validCases()) {
    SCOPED_TRACE(c.name);
    CanFrame f = c.frame;
    f.len = c.needs;
    EXPECT_TRUE(c.decodes(f)) << "the bytes the signals use are enough";
    f.len = static_cast<uint8_t>(c.needs - 1);
    EXPECT_FALSE(c.decodes(f));
    f.len = 0;
    EXPECT_FALSE(c.decodes(f));
  }
}

TEST(OdriveReject, RemoteFrames) {
  for (const auto& c : validCases()) {
    SCOPED_TRACE(c.name);
    CanFrame f = c.frame;
    f.rtr = true;
    EXPECT_FALSE(c.decodes(f));
  }
}

TEST(OdriveReject, ErrorFrames) {
  for (const auto& c : validCases()) {
    SCOPED_TRACE(c.name);
    CanFrame f = c.frame;
    f.error = true;
    EXPECT_FALSE(c.decodes(f));
  }
  EXPECT_FALSE(isEstop([] {
    CanFrame f = encodeEstop(1);
    f.error = true;
    return f;
  }()));
}

TEST(OdriveReject, IdBeyondElevenBitsAndLenBeyondEight) {
  for (const auto& c : validCases()) {
    SCOPED_TRACE(c.name);
    CanFrame f = c.frame;
    f.id |= 0x800;  // node 0x43 would need 12 bits: not a CAN Simple standard id
    EXPECT_FALSE(c.decodes(f));
    f = c.frame;
    f.len = 9;
    EXPECT_FALSE(c.decodes(f));
  }
}

TEST(OdriveReject, NonFiniteFloats) {
  // NaN 0x7FC00000 -> 00 00 C0 7F; +Inf 0x7F800000 -> 00 00 80 7F; -Inf 0xFF800000 -> 00 00 80 FF
  EXPECT_FALSE(decodeSetInputTorque(dataFrame(0x06E, {0x00, 0x00, 0xC0, 0x7F})));
  EXPECT_FALSE(decodeSetInputTorque(dataFrame(0x06E, {0x00, 0x00, 0x80, 0x7F})));
  EXPECT_FALSE(decodeSetInputTorque(dataFrame(0x06E, {0x00, 0x00, 0x80, 0xFF})));
  // A signalling NaN with payload, 0x7F800001 -> 01 00 80 7F
  EXPECT_FALSE(decodeSetInputTorque(dataFrame(0x06E, {0x01, 0x00, 0x80, 0x7F})));
  // Encoder estimates: NaN position with a valid velocity, and a valid position with -Inf velocity
  EXPECT_FALSE(decodeEncoderEstimates(dataFrame(0x049, {0x00, 0x00, 0xC0, 0x7F, 0x00, 0x00, 0x80, 0x3F})));
  EXPECT_FALSE(decodeEncoderEstimates(dataFrame(0x049, {0x00, 0x00, 0x80, 0x3F, 0x00, 0x00, 0x80, 0xFF})));
  // Get_Torques (node 3, 0x07C): a NaN target with a valid estimate, a valid target with +Inf estimate
  EXPECT_FALSE(decodeTorques(dataFrame(0x07C, {0x00, 0x00, 0xC0, 0x7F, 0x00, 0x00, 0x80, 0x3F})));
  EXPECT_FALSE(decodeTorques(dataFrame(0x07C, {0x00, 0x00, 0x80, 0x3F, 0x00, 0x00, 0x80, 0x7F})));
  // Through the encoders too
  EXPECT_FALSE(decodeTorques(encodeTorques(1, {0.0f, std::numeric_limits<float>::quiet_NaN()})));
  EXPECT_FALSE(decodeSetInputTorque(encodeSetInputTorque(1, std::numeric_limits<float>::quiet_NaN())));
  EXPECT_FALSE(decodeEncoderEstimates(encodeEncoderEstimates(1, {std::numeric_limits<float>::infinity(), 0.0f})));
}

}  // namespace
