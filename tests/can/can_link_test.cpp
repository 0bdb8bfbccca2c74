// bridge/can_link.hpp: what the bridge counts of its bus, the interface's health as events (no text made on the
// tick), the receive stamps, and one log limit per kind of warning.
#include "can_link.hpp"

#include <gtest/gtest.h>
#include <linux/can/error.h>

#include "../runtime/captured_log.hpp"
#include "fake_can_bus.hpp"

namespace arm {
namespace {

constexpr int64_t kLinkMs = 1'000'000;

using test::CapturedLog;

class CanLinkTest : public ::testing::Test {
 protected:
  can::CanFrame ackError() const {
    can::CanFrame f;
    f.error = true;
    f.id = CAN_ERR_ACK;
    return f;
  }

  ManualClock clock_;
  LoopClock loop_clock_{clock_};
  can::testing::FakeCanNetwork network_;
  can::testing::FakeCanEndpoint& bridge_can_ = network_.addEndpoint("bridge");
  can::testing::FakeCanEndpoint& drives_ = network_.addEndpoint("drives");
  CanLink link_{bridge_can_, nullptr, loop_clock_, "vcan0", 1e6};
  int64_t now_ = 1'000 * kLinkMs;
};

TEST_F(CanLinkTest, FramesAreCountedAndStampedNoLaterThanTheWakeUp) {
  can::CanFrame frame;
  frame.id = 0x21;
  frame.len = 8;
  ASSERT_TRUE(link_.send(frame, now_));
  network_.setTime(now_ - 300'000);  // received 0.3 ms before the wake-up
  ASSERT_TRUE(drives_.send(frame));
  network_.setTime(now_ + 5 * kLinkMs);  // a stamp after the wake-up cannot be: the wake-up's
  ASSERT_TRUE(drives_.send(frame));
  network_.setTime(can::kNoReceiveTime);  // none: the wake-up's
  ASSERT_TRUE(drives_.send(frame));
  int64_t received_ns = 0;
  ASSERT_TRUE(link_.receive(frame, received_ns, now_));
  EXPECT_EQ(received_ns, now_ - 300'000);
  ASSERT_TRUE(link_.receive(frame, received_ns, now_));
  EXPECT_EQ(received_ns, now_);
  ASSERT_TRUE(link_.receive(frame, received_ns, now_));
  EXPECT_EQ(received_ns, now_);
  EXPECT_FALSE(link_.receive(frame, received_ns, now_));
  EXPECT_EQ(link_.counters().frames_sent, 1);
  EXPECT_EQ(link_.counters().frames_received, 3);
}

TEST_F(CanLinkTest, TheInterfaceGoingDownAndUpIsReportedOnceEachWithItsDowntime) {
  bridge_can_.setLinkDown(true);
  LinkCheck c = link_.check(now_);
  EXPECT_TRUE(c.down_error);
  EXPECT_TRUE(c.went_down);
  EXPECT_FALSE(c.came_up);
  EXPECT_EQ(link_.downError(), ENETDOWN);
  EXPECT_FALSE(link_.send(can::CanFrame{}, now_ + kLinkMs));  // refused: ENETDOWN again
  c = link_.check(now_ + kLinkMs);
  EXPECT_TRUE(c.down_error);
  EXPECT_FALSE(c.went_down) << "still down, not down again";
  EXPECT_EQ(link_.counters().send_failures, 1);
  c = link_.check(now_ + 2 * kLinkMs);
  EXPECT_FALSE(c.down_error) << "no failure since the last check";
  bridge_can_.setLinkDown(false);
  c = link_.check(now_ + 1500 * kLinkMs);
  EXPECT_TRUE(c.came_up);
  EXPECT_FALSE(link_.down());
  EXPECT_EQ(link_.downtimeNs(), 1500 * kLinkMs);
}

TEST_F(CanLinkTest, AFloodOfOneWarningDoesNotHideAnotherAndEachCountsWhatItHeldBack) {
  const CapturedLog log;
  for (int i = 0; i < 50; ++i) link_.errorFrame(ackError(), now_ + i * kLinkMs);  // one kind, flooding
  can::CanFrame bad;
  bad.id = 0x29;
  bad.len = 3;
  link_.malformedFrame(bad, 1, now_ + 60 * kLinkMs);  // another kind, within the same second
  network_.setDown(true);
  link_.send(can::CanFrame{}, now_ + 61 * kLinkMs);  // a full transmit queue (ENOBUFS)
  link_.check(now_ + 61 * kLinkMs);
  EXPECT_EQ(log.count("CAN error frame"), 1) << log.text();
  EXPECT_EQ(log.count("malformed frame 0x029"), 1) << log.text();
  EXPECT_EQ(log.count("ENOBUFS"), 1) << log.text();
  EXPECT_EQ(link_.counters().error_frames, 50);
  EXPECT_EQ(link_.counters().malformed_frames, 1);
  link_.errorFrame(ackError(), now_ + 1001 * kLinkMs);  // a second later: logged, with the count it held back
  EXPECT_EQ(log.count("CAN error frame"), 2) << log.text();
  EXPECT_EQ(log.count("(49 more since the last warning)"), 1) << log.text();
}

}  // namespace
}  // namespace arm
