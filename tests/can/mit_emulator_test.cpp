// The plant's MIT drive emulator on its own: it answers only what it is sent, on the configured id, keeps its last
// command across motor mode (the kick a zero command prevents), wraps its answers, and times out if told to.
#include <gtest/gtest.h>

#include "arm_can/mit_mode.hpp"
#include "arm_loop/clock.hpp"
#include "fake_can_bus.hpp"
#include "mit_emulator.hpp"

namespace arm::test {
namespace {

namespace mit = can::mit;
using can::CanFrame;

class MitEmulatorTest : public ::testing::Test {
 protected:
  explicit MitEmulatorTest(const std::string& toml = "[can]\nprotocol = \"mit\"\n")
      : config_(parseConfig(toml, "mit_emulator_test.toml")),
        host_(network_.addEndpoint("host")),
        drive_can_(network_.addEndpoint("drives")),
        drives_(config_.plant.can, config_.can, drive_can_) {}

  void deliver(int64_t now_ns) {
    CanFrame f;
    while (drive_can_.receive(f)) drives_.onFrame(f, now_ns);
    drives_.sendAnswers(state_);
  }
  mit::Command command(double torque) {
    mit::Command c;
    c.torque_Nm = torque;
    return c;
  }

  SystemConfig config_;
  can::testing::FakeCanNetwork network_;
  can::testing::FakeCanEndpoint& host_;
  can::testing::FakeCanEndpoint& drive_can_;
  MitEmulator drives_;
  JointState state_;
  mit::Ranges ak80_9_ = *mit::presetNamed("AK80-9");
};

TEST_F(MitEmulatorTest, AnswersOnlyWhatIsSentToItOnTheMasterId) {
  deliver(0);
  EXPECT_TRUE(host_.sent().empty());
  CanFrame f;
  EXPECT_FALSE(host_.receive(f)) << "nothing without a command";
  state_.position_rad = JointVector(0.3, -1.0, 2.0);
  ASSERT_TRUE(host_.send(mit::zeroCommand(2, ak80_9_)));
  deliver(0);
  ASSERT_TRUE(host_.receive(f));
  EXPECT_EQ(f.id, 0u) << "on master id 0";
  EXPECT_EQ(f.len, 8);
  const auto reply = mit::decodeReply(f, ak80_9_);
  ASSERT_TRUE(reply.has_value());
  EXPECT_EQ(reply->driver_id, 2);
  EXPECT_NEAR(reply->position_rad, -1.0, 25.0 / 65535);
  EXPECT_FALSE(host_.receive(f)) << "one answer for one frame";
  ASSERT_TRUE(host_.send(mit::zeroCommand(7, ak80_9_)));  // no such motor
  deliver(0);
  EXPECT_FALSE(host_.receive(f));
}

class MitEmulatorOnMotorIdTest : public MitEmulatorTest {
 protected:
  MitEmulatorOnMotorIdTest()
      : MitEmulatorTest("[can]\nprotocol = \"mit\"\n[can.mit]\nreply_id = \"motor\"\n[plant.can]\nmit_reply_dlc = 6\n") {}
};

TEST_F(MitEmulatorOnMotorIdTest, AnswersOnItsOwnIdWithSixBytes) {
  ASSERT_TRUE(host_.send(mit::enterMotorMode(3)));
  deliver(0);
  CanFrame f;
  ASSERT_TRUE(host_.receive(f));
  EXPECT_EQ(f.id, 3u);
  EXPECT_EQ(f.len, 6);
  EXPECT_EQ(f.data[0], 3);
}

TEST_F(MitEmulatorTest, KeepsItsLastCommandSoEnteringMotorModeWithoutAZeroCommandKicks) {
  ASSERT_TRUE(host_.send(mit::encodeCommand(1, command(5.0), ak80_9_)));  // an old command, while resting
  deliver(0);
  EXPECT_EQ(drives_.actuation(0).torque_Nm[0], 0.0) << "no torque out of motor mode";
  ASSERT_TRUE(host_.send(mit::enterMotorMode(1)));
  deliver(0);
  EXPECT_NEAR(drives_.actuation(0).torque_Nm[0], 5.0, 36.0 / 4095) << "entered naively: the old command acts";
  ASSERT_TRUE(host_.send(mit::exitMotorMode(1)));
  ASSERT_TRUE(host_.send(mit::zeroCommand(1, ak80_9_)));
  ASSERT_TRUE(host_.send(mit::enterMotorMode(1)));
  deliver(0);
  EXPECT_NEAR(drives_.actuation(0).torque_Nm[0], 0.0, 36.0 / 4095) << "a zero command first: no kick";
  EXPECT_TRUE(drives_.axis(0).motor_mode);
}

TEST_F(MitEmulatorTest, AppliesTheImpedanceLawFromTheJointSide) {
  mit::Command c;
  c.position_rad = 0.4;
  c.velocity_rad_s = 0.0;
  c.kp = 50.0;
  c.kd = 1.0;
  c.torque_Nm = 0.5;
  ASSERT_TRUE(host_.send(mit::enterMotorMode(1)));
  ASSERT_TRUE(host_.send(mit::encodeCommand(1, c, ak80_9_)));
  deliver(0);
  const ActuatorCommand a = drives_.actuation(0);
  const JointVector q(0.1, 0.0, 0.0);
  const JointVector w(0.2, 0.0, 0.0);
  // 0.5 + 50 (0.4 - 0.1) + 1 (0 - 0.2) = 15.3 N m, within the quantisation of each field
  EXPECT_NEAR(a.effortAt(q, w)[0], 15.3, 0.05);
}

TEST_F(MitEmulatorTest, ItsAnswersWrapAtTheRangeEnds) {
  state_.position_rad = JointVector(12.5 + 0.5, 0.0, 0.0);  // past +12.5 rad
  ASSERT_TRUE(host_.send(mit::zeroCommand(1, ak80_9_)));
  deliver(0);
  CanFrame f;
  ASSERT_TRUE(host_.receive(f));
  const auto reply = mit::decodeReply(f, ak80_9_);
  ASSERT_TRUE(reply.has_value());
  EXPECT_NEAR(reply->position_rad, -12.5 + 0.5, 0.01) << "the 16 bits wrapped round to the other end";
}

class MitEmulatorTimeoutTest : public MitEmulatorTest {
 protected:
  MitEmulatorTimeoutTest() : MitEmulatorTest("[can]\nprotocol = \"mit\"\n[plant.can]\nmit_timeout_ms = 20.0\n") {}
};

TEST_F(MitEmulatorTimeoutTest, ACanTimeoutZeroesTheCommandButStaysInMotorMode) {
  ASSERT_TRUE(host_.send(mit::enterMotorMode(1)));
  ASSERT_TRUE(host_.send(mit::encodeCommand(1, command(3.0), ak80_9_)));
  deliver(0);
  EXPECT_NEAR(drives_.actuation(msToNs(19.0)).torque_Nm[0], 3.0, 36.0 / 4095);
  EXPECT_EQ(drives_.actuation(msToNs(21.0)).torque_Nm[0], 0.0);
  EXPECT_TRUE(drives_.axis(0).motor_mode);
}

}  // namespace
}  // namespace arm::test
