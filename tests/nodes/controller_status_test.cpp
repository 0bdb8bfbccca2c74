// ControllerStatus on its own, on memq:// and a test clock: the mode it shows (the logic's, or "rejected" for a
// while after a refused target), and the message made from a code only when the status is published.
#include <arm/controller_status_t.hpp>
#include <gtest/gtest.h>

#include <string>

#include "arm_config/config.hpp"
#include "arm_lcm/lcm_bus.hpp"
#include "arm_lcm/message_checks.hpp"
#include "arm_loop/loop_clock.hpp"
#include "controller_status.hpp"

namespace arm {
namespace {

class StatusWriter : public ::testing::Test {
 protected:
  StatusWriter()
      : controller_(motionControllerConfig(config_)),
        reflexes_(ReflexSettings{}, motionControllerConfig(config_), 0),
        intake_(channels_, controller_, drops_),
        motion_(channels_, controller_, intake_, reflexes_, drops_),
        status_(config_, channels_, bus_, loop_clock_,
                {controller_, intake_, motion_, reflexes_, drops_, latency_, counters_}) {
    bus_.subscribe(channels_.controller_status, [this](const uint8_t* d, size_t n, int64_t) {
      ASSERT_TRUE(last_.decode(d, 0, static_cast<int>(n)) == static_cast<int>(n));
      ++received_;
    }, LcmBus::Delivery::Each);
  }

  // The status published now, as a reader gets it.
  const arm::controller_status_t& published() {
    status_.publish(clock_.monotonicNs());
    while (bus_.handleReady() > 0) {
    }
    return last_;
  }
  void firstState() {
    const JointVector zero = JointVector::Zero();
    controller_.update(zero, zero, zero, true, 0.0);
    counters_.states_received = 1;
  }

  SystemConfig config_ = parseConfig("", "defaults");
  Channels channels_ = Channels::withPrefix("");
  ManualClock clock_;
  LoopClock loop_clock_{clock_};
  LcmBus bus_{"memq://"};
  MotionController controller_;
  ReflexGuard reflexes_;
  DropReporter drops_;
  TargetIntake intake_;
  MotionCommands motion_;
  LatencyHistogram latency_;
  ControllerCounters counters_;
  ControllerStatus status_;
  arm::controller_status_t last_;
  int received_ = 0;
};

TEST(StatusModes, NamesAreTheContractsWords) {
  EXPECT_STREQ(toString(StatusMode::Idle), "idle");
  EXPECT_STREQ(toString(StatusMode::Moving), "moving");
  EXPECT_STREQ(toString(StatusMode::Holding), "holding");
  EXPECT_STREQ(toString(StatusMode::Rejected), "rejected");
  EXPECT_STREQ(toString(StatusMode::Fault), "fault");
}

TEST_F(StatusWriter, BeforeTheFirstStateTheMessageSaysWhatItWaitsFor) {
  status_.noteWords("something noted before any state");
  EXPECT_EQ(published().mode, "idle");
  EXPECT_EQ(last_.message, "waiting for ARM_STATE");
  EXPECT_EQ(received_, 1);
}

TEST_F(StatusWriter, ARefusedTargetShowsRejectedForItsDisplayTimeThenTheMode) {
  firstState();
  TargetDecisionRecord refused;
  refused.kind = TargetKind::Pose;
  refused.id = 42;
  refused.refusal = Refusal::NonFinite;
  status_.noteDecision(refused, clock_.monotonicNs());
  EXPECT_TRUE(status_.changed(clock_.monotonicNs()));
  EXPECT_EQ(published().mode, "rejected");
  EXPECT_EQ(last_.message, "pose target is not finite (NaN or Inf)");
  EXPECT_EQ(last_.last_rejection, "pose target is not finite (NaN or Inf)");
  EXPECT_FALSE(status_.changed(clock_.monotonicNs()));
  clock_.advance(static_cast<int64_t>(config_.controller.rejected_display_s * 1e9));
  EXPECT_TRUE(status_.changed(clock_.monotonicNs())) << "the display time is over";
  EXPECT_EQ(published().mode, "idle");
  EXPECT_EQ(last_.last_rejection, "pose target is not finite (NaN or Inf)") << "the last refusal stays in its field";
}

TEST_F(StatusWriter, AnAcceptedTargetEndsTheRejectedDisplay) {
  firstState();
  TargetDecisionRecord refused;
  refused.kind = TargetKind::Joint;
  refused.refusal = Refusal::SupersededByStop;
  status_.noteDecision(refused, clock_.monotonicNs());
  ASSERT_EQ(published().mode, "rejected");
  TargetDecisionRecord accepted;
  accepted.kind = TargetKind::Joint;
  accepted.accepted = true;
  accepted.text = "straight line in joint space";
  status_.noteDecision(accepted, clock_.monotonicNs());
  EXPECT_EQ(published().mode, "idle");
  EXPECT_EQ(last_.message, "straight line in joint space");
}

TEST_F(StatusWriter, AStaleStateIsACodeWhoseWordsAreMadeWhenPublished) {
  firstState();
  controller_.enterFault();
  status_.noteStateStale(123);
  EXPECT_EQ(published().mode, "fault");
  EXPECT_EQ(last_.message, "stale state: no ARM_STATE for 123 ms (controller.state_timeout_ms = " +
                               std::to_string(static_cast<int>(config_.controller.state_timeout_ms)) +
                               "); no commands until states come again");
  status_.noteStateFreshAgain(456);
  EXPECT_EQ(std::string(status_.words()),
            "ARM_STATE fresh again after 456 ms: resuming from the measured state (a move starts again from here)");
}

}  // namespace
}  // namespace arm
