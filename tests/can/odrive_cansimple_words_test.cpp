// The ODrive CAN Simple codec in words: axis errors and states by their ODrive names, and the enums' numbers.
#include <gtest/gtest.h>

#include "arm_can/odrive_cansimple.hpp"

namespace {

using namespace arm::can::odrive;

TEST(OdriveWords, DescribeErrors) {
  EXPECT_EQ(describeErrors(0), "none");
  EXPECT_EQ(describeErrors(0x01000000), "WATCHDOG_TIMER_EXPIRED");
  EXPECT_EQ(describeErrors(0x00000020), "DRV_FAULT");
  EXPECT_EQ(describeErrors(0x00000001), "INITIALIZING");
  EXPECT_EQ(describeErrors(0x40000000), "CALIBRATION_ERROR");
  // 0x01000020 = WATCHDOG_TIMER_EXPIRED (0x01000000) | DRV_FAULT (0x20), highest bit first
  EXPECT_EQ(describeErrors(0x01000020), "WATCHDOG_TIMER_EXPIRED | DRV_FAULT");
  // 0x02000200 = ESTOP_REQUESTED | DC_BUS_UNDER_VOLTAGE
  EXPECT_EQ(describeErrors(0x02000200), "ESTOP_REQUESTED | DC_BUS_UNDER_VOLTAGE");
}

TEST(OdriveWords, DescribeErrorsUnknownBits) {
  // 0x80, 0x20000 and 0x80000000 are no ODriveError flag
  EXPECT_EQ(describeErrors(0x00000080), "0x80");
  EXPECT_EQ(describeErrors(0x80000000), "0x80000000");
  EXPECT_EQ(describeErrors(0x01000080), "WATCHDOG_TIMER_EXPIRED | 0x80");
  EXPECT_EQ(describeErrors(0x80020020), "DRV_FAULT | 0x80020000");
}

TEST(OdriveWords, DescribeAllErrors) {
  EXPECT_EQ(describeErrors(0xFFFFFFFF),
            "CALIBRATION_ERROR | THERMISTOR_DISCONNECTED | BRAKE_RESISTOR_DISARMED | SPINOUT_DETECTED | "
            "ESTOP_REQUESTED | WATCHDOG_TIMER_EXPIRED | POSITION_LIMIT_VIOLATION | VELOCITY_LIMIT_VIOLATION | "
            "INVERTER_OVER_TEMP | MOTOR_OVER_TEMP | CURRENT_LIMIT_VIOLATION | DC_BUS_OVER_REGEN_CURRENT | "
            "DC_BUS_OVER_CURRENT | DC_BUS_UNDER_VOLTAGE | DC_BUS_OVER_VOLTAGE | MISSING_INPUT | DRV_FAULT | "
            "BAD_CONFIG | MISSING_ESTIMATE | TIMING_ERROR | SYSTEM_LEVEL | INITIALIZING | 0xA0FE0080");
  // unknown = ~(all 22 flags): the flags are 0x5F01FF7F, so 0xFFFFFFFF ^ 0x5F01FF7F = 0xA0FE0080
}

TEST(OdriveWords, AxisStateNames) {
  EXPECT_STREQ(toString(AxisState::Undefined), "UNDEFINED");
  EXPECT_STREQ(toString(AxisState::Idle), "IDLE");
  EXPECT_STREQ(toString(AxisState::StartupSequence), "STARTUP_SEQUENCE");
  EXPECT_STREQ(toString(AxisState::FullCalibrationSequence), "FULL_CALIBRATION_SEQUENCE");
  EXPECT_STREQ(toString(AxisState::MotorCalibration), "MOTOR_CALIBRATION");
  EXPECT_STREQ(toString(AxisState::EncoderIndexSearch), "ENCODER_INDEX_SEARCH");
  EXPECT_STREQ(toString(AxisState::EncoderOffsetCalibration), "ENCODER_OFFSET_CALIBRATION");
  EXPECT_STREQ(toString(AxisState::ClosedLoopControl), "CLOSED_LOOP_CONTROL");
  EXPECT_STREQ(toString(AxisState::LockinSpin), "LOCKIN_SPIN");
  EXPECT_STREQ(toString(AxisState::EncoderDirFind), "ENCODER_DIR_FIND");
  EXPECT_STREQ(toString(AxisState::Homing), "HOMING");
  EXPECT_STREQ(toString(AxisState::EncoderHallPolarityCalibration), "ENCODER_HALL_POLARITY_CALIBRATION");
  EXPECT_STREQ(toString(AxisState::EncoderHallPhaseCalibration), "ENCODER_HALL_PHASE_CALIBRATION");
  EXPECT_STREQ(toString(AxisState::AnticoggingCalibration), "ANTICOGGING_CALIBRATION");
  EXPECT_STREQ(toString(static_cast<AxisState>(5)), "UNKNOWN");
  EXPECT_STREQ(toString(static_cast<AxisState>(200)), "UNKNOWN");
}

TEST(OdriveWords, EnumValuesMatchOdriveDocs) {
  // ODrive.Axis.AxisState and ODrive.Controller.ControlMode / InputMode numbers (firmware 0.6)
  EXPECT_EQ(static_cast<int>(AxisState::EncoderIndexSearch), 6);
  EXPECT_EQ(static_cast<int>(AxisState::ClosedLoopControl), 8);
  EXPECT_EQ(static_cast<int>(AxisState::AnticoggingCalibration), 14);
  EXPECT_EQ(static_cast<int>(ControlMode::TorqueControl), 1);
  EXPECT_EQ(static_cast<int>(InputMode::Passthrough), 1);
  EXPECT_EQ(error::kWatchdogTimerExpired, 0x01000000u);
  EXPECT_EQ(error::kCalibrationError, 0x40000000u);
}

}  // namespace
