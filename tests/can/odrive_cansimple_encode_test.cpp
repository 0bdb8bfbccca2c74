// Golden frames for the ODrive CAN Simple codec (firmware 0.6): frame ids, and the host -> drive and drive -> host
// encoders.
// Every expected id and byte below was worked out by hand from ODrive's documentation (CAN Protocol page and the
// odrive-cansimple DBC), never by running the codec: id = node_id << 5 | cmd_id (11 bits), payloads
// little-endian, floats IEEE 754 binary32.
#include <gtest/gtest.h>

#include <cstdint>

#include "arm_can/odrive_cansimple.hpp"
#include "odrive_cansimple_test_support.hpp"

namespace {

using arm::can::testing::expectFrame;
using namespace arm::can::odrive;

// ---- frame ids ---------------------------------------------------------------------------------------------

TEST(OdriveFrameId, NodeAndCommandSplitAndJoin) {
  // ODrive's CAN page example: node 1, cmd 0x0C -> 0x01 << 5 | 0x0C = 0x2C. With Set_Input_Torque 0x0E:
  EXPECT_EQ(frameId(1, Cmd::SetInputTorque), 0x02Eu);  // 0x20 | 0x0E
  EXPECT_EQ(frameId(0, Cmd::Heartbeat), 0x001u);
  EXPECT_EQ(frameId(kMaxNodeId, Cmd::ClearErrors), 0x7F8u);  // 0x3F << 5 = 0x7E0; | 0x18 = 0x7F8
  EXPECT_EQ(nodeOf(0x7F8), 0x3F);
  EXPECT_EQ(cmdOf(0x7F8), 0x18);
  EXPECT_EQ(nodeOf(0x06E), 3);  // 0x06E = 0b000_0110_1110: upper 6 bits 000011 = 3
  EXPECT_EQ(cmdOf(0x06E), 0x0E);
  EXPECT_TRUE(isValidNodeId(0));
  EXPECT_TRUE(isValidNodeId(0x3F));
  EXPECT_FALSE(isValidNodeId(0x40));
}

// ---- host -> drive encoders --------------------------------------------------------------------------------

TEST(OdriveEncode, SetInputTorquePositive) {
  // node 3: id = 3 << 5 | 0x0E = 0x060 | 0x0E = 0x06E
  // 1.5f = +1.1b * 2^0: sign 0, exponent 127 = 0x7F, mantissa 0x400000 -> 0x3FC00000 -> LE bytes 00 00 C0 3F
  expectFrame(encodeSetInputTorque(3, 1.5f), 0x06E, {0x00, 0x00, 0xC0, 0x3F});
}

TEST(OdriveEncode, SetInputTorqueNegativeAtMaxNode) {
  // node 0x3F: id = 0x3F << 5 | 0x0E = 0x7E0 | 0x0E = 0x7EE
  // -2.0f = -1.0b * 2^1: sign 1, exponent 128 = 0x80, mantissa 0 -> 0xC0000000 -> LE bytes 00 00 00 C0
  expectFrame(encodeSetInputTorque(0x3F, -2.0f), 0x7EE, {0x00, 0x00, 0x00, 0xC0});
}

TEST(OdriveEncode, SetInputTorqueZeroAtNodeZero) {
  // node 0: id = 0 << 5 | 0x0E = 0x00E; 0.0f = 0x00000000
  expectFrame(encodeSetInputTorque(0, 0.0f), 0x00E, {0x00, 0x00, 0x00, 0x00});
}

TEST(OdriveEncode, SetInputTorqueFraction) {
  // node 2: id = 0x040 | 0x0E = 0x04E
  // -0.75f = -1.1b * 2^-1: sign 1, exponent 126 = 0x7E, mantissa 0x400000
  //   bits 1 01111110 100...0 = 0xBF400000 -> LE bytes 00 00 40 BF
  expectFrame(encodeSetInputTorque(2, -0.75f), 0x04E, {0x00, 0x00, 0x40, 0xBF});
}

TEST(OdriveEncode, SetAxisState) {
  // node 0, CLOSED_LOOP_CONTROL = 8: id = 0x007; Axis_Requested_State u32 8 -> 08 00 00 00
  expectFrame(encodeSetAxisState(0, AxisState::ClosedLoopControl), 0x007, {0x08, 0x00, 0x00, 0x00});
  // node 0x3F, IDLE = 1: id = 0x7E0 | 0x07 = 0x7E7 -> 01 00 00 00
  expectFrame(encodeSetAxisState(0x3F, AxisState::Idle), 0x7E7, {0x01, 0x00, 0x00, 0x00});
  // node 5, FULL_CALIBRATION_SEQUENCE = 3: id = 5 << 5 = 0x0A0 | 0x07 = 0x0A7 -> 03 00 00 00
  expectFrame(encodeSetAxisState(5, AxisState::FullCalibrationSequence), 0x0A7, {0x03, 0x00, 0x00, 0x00});
}

TEST(OdriveEncode, SetControllerMode) {
  // node 1, TORQUE_CONTROL = 1, PASSTHROUGH = 1: id = 0x020 | 0x0B = 0x02B
  // Control_Mode u32 at 0 -> 01 00 00 00, Input_Mode u32 at 4 -> 01 00 00 00
  expectFrame(encodeSetControllerMode(1, ControlMode::TorqueControl, InputMode::Passthrough), 0x02B,
              {0x01, 0x00, 0x00, 0x00, 0x01, 0x00, 0x00, 0x00});
  // node 0x3F, POSITION_CONTROL = 3, INACTIVE = 0: id = 0x7E0 | 0x0B = 0x7EB
  expectFrame(encodeSetControllerMode(0x3F, ControlMode::PositionControl, InputMode::Inactive), 0x7EB,
              {0x03, 0x00, 0x00, 0x00, 0x00, 0x00, 0x00, 0x00});
}

TEST(OdriveEncode, ClearErrors) {
  // node 2, identify: id = 0x040 | 0x18 = 0x058; Identify u8 = 1 -> 01
  expectFrame(encodeClearErrors(2, true), 0x058, {0x01});
  // node 0, default (no identify): id = 0x018 -> 00
  expectFrame(encodeClearErrors(0), 0x018, {0x00});
  // node 0x3F: id = 0x7E0 | 0x18 = 0x7F8
  expectFrame(encodeClearErrors(0x3F, false), 0x7F8, {0x00});
}

TEST(OdriveEncode, Estop) {
  // node 5: id = 0x0A0 | 0x02 = 0x0A2, no data (DLC 0)
  expectFrame(encodeEstop(5), 0x0A2, {});
  // node 0: 0x002; node 0x3F: 0x7E0 | 0x02 = 0x7E2
  expectFrame(encodeEstop(0), 0x002, {});
  expectFrame(encodeEstop(0x3F), 0x7E2, {});
}

TEST(OdriveEncode, GetErrorRequestIsRemoteFrame) {
  // node 4: id = 4 << 5 = 0x080 | 0x03 = 0x083, RTR set, no data (DLC 0, as ODrive's own library sends it)
  expectFrame(encodeGetErrorRequest(4), 0x083, {}, /*rtr=*/true);
  expectFrame(encodeGetErrorRequest(0), 0x003, {}, true);
  expectFrame(encodeGetErrorRequest(0x3F), 0x7E3, {}, true);  // 0x7E0 | 0x03
}

TEST(OdriveEncode, GetTorquesRequestIsRemoteFrame) {
  // node 2: id = 2 << 5 = 0x040 | 0x1C = 0x05C, RTR set, no data (as for Get_Error)
  expectFrame(encodeGetTorquesRequest(2), 0x05C, {}, /*rtr=*/true);
  expectFrame(encodeGetTorquesRequest(0x3F), 0x7FC, {}, true);  // 0x7E0 | 0x1C
}

// ---- drive -> host encoders --------------------------------------------------------------------------------

TEST(OdriveEncode, Heartbeat) {
  // node 1: id = 0x020 | 0x01 = 0x021
  // Axis_Error = WATCHDOG_TIMER_EXPIRED | DRV_FAULT = 0x01000000 | 0x20 = 0x01000020 -> 20 00 00 01
  // Axis_State CLOSED_LOOP_CONTROL = 8 at byte 4, Procedure_Result SUCCESS = 0 at byte 5,
  // Trajectory_Done_Flag = 1 at bit 48 = byte 6 bit 0, byte 7 reserved 0.
  const Heartbeat hb{error::kWatchdogTimerExpired | error::kDrvFault, AxisState::ClosedLoopControl, 0, true};
  expectFrame(encodeHeartbeat(1, hb), 0x021, {0x20, 0x00, 0x00, 0x01, 0x08, 0x00, 0x01, 0x00});
}

TEST(OdriveEncode, HeartbeatMaxNode) {
  // node 0x3F: id = 0x7E0 | 0x01 = 0x7E1; no error, IDLE = 1, Procedure_Result 13 (INVALID_STATE) = 0x0D
  const Heartbeat hb{0, AxisState::Idle, 13, false};
  expectFrame(encodeHeartbeat(0x3F, hb), 0x7E1, {0x00, 0x00, 0x00, 0x00, 0x01, 0x0D, 0x00, 0x00});
}

TEST(OdriveEncode, EncoderEstimates) {
  // node 2: id = 0x040 | 0x09 = 0x049
  // Pos 1.0f = 0x3F800000 -> 00 00 80 3F; Vel -0.5f: sign 1, exponent 126 = 0x7E -> 0xBF000000 -> 00 00 00 BF
  expectFrame(encodeEncoderEstimates(2, {1.0f, -0.5f}), 0x049, {0x00, 0x00, 0x80, 0x3F, 0x00, 0x00, 0x00, 0xBF});
}

TEST(OdriveEncode, ErrorStatus) {
  // node 0x3F: id = 0x7E0 | 0x03 = 0x7E3
  // Active_Errors DRV_FAULT = 0x00000020 -> 20 00 00 00; Disarm_Reason ESTOP_REQUESTED = 0x02000000 -> 00 00 00 02
  expectFrame(encodeErrorStatus(0x3F, {error::kDrvFault, error::kEstopRequested}), 0x7E3,
              {0x20, 0x00, 0x00, 0x00, 0x00, 0x00, 0x00, 0x02});
}

TEST(OdriveEncode, Torques) {
  // node 3: id = 0x060 | 0x1C = 0x07C
  // Torque_Target 1.5f = 1.5 * 2^0: exponent 127 = 0x7F, mantissa 0x400000 -> 0x3FC00000 -> 00 00 C0 3F
  // Torque_Estimate -0.375f = -1.5 * 2^-2: sign 1, exponent 125 = 0x7D -> 0xBEC00000 -> 00 00 C0 BE
  expectFrame(encodeTorques(3, {1.5f, -0.375f}), 0x07C, {0x00, 0x00, 0xC0, 0x3F, 0x00, 0x00, 0xC0, 0xBE});
}

}  // namespace
