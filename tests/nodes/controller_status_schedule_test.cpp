// The controller's status schedule in its own loop (ControllerNode::startStatusSchedule and onWake), on a test
// clock: at its rate while states come, sent after a command, and still at its rate when they stop, never more
// than a loop period late. Nothing sleeps, so the times are exact.
#include <arm/controller_status_t.hpp>
#include <arm/joint_state_t.hpp>
#include <gtest/gtest.h>

#include <vector>

#include "arm_config/config.hpp"
#include "arm_lcm/channels.hpp"
#include "arm_lcm/lcm_bus.hpp"
#include "arm_lcm/message_checks.hpp"
#include "arm_lcm/message_conversions.hpp"
#include "arm_loop/loop_clock.hpp"
#include "controller_node.hpp"

namespace arm {
namespace {

constexpr int64_t kMs = 1'000'000;

class StatusSchedule : public ::testing::Test {
 protected:
  StatusSchedule() : node_(config_, bus_, clock_), states_(bus_, channels_.state) {
    bus_.subscribe(channels_.controller_status, [this](const uint8_t*, size_t, int64_t) {
      status_ns_.push_back(clock_.monotonicNs());
    }, LcmBus::Delivery::Each);
    sizeForTheArm(state_);
    node_.startStatusSchedule(clock_.monotonicNs());
  }

  // One period of the loop with a state: the wake-up, then the state and what it made the node send.
  void tickWithState() {
    clock_.advance(kMs);
    state_.seq = seq_++;
    state_.utime = 1'000 * state_.seq;
    states_.publish(state_);
    node_.onWake(clock_.monotonicNs());
    while (node_.handleLcm(clock_.monotonicNs()) > 0) {
    }
  }

  // The loop without states: it sleeps for as long as onWake() allows, and wakes.
  void wakeWithoutStates() {
    const int wait_ms = node_.onWake(clock_.monotonicNs());
    ASSERT_GT(wait_ms, 0);
    while (node_.handleLcm(clock_.monotonicNs()) > 0) {
    }
    clock_.advance(wait_ms * kMs);
  }

  int64_t largestGap(size_t from) const {
    int64_t gap = 0;
    for (size_t i = from + 1; i < status_ns_.size(); ++i) gap = std::max(gap, status_ns_[i] - status_ns_[i - 1]);
    return gap;
  }

  SystemConfig config_;  // a status at 20 Hz, the loop at 1 kHz
  Channels channels_ = Channels::withPrefix("");
  ManualClock clock_;
  LcmBus bus_{"memq://"};
  ControllerNode node_;
  Publisher<arm::joint_state_t> states_;
  arm::joint_state_t state_;
  int64_t seq_ = 0;
  std::vector<int64_t> status_ns_;  // when each status was taken in
};

TEST_F(StatusSchedule, AtItsRateWhileStatesComeAndAfterTheyStop) {
  for (int i = 0; i < 1000; ++i) tickWithState();
  const size_t with_states = status_ns_.size();
  EXPECT_GE(with_states, 20u) << "20 Hz over a second of states";
  EXPECT_LE(with_states, 23u) << "and not more, bar the changes of mode";
  EXPECT_LE(largestGap(1), 50 * kMs) << "after a command once due: on the schedule";

  const int64_t stopped = clock_.monotonicNs();
  while (clock_.monotonicNs() - stopped < 1000 * kMs) wakeWithoutStates();
  ASSERT_GE(status_ns_.size(), with_states + 20u) << "without states it still comes at 20 Hz";
  EXPECT_LE(largestGap(with_states - 1), 50 * kMs + kMs) << "never more than a loop period late";
}

}  // namespace
}  // namespace arm
