// arm-plant's own loop_delay reflex in the node, free-running: commands answering states older than
// controller.worst_case_delay_ticks, in more than half a window, put the brakes on, the state says so (reflex_hold)
// and the status names it; a controller that then falls silent times out, the brakes come off with the reflex, and
// the state no longer says the arm is held.
#include <arm/joint_command_t.hpp>
#include <arm/joint_state_t.hpp>
#include <arm/plant_status_t.hpp>
#include <gtest/gtest.h>

#include <optional>

#include "arm_lcm/message_conversions.hpp"
#include "arm_loop/loop_clock.hpp"
#include "plant_node.hpp"

namespace arm {
namespace {

class PlantLoopWatchNode : public ::testing::Test {
 protected:
  PlantLoopWatchNode()
      : config_(parseConfig("", "plant_loop_watch_test.toml")),
        channels_(Channels::withPrefix("")),
        bus_("memq://"),
        plant_(config_, PlantOptions{}, bus_, clock_),
        commands_(bus_, channels_.command) {
    bus_.subscribe(channels_.state, [this](const uint8_t* d, size_t n, int64_t) {
      arm::joint_state_t m;
      if (m.decode(d, 0, static_cast<int>(n)) == static_cast<int>(n)) state_ = m;
    });
    bus_.subscribe(channels_.plant_status, [this](const uint8_t* d, size_t n, int64_t) {
      arm::plant_status_t m;
      if (m.decode(d, 0, static_cast<int>(n)) == static_cast<int>(n)) status_ = m;
    });
    plant_.start(clock_.monotonicNs());
  }

  // One millisecond: the plant's tick, then the test's controller answers the newest state `late_by` states late
  // (or not at all), and the plant takes the command in.
  void tick(int late_by, bool silent = false) {
    clock_.advance(1'000'000);
    const int64_t now = clock_.monotonicNs();
    plant_.onTick(1, now);
    bus_.handleReady();
    if (!silent && state_) {
      arm::joint_command_t m;
      m.utime = 1;
      m.seq = ++seq_;
      m.state_seq = state_->seq - late_by;
      sizeForTheArm(m);
      fill(m, ActuatorCommand{});
      ASSERT_TRUE(commands_.publish(m));
    }
    plant_.handleLcm(now);
    bus_.handleReady();
  }
  void publishStatus() {
    plant_.publishStatus(clock_.monotonicNs());
    bus_.handleReady();
  }

  SystemConfig config_;
  Channels channels_;
  ManualClock clock_;
  LcmBus bus_;
  PlantNode plant_;
  Publisher<arm::joint_command_t> commands_;
  std::optional<arm::joint_state_t> state_;
  std::optional<arm::plant_status_t> status_;
  int64_t seq_ = 0;
};

TEST_F(PlantLoopWatchNode, LateCommandsBrakeTheArmAndATimeoutReleasesTheBrakesAndTheReflexTogether) {
  ASSERT_EQ(config_.controller.worst_case_delay_ticks, 0);
  for (int i = 0; i < 200; ++i) tick(0);
  ASSERT_TRUE(state_.has_value());
  EXPECT_FALSE(state_->reflex_hold) << "answers on time never brake";
  EXPECT_GE(state_->command_seq, 0);

  for (int i = 0; i < 100 && !state_->reflex_hold; ++i) tick(5);
  ASSERT_TRUE(state_->reflex_hold) << "more than 50 of 100 ticks on commands five states old";
  EXPECT_EQ(state_->command_seq, -1);
  publishStatus();
  ASSERT_TRUE(status_.has_value());
  EXPECT_EQ(status_->reflex, "loop_delay");
  EXPECT_EQ(status_->loop_delay_trips, 1);

  // The controller dies: past plant.command_timeout_ms the brakes come off (zero torque), and with them the reflex.
  const int timeout_ms = static_cast<int>(config_.plant.command_timeout_ms);
  for (int i = 0; i < timeout_ms + 5; ++i) tick(0, /*silent=*/true);
  EXPECT_FALSE(state_->reflex_hold) << "the state must not say the brakes hold an arm that is let go";
  publishStatus();
  EXPECT_EQ(status_->reflex, "");
  EXPECT_EQ(status_->command_link, "timeout");
}

}  // namespace
}  // namespace arm
