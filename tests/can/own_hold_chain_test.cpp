// The bridge's own reflex end to end, in-process, on both protocols: a real BridgeNode, frames on a fake CAN bus, the
// plant's emulated drives and the simulated arm under gravity. A controller starved of CPU answers every state five
// states late, and its late answers would let the arm fall (zero torque): the bridge names loop_delay, every drive
// holds its own position with gravity fed forward, and the arm stays where it was. A whole window of answers on time
// lets go.
#include <arm/joint_command_t.hpp>
#include <arm/joint_state_t.hpp>
#include <gtest/gtest.h>

#include <optional>

#include "arm_lcm/message_conversions.hpp"
#include "arm_math/dynamics_config.hpp"
#include "drive_chain.hpp"

namespace arm::test {
namespace {

constexpr int kLateBy = 5;

class OwnHoldChainTest : public ::testing::TestWithParam<const char*> {
 protected:
  explicit OwnHoldChainTest(const std::string& more_toml = "") : chain_(GetParam(), "own_hold_chain_test.toml", more_toml) {}

  // On time: a drive-side hold of q_start with the model's gravity. Late: answers the state kLateBy before the newest
  // with zero torque, which would let the arm fall.
  // `silent`: no answer at all, as from a controller that died.
  void tick(bool late, bool silent = false) {
    chain_.tick([&] {
      if (silent || !state_ || state_->seq == newest_seen_) return;
      newest_seen_ = state_->seq;
      ActuatorCommand c;
      if (!late) {
        c.position_ref_rad = q_start_;
        c.stiffness_Nm_rad = JointVector(40.0, 20.0, 2.0);
        c.damping_Nm_s_rad = JointVector(4.0, 2.0, 0.2);
        c.torque_Nm = model_->motionBias(q_start_, JointVector::Zero());
      }
      ASSERT_TRUE(chain_.publishCommand(late ? state_->seq - kLateBy : state_->seq, c));
    });
    if (state_ && state_->reflex_hold && !hold_seen_) {
      hold_seen_ = true;
      q_at_hold_ = toJointVector(state_->position);
    }
  }

  JointVector truth() const { return chain_.truth().position_rad; }
  JointVector speed() const { return chain_.truth().velocity_rad_s; }

  // Armed, the arm held at q_start on time for 3 s, then answers late until the bridge holds (at most 200 states).
  void armThenStarve() {
    bridge_.arm(chain_.chain.clock.monotonicNs());
    for (int i = 0; i < 2000 && bridge_.state() != BridgeState::Armed; ++i) tick(false);
    ASSERT_EQ(bridge_.state(), BridgeState::Armed) << bridge_.message();
    for (int i = 0; i < 3000; ++i) tick(false);
    ASSERT_FALSE(bridge_.ownHold().holding()) << "answers on time never hold";
    ASSERT_LT((truth() - q_start_).cwiseAbs().maxCoeff(), 5e-3);
    for (late_states_ = 0; !bridge_.ownHold().holding() && late_states_ < 200; ++late_states_) tick(true);
    ASSERT_TRUE(bridge_.ownHold().holding());
  }
  void expectHeldWhereTheHoldBegan() {
    ASSERT_TRUE(hold_seen_);
    EXPECT_LT(speed().cwiseAbs().maxCoeff(), 1e-3) << "at rest";
    for (int j = 0; j < kNumJoints; ++j) {
      // The late zero torque acted for about 50 ms before the trip; the hold brings the arm back to where it was
      // then, within the codecs' resolution (MIT's 16-bit position, 12-bit torque): gravity is fed forward.
      EXPECT_NEAR(truth()[j], q_at_hold_[j], 5e-3) << GetParam() << ", joint " << j + 1;
      EXPECT_NEAR(truth()[j], q_start_[j], 0.06) << GetParam() << ", joint " << j + 1 << ": zero torque would fall";
    }
  }

  DriveChain chain_;
  int late_states_ = 0;
  BridgeNode& bridge_ = chain_.bridge();
  BridgeListener& listener_ = chain_.listener;
  std::optional<arm::joint_state_t>& state_ = listener_.state;
  std::unique_ptr<DynamicsModel> model_ = makeDynamicsModel(chain_.config().dynamics);
  int64_t newest_seen_ = -1;
  bool hold_seen_ = false;
  JointVector q_at_hold_ = JointVector::Zero();
  JointVector q_start_{0.5, -0.8, 0.3};
};

TEST_P(OwnHoldChainTest, LateAnswersPutEveryDriveIntoItsOwnHoldAndTheArmStaysUntilTheyComeOnTime) {
  // Starved: more than 50 of the window's 100 states run on late answers, so the 51st late state trips.
  armThenStarve();
  const LoopDelayConfig& watch = bridge_.ownHold().watch().config();
  ASSERT_EQ(watch.worst_case_delay_ticks, 0);
  EXPECT_LE(late_states_, watch.late_or_lost_limit + kLateBy + 2) << "it trips on the first state past the limit";
  ASSERT_TRUE(listener_.status.has_value());
  EXPECT_EQ(listener_.status->reflex, "loop_delay") << "published at once";
  EXPECT_EQ(listener_.status->reflex_value, watch.late_or_lost_limit + 1);
  EXPECT_EQ(listener_.status->reflex_threshold, watch.late_or_lost_limit);
  EXPECT_EQ(listener_.status->loop_delay_trips, 1);
  EXPECT_EQ(listener_.status->state, "armed");

  // Held for two seconds while the answers stay late: the arm does not sag, and the state says who holds it.
  for (int i = 0; i < 2000; ++i) tick(true);
  EXPECT_TRUE(state_->reflex_hold);
  EXPECT_EQ(state_->command_seq, -1) << "no command of the controller's applies";
  expectHeldWhereTheHoldBegan();
  EXPECT_EQ(bridge_.state(), BridgeState::Armed);

  // On time again: a whole window of states lets go, and the controller's commands apply again.
  int on_time = 0;
  while (bridge_.ownHold().holding() && on_time < 500) {
    tick(false);
    ++on_time;
  }
  EXPECT_FALSE(bridge_.ownHold().holding());
  EXPECT_GE(on_time, watch.window_ticks);
  EXPECT_LE(on_time, watch.window_ticks + 3);
  EXPECT_EQ(listener_.status->reflex, "");
  EXPECT_EQ(listener_.status->loop_delay_trips, 1);
  for (int i = 0; i < 3000; ++i) tick(false);
  EXPECT_FALSE(state_->reflex_hold);
  EXPECT_GE(state_->command_seq, 0);
  EXPECT_LT((truth() - q_start_).cwiseAbs().maxCoeff(), 5e-3) << "the controller's hold of q_start again";
}

TEST_P(OwnHoldChainTest, ASilentControllerLeavesTheHoldInForceUntilTheIdleTimeoutDisarms) {
  armThenStarve();
  const int64_t idle_ms = static_cast<int64_t>(chain_.config().bridge.idle_timeout_ms);
  ASSERT_EQ(idle_ms, 250);
  // It answered late, then dies: past the command timeout (50 ms) the hold stays, no zero torque.
  for (int i = 0; i < idle_ms - 20; ++i) tick(false, /*silent=*/true);
  EXPECT_TRUE(bridge_.ownHold().holding());
  EXPECT_EQ(bridge_.state(), BridgeState::Armed);
  EXPECT_TRUE(state_->reflex_hold);
  for (int j = 0; j < kNumJoints; ++j) {
    // Still settling from the fall before the trip, but held: zero torque would have dropped it half a radian by now.
    EXPECT_NEAR(truth()[j], q_at_hold_[j], 0.03) << GetParam() << ", joint " << j + 1;
  }
  // Then the idle timeout sends every axis to IDLE: nothing holds it any more.
  for (int i = 0; i < 40; ++i) tick(false, /*silent=*/true);
  EXPECT_EQ(bridge_.state(), BridgeState::Idle) << bridge_.message();
  EXPECT_FALSE(bridge_.ownHold().holding());
  EXPECT_FALSE(state_->reflex_hold);
}

INSTANTIATE_TEST_SUITE_P(BothProtocols, OwnHoldChainTest, ::testing::Values("odrive", "mit"));

// With safety.on_limit = "refuse" and torque limits that the hold's damping passes while the arm still falls: the hold
// is clamped to them, not refused (which would be zero torque, and the arm would drop just when it is to be held).
// The arm starts at q_start, so that the controller's own hold there is within them (gravity 2.6 N m on joint 1; the
// hold's damping at the trip asks about 8).
class OwnHoldRefusePolicyTest : public OwnHoldChainTest {
 protected:
  OwnHoldRefusePolicyTest() : OwnHoldChainTest("torque_limit_Nm = [6.0, 6.0, 6.0]\n[safety]\non_limit = \"refuse\"\n"
                                           "[plant]\ninitial_position_rad = [0.5, -0.8, 0.3]\n") {}
};

TEST_P(OwnHoldRefusePolicyTest, TheHoldIsClampedToTheTorqueLimitsNotRefused) {
  ASSERT_EQ(chain_.config().safety.on_limit, LimitPolicy::Refuse);
  armThenStarve();
  for (int i = 0; i < 2000; ++i) tick(true);
  expectHeldWhereTheHoldBegan();
}

INSTANTIATE_TEST_SUITE_P(BothProtocols, OwnHoldRefusePolicyTest, ::testing::Values("odrive", "mit"));

}  // namespace
}  // namespace arm::test
