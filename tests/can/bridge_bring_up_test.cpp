// The bridge's bring-up steps over the fake bus, with the plant's emulated drives: scan, errors, ODrive's
// calibration, an MIT joint's zero; each refused while the bridge is armed, and each protocol refusing the step it
// has no frame for.
#include <algorithm>

#include "bridge_fixture.hpp"
#include "mit_fixture.hpp"

namespace arm::test {
namespace {

bool startsWith(const std::string& text, const std::string& prefix) { return text.rfind(prefix, 0) == 0; }

class OdriveBringUpTest : public BridgeTest {
 protected:
  void start() {
    bridge_.disarm(now_, "disarmed at start");
    run(20);
  }
};

TEST_F(OdriveBringUpTest, ScanListsEveryNodeHeardAndTheConfiguredOnesThatAreSilent) {
  start();
  drives_.silence(2);
  bridge_.scan(now_);
  for (int i = 0; i < 100; ++i) {
    if (i % 50 == 0) {
      ASSERT_TRUE(other_host_.send(odrive::encodeHeartbeat(7, {0, AxisState::Idle, 0, false})));
    }
    tick();
  }
  EXPECT_FALSE(startsWith(bridge_.message(), "scan: nodes heard")) << "it listens for half a second";
  run(450);
  EXPECT_EQ(bridge_.message(), "scan: nodes heard on vcan0: 1, 2, 7; configured and silent: 3");
}

TEST_F(OdriveBringUpTest, ErrorsAsksEveryAxisAndSaysWhatEachAnswered) {
  start();
  bridge_.readErrors(now_);
  const std::vector<CanFrame> sent = bridge_can_.takeSent();
  for (uint8_t node = 1; node <= 3; ++node) {
    const auto requests = framesOf(sent, node, odrive::Cmd::GetError);
    ASSERT_EQ(requests.size(), 1u);
    EXPECT_TRUE(requests[0].rtr);
  }
  run(250);
  EXPECT_EQ(bridge_.message(), "errors: node 1 (joint 1) IDLE, errors none; node 2 (joint 2) IDLE, errors none; "
                               "node 3 (joint 3) IDLE, errors none");
}

TEST_F(OdriveBringUpTest, CalibrateRunsTheFullSequenceOnOneAxisUntilItIsIdleAgain) {
  start();
  bridge_.calibrate(2, now_);
  const auto requests = framesOf(bridge_can_.takeSent(), 2, odrive::Cmd::SetAxisState);
  ASSERT_EQ(requests.size(), 1u);
  expectFrame(requests[0], 0x047, 4, {0x03, 0, 0, 0, 0, 0, 0, 0});  // FULL_CALIBRATION_SEQUENCE = 3
  run(300);
  EXPECT_STREQ(bridge_.axis(1).state_name, "FULL_CALIBRATION_SEQUENCE");
  EXPECT_STREQ(bridge_.axis(0).state_name, "IDLE") << "only the joint asked for";
  run(static_cast<int>(OdriveEmulator::kCalibration_ns / kMs));
  EXPECT_STREQ(bridge_.axis(1).state_name, "IDLE");
}

TEST_F(OdriveBringUpTest, EveryStepIsRefusedWhileArmedAndOdriveHasNoSetZero) {
  armWithEmulator();
  bridge_can_.clearSent();
  bridge_.calibrate(1, now_);
  EXPECT_TRUE(framesOf(bridge_can_.takeSent(), 1, odrive::Cmd::SetAxisState).empty());
  EXPECT_EQ(bridge_.message(),
            "refused: 'calibrate' is a bring-up step and needs the bridge disarmed (armctl bridge disarm)");
  EXPECT_EQ(bridge_.state(), BridgeState::Armed);
  bridge_.scan(now_);
  EXPECT_TRUE(startsWith(bridge_.message(), "refused: 'scan'"));
  bridge_.readErrors(now_);
  EXPECT_TRUE(startsWith(bridge_.message(), "refused: 'errors'"));
  bridge_.disarm(now_, "for bring-up");
  bridge_.setZero(1, now_);
  EXPECT_TRUE(startsWith(bridge_.message(), "refused: odrive keeps its zero")) << bridge_.message();
}

class MitBringUpTest : public MitBridgeTest {
 protected:
  MitBringUpTest() { bridge_.disarm(now_, "disarmed at start"); }  // as arm-bridge starts without --arm
};

TEST_F(MitBringUpTest, SetZeroTakesThePresentPositionAfterTheDrivesPause) {
  plant_.position_rad = JointVector(0.4, -0.2, 0.1);
  run(5);
  ASSERT_TRUE(state_.has_value());
  EXPECT_NEAR(state_->position[0], 0.4, 1e-3);
  bridge_.setZero(1, now_);
  const std::vector<CanFrame> sent = bridge_can_.takeSent();
  ASSERT_EQ(sent.size(), 1u);
  EXPECT_TRUE(can::mit::isSpecialFrame(sent[0]) && sent[0].data[7] == 0xFE && sent[0].id == 1u);
  const double q1_at_zero = plant_.position_rad[0];  // the drive takes it at its answer, in the next tick
  tick();
  const int states = states_received_;
  run(900);
  EXPECT_EQ(states_received_, states) << "the drive pauses: no round of answers, no state";
  run(200);
  EXPECT_EQ(bridge_.state(), BridgeState::Idle) << bridge_.message();
  EXPECT_GT(states_received_, states) << "then it answers again";
  // The unpowered arm falls meanwhile: joint 1 reads its travel since the zero, the others their own angle, within
  // a tick's motion.
  EXPECT_NEAR(state_->position[0], plant_.position_rad[0] - q1_at_zero, 0.02);
  EXPECT_NEAR(state_->position[1], plant_.position_rad[1], 0.02);
}

TEST_F(MitBringUpTest, ScanProbesEveryIdAndMitHasNoCalibrationOverCan) {
  run(5);
  bridge_.scan(now_);
  EXPECT_EQ(bridge_can_.takeSent().size(), 63u) << "a zero command to each id from 1 to 63";
  run(600);
  EXPECT_EQ(bridge_.message(), "scan: nodes heard on vcan0: 1, 2, 3; configured and silent: none");
  bridge_.calibrate(1, now_);
  EXPECT_TRUE(startsWith(bridge_.message(), "refused: mit drives are not calibrated over CAN")) << bridge_.message();
}

}  // namespace
}  // namespace arm::test
