// ARM_DRIVE_TORQUE end to end, in-process: the plant's emulated ODrive axes send Get_Torques every
// plant.can.torques_msg_rate_ms of its steps, and a real BridgeNode publishes each as an arm::drive_torque_t, joint
// side, stamped on ARM_STATE's clock after the state it follows (drive_chain.hpp: fake CAN bus, memq:// LCM, the test's
// clock). The joints have gears and a reversed direction, so that the motor <-> joint mapping shows.
#include <arm/drive_torque_t.hpp>
#include <arm/joint_state_t.hpp>
#include <gtest/gtest.h>

#include <cmath>
#include <cstdio>
#include <map>
#include <optional>
#include <string>
#include <vector>

#include "arm_can/odrive_cansimple.hpp"
#include "arm_lcm/message_checks.hpp"
#include "drive_chain.hpp"

namespace arm::test {
namespace {

constexpr int64_t kStampBeforeWakeUp_ns = 250'000;  // the kernel's receive stamp, a quarter tick before the wake-up
const JointVector kCommand(2.9, 1.9, 0.1);          // about gravity, so that the arm stays near its start

class DriveTorqueChainTest : public ::testing::Test {
 protected:
  explicit DriveTorqueChainTest(const std::string& plant_can = "")
      : chain_("odrive", "drive_torque_chain_test.toml",
               "gear_ratios = [9.0, 6.0, 1.0]\ndirections = [1, -1, 1]\n[plant.can]\n" + plant_can) {
    chain_.chain.lcm.subscribe(chain_.chain.channels.drive_torque, [this](const uint8_t* data, size_t size, int64_t) {
      arm::drive_torque_t report;
      ASSERT_FALSE(decodeAndCheck(report, data, size).has_value()) << "a report that does not pass its own check";
      reports_.push_back(report);
    }, LcmBus::Delivery::Each);
  }

  // One tick; then what the plant applied over it and the state the bridge published in it.
  void tick() {
    chain_.chain.can.network.setTime(chain_.chain.clock.monotonicNs() + DriveChain::kTickNs - kStampBeforeWakeUp_ns);
    chain_.tick([this] {
      if (!commanding_ || !state_ || state_->seq == answered_) return;
      answered_ = state_->seq;
      ASSERT_TRUE(chain_.publishCommand(state_->seq, ActuatorCommand::pureTorque(kCommand)));
    });
    if (!state_) return;
    applied_[state_->seq] = chain_.plant.arm().measuredTorque();
    state_utime_[state_->seq] = state_->utime;
  }
  void armAndCommand() {
    bridge_.arm(chain_.chain.clock.monotonicNs());
    for (int i = 0; i < 400 && bridge_.state() != BridgeState::Armed; ++i) tick();
    ASSERT_EQ(bridge_.state(), BridgeState::Armed) << bridge_.message();
    commanding_ = true;
    for (int i = 0; i < 20; ++i) tick();  // the command in force
    reports_.clear();
    reports_before_ = bridge_.torqueReports();
  }

  DriveChain chain_;
  BridgeNode& bridge_ = chain_.bridge();
  std::optional<arm::joint_state_t>& state_ = chain_.listener.state;
  std::vector<arm::drive_torque_t> reports_;  // since armAndCommand()
  int64_t reports_before_ = 0;               // the bridge's count then
  std::map<int64_t, JointVector> applied_;    // by state seq: the plant's torque over the tick of that state
  std::map<int64_t, int64_t> state_utime_;    // by state seq
  bool commanding_ = false;
  int64_t answered_ = -1;
};

TEST_F(DriveTorqueChainTest, EachJointsDriveTorqueComesEveryTenTicksAsThePlantAppliedIt) {
  armAndCommand();
  for (int i = 0; i < 200; ++i) tick();
  ASSERT_GE(reports_.size(), 3u * 19);
  ASSERT_LE(reports_.size(), 3u * 21);
  std::map<int, int64_t> last_seq;
  for (const arm::drive_torque_t& r : reports_) {
    SCOPED_TRACE("joint " + std::to_string(r.joint) + " after state " + std::to_string(r.state_seq));
    ASSERT_GE(r.joint, 0);
    ASSERT_LT(r.joint, kNumJoints);
    if (last_seq.count(r.joint) > 0) EXPECT_EQ(r.state_seq - last_seq[r.joint], 10) << "every 10 plant ticks";
    last_seq[r.joint] = r.state_seq;
    // The torque the plant applied over the tick whose state the report follows, as ARM_STATE of the LCM plant
    // would carry it: through float32 on the wire (motor side) and back, so within one float32 ulp of it.
    ASSERT_EQ(applied_.count(r.state_seq), 1u);
    const double applied = applied_[r.state_seq][r.joint];
    EXPECT_NEAR(r.torque, applied, std::ldexp(std::abs(applied), -23));
    // The command, which went as float32 too (Set_Input_Torque), and is the drive's target.
    EXPECT_NEAR(applied, kCommand[r.joint], std::ldexp(std::abs(kCommand[r.joint]), -23)) << "a pure torque";
    EXPECT_NEAR(r.torque_target, applied, std::ldexp(std::abs(applied), -23));
    // On the states' clock, stamped when it was received: with the state it follows, before the next one.
    ASSERT_EQ(state_utime_.count(r.state_seq + 1), 1u);
    EXPECT_GE(r.utime, state_utime_[r.state_seq]);
    EXPECT_LT(r.utime, state_utime_[r.state_seq + 1]);
  }
  EXPECT_EQ(last_seq.size(), 3u) << "every joint reports";
  // The bridge's receive stamp, not its wake-up: the state's utime is made from the same stamp.
  const arm::drive_torque_t& last = reports_.back();
  EXPECT_EQ(last.utime, state_utime_[last.state_seq]);
  EXPECT_EQ(bridge_.torqueReports() - reports_before_, static_cast<int64_t>(reports_.size()));
  EXPECT_EQ(bridge_.state(), BridgeState::Armed) << bridge_.message();
}

TEST_F(DriveTorqueChainTest, ReportsFromANodeThatIsNoneOfOursOrMalformedOnesPublishNothing) {
  armAndCommand();
  const int64_t before = bridge_.torqueReports();
  const int64_t now = chain_.chain.clock.monotonicNs();
  bridge_.publishStatus(now);
  bridge_.handleLcm(now);
  ASSERT_TRUE(chain_.listener.status.has_value());
  const int64_t malformed_before = chain_.listener.status->malformed_frames;
  EXPECT_EQ(chain_.listener.status->torque_reports, before);
  auto& other = chain_.chain.can.network.addEndpoint("another drive");
  ASSERT_TRUE(other.send(can::odrive::encodeTorques(9, {1.0f, 1.0f})));  // node 9: none of ours
  can::CanFrame nan = can::odrive::encodeTorques(2, {1.0f, 1.0f});  // node 2, ours, but its estimate NaN:
  nan.data[6] = 0xC0;                                                // 0x7FC00000 -> 00 00 C0 7F
  nan.data[7] = 0x7F;
  ASSERT_TRUE(other.send(nan));
  bridge_.receiveFrames(now);
  bridge_.publishStatus(now);
  bridge_.handleLcm(now);
  EXPECT_EQ(bridge_.torqueReports(), before);
  EXPECT_TRUE(reports_.empty());
  EXPECT_EQ(chain_.listener.status->malformed_frames, malformed_before + 1) << "ours, counted as malformed";
  EXPECT_EQ(chain_.listener.status->torque_reports, before);
}

class DriveTorqueOffChainTest : public DriveTorqueChainTest {
 protected:
  DriveTorqueOffChainTest() : DriveTorqueChainTest("torques_msg_rate_ms = 0\n") {}
};

TEST_F(DriveTorqueOffChainTest, WithTheRateAtZeroNoneCome) {
  armAndCommand();
  for (int i = 0; i < 200; ++i) tick();
  EXPECT_TRUE(reports_.empty());
  EXPECT_EQ(bridge_.torqueReports(), 0);
  EXPECT_EQ(bridge_.state(), BridgeState::Armed) << bridge_.message();
}

// The bus load the bridge measures, with the reports and without, against the frames worked out by hand
// (bus_load.hpp: 47 + 8 n bits and worst-case stuffing per frame).
constexpr int kDlc4 = 47 + 32 + 16;  // 95 bits: Set_Input_Torque
constexpr int kDlc8 = 47 + 64 + 24;  // 135 bits: estimates, heartbeats, Get_Torques

TEST_F(DriveTorqueChainTest, TheReportsAtTenMillisecondsAddFourPercentOfAMegabit) {
  armAndCommand();
  for (int i = 0; i < 2100; ++i) tick();
  const double load = bridge_.busLoad(chain_.chain.clock.monotonicNs());
  // Per tick, per joint: one torque frame and one estimate; heartbeats at 10 Hz; Get_Torques at 100 Hz.
  const double expected = (3 * 1000.0 * (kDlc4 + kDlc8) + 3 * 10.0 * kDlc8 + 3 * 100.0 * kDlc8) / 1e6;
  std::printf("ODrive, 3 joints at 1 kHz with Get_Torques every 10 ms: bus load %.1f %% of 1 Mbit/s (by hand %.1f %%, "
              "of which Get_Torques %.2f %%)\n", 100 * load, 100 * expected, 100 * 3 * 100.0 * kDlc8 / 1e6);
  EXPECT_NEAR(load, expected, 0.01);
}

TEST_F(DriveTorqueOffChainTest, WithoutTheReportsTheLoadIsTheTorquesEstimatesAndHeartbeats) {
  armAndCommand();
  for (int i = 0; i < 2100; ++i) tick();
  const double load = bridge_.busLoad(chain_.chain.clock.monotonicNs());
  const double expected = (3 * 1000.0 * (kDlc4 + kDlc8) + 3 * 10.0 * kDlc8) / 1e6;
  std::printf("ODrive, 3 joints at 1 kHz without Get_Torques: bus load %.1f %% of 1 Mbit/s (by hand %.1f %%; Get_Torques "
              "at 1 kHz would add %.1f %%)\n", 100 * load, 100 * expected, 100 * 3 * 1000.0 * kDlc8 / 1e6);
  EXPECT_NEAR(load, expected, 0.01);
}

}  // namespace
}  // namespace arm::test
