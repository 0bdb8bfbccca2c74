// ODrive's Get_Torques (0x01C) below the bridge: the ODrive protocol's decode of it into DriveFeedback::Kind::Torque,
// and the plant's emulated ODrive sending it at plant.can.torques_msg_rate_ms of the plant's steps and on request.
// Frame ids and bytes are worked out by hand: id = node << 5 | cmd, floats little-endian IEEE 754 binary32.
#include <gtest/gtest.h>

#include <cmath>
#include <string>
#include <vector>

#include "arm_can/motor_protocol.hpp"
#include "arm_can/odrive_cansimple.hpp"
#include "fake_can_bus.hpp"
#include "odrive_cansimple_test_support.hpp"
#include "odrive_emulator.hpp"

namespace arm {
namespace {

namespace odrive = can::odrive;
using can::CanFrame;
using can::DecodeResult;
using can::DriveFeedback;
using can::testing::dataFrame;

constexpr int64_t kMs = 1'000'000;

// ---- the protocol's decode ---------------------------------------------------------------------------------

TEST(OdriveTorqueFeedback, GetTorquesDecodesAsATorqueReportMotorSide) {
  const auto protocol = can::makeOdriveProtocol();
  // node 2: id 0x05C; Torque_Target 1.5f -> 00 00 C0 3F, Torque_Estimate -0.375f -> 00 00 C0 BE
  DriveFeedback feedback;
  ASSERT_EQ(protocol->decode(dataFrame(0x05C, {0x00, 0x00, 0xC0, 0x3F, 0x00, 0x00, 0xC0, 0xBE}), feedback),
            DecodeResult::Feedback);
  EXPECT_EQ(feedback.kind, DriveFeedback::Kind::Torque);
  EXPECT_EQ(feedback.node_id, 2);
  EXPECT_EQ(feedback.torque_Nm, -0.375);
  EXPECT_EQ(feedback.torque_target_Nm, 1.5);
}

TEST(OdriveTorqueFeedback, AShortOrNonFiniteReportIsMalformedAndARequestIsNotOurs) {
  const auto protocol = can::makeOdriveProtocol();
  DriveFeedback feedback;
  // DLC 7: the estimate's last byte missing.
  EXPECT_EQ(protocol->decode(dataFrame(0x05C, {0x00, 0x00, 0xC0, 0x3F, 0x00, 0x00, 0xC0}), feedback),
            DecodeResult::Malformed);
  EXPECT_EQ(protocol->decode(dataFrame(0x05C, {}), feedback), DecodeResult::Malformed);
  // NaN 0x7FC00000 -> 00 00 C0 7F as the estimate; -Inf 0xFF800000 -> 00 00 80 FF as the target.
  EXPECT_EQ(protocol->decode(dataFrame(0x05C, {0x00, 0x00, 0xC0, 0x3F, 0x00, 0x00, 0xC0, 0x7F}), feedback),
            DecodeResult::Malformed);
  EXPECT_EQ(protocol->decode(dataFrame(0x05C, {0x00, 0x00, 0x80, 0xFF, 0x00, 0x00, 0xC0, 0x3F}), feedback),
            DecodeResult::Malformed);
  EXPECT_EQ(feedback.node_id, 2) << "the caller names the node of a malformed frame";
  // A host's RTR request, this bridge's or another's.
  EXPECT_EQ(protocol->decode(odrive::encodeGetTorquesRequest(2), feedback), DecodeResult::NotOurs);
}

// ---- the emulated ODrive -----------------------------------------------------------------------------------

class OdriveTorquesEmulatorTest : public ::testing::Test {
 protected:
  explicit OdriveTorquesEmulatorTest(const std::string& toml = "")
      : config_(parseConfig("[can]\ngear_ratios = [9.0, 6.0, 1.0]\ndirections = [1, -1, 1]\n" + toml,
                            "odrive_torques_test.toml")),
        host_(network_.addEndpoint("host")),
        drive_can_(network_.addEndpoint("drives")),
        drives_(config_.plant.can, config_.can, drive_can_, config_.limits.velocity_max_rad_s) {}

  void hostSends(const CanFrame& frame) {
    ASSERT_TRUE(host_.send(frame));
    CanFrame received;
    while (drive_can_.receive(received)) drives_.onFrame(received, now_);
  }
  // The Get_Torques frames the host received since the last call.
  std::vector<CanFrame> torqueReports() {
    std::vector<CanFrame> frames;
    CanFrame frame;
    while (host_.receive(frame)) {
      if (odrive::cmdOf(frame.id) == static_cast<uint8_t>(odrive::Cmd::GetTorques)) frames.push_back(frame);
    }
    return frames;
  }

  SystemConfig config_;
  can::testing::FakeCanNetwork network_;
  can::testing::FakeCanEndpoint& host_;
  can::testing::FakeCanEndpoint& drive_can_;
  OdriveEmulator drives_;
  int64_t now_ = 10 * 1'000'000'000LL;
};

TEST_F(OdriveTorquesEmulatorTest, EveryAxisReportsEveryTenStepsOfOneMillisecondByDefault) {
  ASSERT_EQ(config_.plant.can.torques_msg_rate_ms, 10);
  const JointVector applied(1.8, -0.6, 0.25);  // joint side
  std::vector<int> reported_at;
  for (int step = 1; step <= 35; ++step) {
    drives_.sendTorqueReports(applied, kMs);
    const std::vector<CanFrame> frames = torqueReports();
    if (frames.empty()) continue;
    reported_at.push_back(step);
    ASSERT_EQ(frames.size(), 3u) << "every axis, armed or not";
    EXPECT_EQ(frames[0].id, 0x03Cu);  // node 1: 0x020 | 0x1C
    EXPECT_EQ(frames[1].id, 0x05Cu);
    EXPECT_EQ(frames[2].id, 0x07Cu);
    // Motor side: joint torque / gear ratio * direction. 1.8 / 9 = 0.2, -0.6 / 6 * -1 = 0.1, 0.25.
    const auto t1 = odrive::decodeTorques(frames[0]);
    const auto t2 = odrive::decodeTorques(frames[1]);
    const auto t3 = odrive::decodeTorques(frames[2]);
    ASSERT_TRUE(t1 && t2 && t3);
    EXPECT_EQ(t1->torque_estimate_Nm, static_cast<float>(1.8 / 9.0));
    EXPECT_EQ(t2->torque_estimate_Nm, static_cast<float>(0.1));
    EXPECT_EQ(t3->torque_estimate_Nm, 0.25f);  // 0x3E800000 -> 00 00 80 3E
    EXPECT_EQ(frames[2].data, (std::array<uint8_t, 8>{0, 0, 0, 0, 0x00, 0x00, 0x80, 0x3E}));
    EXPECT_EQ(t1->torque_target_Nm, 0.0f) << "no input torque received: idle, in position control";
  }
  EXPECT_EQ(reported_at, (std::vector<int>{10, 20, 30}));
}

TEST_F(OdriveTorquesEmulatorTest, TheTargetIsTheLastInputTorqueOfTheAxisMode) {
  hostSends(odrive::encodeSetControllerMode(1, odrive::ControlMode::TorqueControl, odrive::InputMode::Passthrough));
  hostSends(odrive::encodeSetAxisState(1, odrive::AxisState::ClosedLoopControl));
  hostSends(odrive::encodeSetInputTorque(1, 0.75f));
  hostSends(odrive::encodeSetInputPos(2, {0.5f, 0.0f, -0.125f}));  // node 2 in position control: its feed-forward
  drives_.sendTorqueReports(JointVector(6.75, 0.0, 0.0), 10 * kMs);
  const std::vector<CanFrame> frames = torqueReports();
  ASSERT_EQ(frames.size(), 3u);
  EXPECT_EQ(odrive::decodeTorques(frames[0]), (odrive::Torques{0.75f, 0.75f}));  // 6.75 / 9
  EXPECT_EQ(odrive::decodeTorques(frames[1]), (odrive::Torques{-0.125f, 0.0f}));
}

TEST_F(OdriveTorquesEmulatorTest, AnRtrRequestIsAnsweredAtOnceWithTheLastStep) {
  drives_.sendTorqueReports(JointVector(0.9, 1.2, -0.5), kMs);  // not due yet
  ASSERT_TRUE(torqueReports().empty());
  hostSends(odrive::encodeGetTorquesRequest(3));
  const std::vector<CanFrame> frames = torqueReports();
  ASSERT_EQ(frames.size(), 1u);
  // node 3, gear 1: Torque_Target 0, Torque_Estimate -0.5f = 0xBF000000 -> 00 00 00 BF
  can::testing::expectFrame(frames[0], 0x07C, {0x00, 0x00, 0x00, 0x00, 0x00, 0x00, 0x00, 0xBF});
  hostSends(odrive::encodeTorques(3, {1.0f, 1.0f}));  // a report from another emulator: not a request
  EXPECT_TRUE(torqueReports().empty());
}

TEST_F(OdriveTorquesEmulatorTest, ASilentAxisSendsNone) {
  drives_.silence(1);
  drives_.sendTorqueReports(JointVector::Zero(), 10 * kMs);
  const std::vector<CanFrame> frames = torqueReports();
  ASSERT_EQ(frames.size(), 2u);
  EXPECT_EQ(frames[0].id, 0x03Cu);
  EXPECT_EQ(frames[1].id, 0x07Cu);
}

class OdriveTorquesOffTest : public OdriveTorquesEmulatorTest {
 protected:
  OdriveTorquesOffTest() : OdriveTorquesEmulatorTest("[plant.can]\ntorques_msg_rate_ms = 0\n") {}
};

TEST_F(OdriveTorquesOffTest, RateZeroSendsNoneButARequestIsStillAnswered) {
  for (int step = 0; step < 100; ++step) drives_.sendTorqueReports(JointVector(1.0, 1.0, 1.0), kMs);
  EXPECT_TRUE(torqueReports().empty());
  hostSends(odrive::encodeGetTorquesRequest(1));
  EXPECT_EQ(torqueReports().size(), 1u);
}

class OdriveTorquesSlowLoopTest : public OdriveTorquesEmulatorTest {
 protected:
  OdriveTorquesSlowLoopTest() : OdriveTorquesEmulatorTest("[plant.can]\ntorques_msg_rate_ms = 1\n") {}
};

TEST_F(OdriveTorquesSlowLoopTest, APeriodShorterThanAStepReportsOnceAStep) {
  for (int step = 0; step < 5; ++step) {
    drives_.sendTorqueReports(JointVector::Zero(), 2 * kMs);  // a 500 Hz plant
    EXPECT_EQ(torqueReports().size(), 3u) << "step " << step;
  }
}

}  // namespace
}  // namespace arm
