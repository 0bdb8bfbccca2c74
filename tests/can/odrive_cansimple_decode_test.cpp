// Golden frames for the ODrive CAN Simple codec (firmware 0.6): decoders of hand-written frames, and round trips.
// Every expected id and byte below was worked out by hand from ODrive's documentation (CAN Protocol page and the
// odrive-cansimple DBC), never by running the codec: id = node_id << 5 | cmd_id (11 bits), payloads
// little-endian, floats IEEE 754 binary32.
#include <gtest/gtest.h>

#include <cstdint>
#include <limits>
#include <utility>

#include "arm_can/odrive_cansimple.hpp"
#include "odrive_cansimple_test_support.hpp"

namespace {

using arm::can::CanFrame;
using arm::can::testing::dataFrame;
using namespace arm::can::odrive;

// ---- decoders of hand-written frames -----------------------------------------------------------------------

TEST(OdriveDecode, Heartbeat) {
  // node 0 heartbeat: id 0x001; Axis_Error 0, Axis_State 1 (IDLE), Procedure_Result 0, not done
  const auto idle = decodeHeartbeat(dataFrame(0x001, {0x00, 0x00, 0x00, 0x00, 0x01, 0x00, 0x00, 0x00}));
  ASSERT_TRUE(idle);
  EXPECT_EQ(*idle, (Heartbeat{0, AxisState::Idle, 0, false}));

  // node 3: id 0x061; Axis_Error bytes 00 00 00 01 -> 0x01000000 (WATCHDOG_TIMER_EXPIRED);
  // state 8, result 1 (BUSY), byte 6 = 0x01 -> trajectory done
  const auto hb = decodeHeartbeat(dataFrame(0x061, {0x00, 0x00, 0x00, 0x01, 0x08, 0x01, 0x01, 0x00}));
  ASSERT_TRUE(hb);
  EXPECT_EQ(hb->axis_error, 0x01000000u);
  EXPECT_EQ(hb->axis_state, AxisState::ClosedLoopControl);
  EXPECT_EQ(hb->procedure_result, 1);
  EXPECT_TRUE(hb->trajectory_done);
  EXPECT_EQ(nodeOf(0x061), 3);
}

TEST(OdriveDecode, HeartbeatReadsOnlyBitZeroOfByteSix) {
  // Trajectory_Done_Flag is 1 bit at bit 48: byte 6 = 0xFE has bit 0 clear -> not done; 0x03 -> done
  auto hb = decodeHeartbeat(dataFrame(0x001, {0, 0, 0, 0, 8, 0, 0xFE, 0}));
  ASSERT_TRUE(hb);
  EXPECT_FALSE(hb->trajectory_done);
  hb = decodeHeartbeat(dataFrame(0x001, {0, 0, 0, 0, 8, 0, 0x03, 0}));
  ASSERT_TRUE(hb);
  EXPECT_TRUE(hb->trajectory_done);
}

TEST(OdriveDecode, HeartbeatKeepsUnknownStateAndAllErrorBits) {
  // Axis_Error bytes 78 56 34 12 -> 0x12345678; state 0xFF is not an ODrive state but is kept as sent
  const auto hb = decodeHeartbeat(dataFrame(0x7E1, {0x78, 0x56, 0x34, 0x12, 0xFF, 0x00, 0x00, 0x00}));
  ASSERT_TRUE(hb);
  EXPECT_EQ(hb->axis_error, 0x12345678u);
  EXPECT_EQ(static_cast<uint8_t>(hb->axis_state), 0xFF);
  EXPECT_STREQ(toString(hb->axis_state), "UNKNOWN");
}

TEST(OdriveDecode, EncoderEstimatesNegativeVelocity) {
  // node 1: id 0x029 (0x020 | 0x09)
  // Pos 0.25f: exponent 125 = 0x7D -> 0x3E800000 -> 00 00 80 3E
  // Vel -3.0f = -1.1b * 2^1: sign 1, exponent 128, mantissa 0x400000 -> 0xC0400000 -> 00 00 40 C0
  const auto est = decodeEncoderEstimates(dataFrame(0x029, {0x00, 0x00, 0x80, 0x3E, 0x00, 0x00, 0x40, 0xC0}));
  ASSERT_TRUE(est);
  EXPECT_EQ(est->position_turns, 0.25f);
  EXPECT_EQ(est->velocity_turns_s, -3.0f);
}

TEST(OdriveDecode, ErrorStatus) {
  // node 0: id 0x003; Active_Errors 00 00 00 01 -> 0x01000000; Disarm_Reason 20 00 00 01 -> 0x01000020
  const auto st = decodeErrorStatus(dataFrame(0x003, {0x00, 0x00, 0x00, 0x01, 0x20, 0x00, 0x00, 0x01}));
  ASSERT_TRUE(st);
  EXPECT_EQ(st->active_errors, 0x01000000u);
  EXPECT_EQ(st->disarm_reason, 0x01000020u);
}

TEST(OdriveDecode, SetAxisState) {
  // id 0x007, 08 00 00 00 -> CLOSED_LOOP_CONTROL; the DBC's 8-byte form (4 padding bytes) is accepted too
  EXPECT_EQ(decodeSetAxisState(dataFrame(0x007, {0x08, 0x00, 0x00, 0x00})), AxisState::ClosedLoopControl);
  EXPECT_EQ(decodeSetAxisState(dataFrame(0x7E7, {0x01, 0x00, 0x00, 0x00, 0, 0, 0, 0})), AxisState::Idle);
  // 00 01 00 00 -> 0x100 does not fit a u8 axis state
  EXPECT_FALSE(decodeSetAxisState(dataFrame(0x007, {0x00, 0x01, 0x00, 0x00})));
}

TEST(OdriveDecode, SetInputTorque) {
  // id 0x06E (node 3), 00 00 C0 3F -> 0x3FC00000 = 1.5f
  EXPECT_EQ(decodeSetInputTorque(dataFrame(0x06E, {0x00, 0x00, 0xC0, 0x3F})), 1.5f);
  // id 0x7EE (node 0x3F), 00 00 00 C0 -> 0xC0000000 = -2.0f, in the DBC's 8-byte form
  EXPECT_EQ(decodeSetInputTorque(dataFrame(0x7EE, {0x00, 0x00, 0x00, 0xC0, 0, 0, 0, 0})), -2.0f);
}

TEST(OdriveDecode, SetControllerMode) {
  // id 0x02B: 01 00 00 00 | 01 00 00 00 -> TORQUE_CONTROL, PASSTHROUGH
  const auto mode = decodeSetControllerMode(dataFrame(0x02B, {0x01, 0, 0, 0, 0x01, 0, 0, 0}));
  ASSERT_TRUE(mode);
  EXPECT_EQ(mode->first, ControlMode::TorqueControl);
  EXPECT_EQ(mode->second, InputMode::Passthrough);
  // 02 00 00 00 | 00 00 00 00 -> VELOCITY_CONTROL, INACTIVE
  const auto vel = decodeSetControllerMode(dataFrame(0x00B, {0x02, 0, 0, 0, 0x00, 0, 0, 0}));
  ASSERT_TRUE(vel);
  EXPECT_EQ(vel->first, ControlMode::VelocityControl);
  EXPECT_EQ(vel->second, InputMode::Inactive);
}

TEST(OdriveDecode, ClearErrors) {
  EXPECT_EQ(decodeClearErrors(dataFrame(0x058, {0x01})), true);
  EXPECT_EQ(decodeClearErrors(dataFrame(0x018, {0x00})), false);
  EXPECT_EQ(decodeClearErrors(dataFrame(0x018, {0x02})), true);  // any non-zero Identify byte
}

TEST(OdriveDecode, EstopAndGetErrorRequest) {
  EXPECT_TRUE(isEstop(dataFrame(0x0A2, {})));
  EXPECT_FALSE(isEstop(dataFrame(0x0A3, {})));  // cmd 0x03
  CanFrame rtr = dataFrame(0x083, {});
  rtr.rtr = true;
  EXPECT_TRUE(isGetErrorRequest(rtr));
  EXPECT_FALSE(isEstop(rtr));
  rtr.len = 8;  // the DLC of an RTR frame carries no data; ODrive answers either way
  EXPECT_TRUE(isGetErrorRequest(rtr));
  EXPECT_FALSE(isGetErrorRequest(dataFrame(0x083, {})));  // a data frame is not the RTR request
  rtr.error = true;
  EXPECT_FALSE(isGetErrorRequest(rtr));
}

// ---- round trips -------------------------------------------------------------------------------------------

TEST(OdriveDecode, Torques) {
  // node 1: id 0x03C (0x020 | 0x1C)
  // Torque_Target 2.25f = 1.125 * 2^1: exponent 128 = 0x80, mantissa 0x100000 -> 0x40100000 -> 00 00 10 40
  // Torque_Estimate -0.1f -> 0xBDCCCCCD (0.1 rounded to nearest) -> CD CC CC BD
  const auto torques = decodeTorques(dataFrame(0x03C, {0x00, 0x00, 0x10, 0x40, 0xCD, 0xCC, 0xCC, 0xBD}));
  ASSERT_TRUE(torques);
  EXPECT_EQ(torques->torque_target_Nm, 2.25f);
  EXPECT_EQ(torques->torque_estimate_Nm, -0.1f);
  EXPECT_EQ(nodeOf(0x03C), 1);
  EXPECT_EQ(cmdOf(0x03C), static_cast<uint8_t>(Cmd::GetTorques));
}

TEST(OdriveDecode, GetTorquesRequest) {
  CanFrame request = dataFrame(0x05C, {});  // node 2, cmd 0x01C
  request.rtr = true;
  EXPECT_TRUE(isGetTorquesRequest(request));
  request.len = 8;  // any DLC
  EXPECT_TRUE(isGetTorquesRequest(request));
  EXPECT_FALSE(isGetTorquesRequest(dataFrame(0x05C, {})));  // a data frame is a report, not a request
  CanFrame error_request = dataFrame(0x043, {});  // an RTR of Get_Error is not one of Get_Torques
  error_request.rtr = true;
  EXPECT_FALSE(isGetTorquesRequest(error_request));
  EXPECT_FALSE(decodeTorques(request)) << "a request carries no torques";
}

TEST(OdriveRoundTrip, EveryMessageAtNodeZeroAndMax) {
  for (uint8_t node : {uint8_t{0}, uint8_t{1}, uint8_t{17}, kMaxNodeId}) {
    SCOPED_TRACE(node);
    const Heartbeat hb{0xDEADBEEF, AxisState::Homing, 7, true};
    const CanFrame hbf = encodeHeartbeat(node, hb);
    EXPECT_EQ(nodeOf(hbf.id), node);
    EXPECT_EQ(decodeHeartbeat(hbf), hb);

    const EncoderEstimates est{-123.456f, -7.25f};
    EXPECT_EQ(decodeEncoderEstimates(encodeEncoderEstimates(node, est)), est);

    const ErrorStatus st{0xFFFFFFFF, 0x00000001};
    EXPECT_EQ(decodeErrorStatus(encodeErrorStatus(node, st)), st);

    EXPECT_EQ(decodeSetAxisState(encodeSetAxisState(node, AxisState::EncoderOffsetCalibration)),
              AxisState::EncoderOffsetCalibration);
    EXPECT_EQ(decodeSetInputTorque(encodeSetInputTorque(node, -19.99f)), -19.99f);
    const auto mode = decodeSetControllerMode(encodeSetControllerMode(node, ControlMode::TorqueControl,
                                                                      InputMode::Passthrough));
    ASSERT_TRUE(mode);
    EXPECT_EQ(*mode, std::pair(ControlMode::TorqueControl, InputMode::Passthrough));
    EXPECT_EQ(decodeClearErrors(encodeClearErrors(node, true)), true);
    EXPECT_EQ(decodeClearErrors(encodeClearErrors(node, false)), false);
    EXPECT_TRUE(isEstop(encodeEstop(node)));
    EXPECT_TRUE(isGetErrorRequest(encodeGetErrorRequest(node)));
    EXPECT_TRUE(isGetTorquesRequest(encodeGetTorquesRequest(node)));
    EXPECT_EQ(decodeTorques(encodeTorques(node, {-12.5f, 3.0625f})), (Torques{-12.5f, 3.0625f}));
  }
}

TEST(OdriveRoundTrip, ExtremeFiniteFloats) {
  for (float v : {std::numeric_limits<float>::max(), std::numeric_limits<float>::lowest(),
                  std::numeric_limits<float>::denorm_min(), -0.0f, 1e-30f}) {
    SCOPED_TRACE(v);
    EXPECT_EQ(decodeSetInputTorque(encodeSetInputTorque(7, v)), v);
    EXPECT_EQ(decodeEncoderEstimates(encodeEncoderEstimates(7, {v, -v})), (EncoderEstimates{v, -v}));
    EXPECT_EQ(decodeTorques(encodeTorques(7, {v, -v})), (Torques{v, -v}));
  }
}

TEST(OdriveRoundTrip, AllAxisStates) {
  for (uint8_t s = 0; s <= 14; ++s) {
    if (s == 5) continue;  // 5 is not an ODrive 0.6 axis state
    const auto state = static_cast<AxisState>(s);
    EXPECT_EQ(decodeSetAxisState(encodeSetAxisState(9, state)), state);
    EXPECT_EQ(decodeHeartbeat(encodeHeartbeat(9, {0, state, 0, false}))->axis_state, state);
  }
}

}  // namespace
