// A slow browser's queue: frames replace each other, replies are kept in order, nothing grows without bound.
#include <gtest/gtest.h>

#include "outbound_queue.hpp"

namespace arm::view {
namespace {

OutboundMessage text(const std::string& s) { return std::make_shared<const std::string>(s); }

TEST(OutboundQueue, ASlowPageHoldsOneFrameTheNewestAndCountsTheRest) {
  OutboundQueue queue(8);
  for (int i = 0; i < 10'000; ++i) {
    queue.pushFrame(text("frame " + std::to_string(i)));
    ASSERT_LE(queue.size(), 1u);
  }
  EXPECT_EQ(queue.framesDropped(), 9'999);
  EXPECT_EQ(*queue.pop(), "frame 9999");
  EXPECT_EQ(queue.pop(), nullptr);
}

TEST(OutboundQueue, RepliesStayInOrderAroundTheFrame) {
  OutboundQueue queue(8);
  queue.pushReply(text("hello"));
  queue.pushFrame(text("frame 1"));
  queue.pushReply(text("reply A"));
  queue.pushFrame(text("frame 2"));  // takes frame 1's place, before reply A
  EXPECT_EQ(*queue.pop(), "hello");
  EXPECT_EQ(*queue.pop(), "frame 2");
  EXPECT_EQ(*queue.pop(), "reply A");
  EXPECT_EQ(queue.pop(), nullptr);
  EXPECT_EQ(queue.framesDropped(), 1);
  EXPECT_EQ(queue.repliesDropped(), 0);
}

TEST(OutboundQueue, APageThatNeverReadsButKeepsAskingStaysAtItsCapacity) {
  OutboundQueue queue(4);
  for (int i = 0; i < 1000; ++i) {
    queue.pushReply(text("reply " + std::to_string(i)));
    queue.pushFrame(text("frame " + std::to_string(i)));
    ASSERT_LE(queue.size(), 4u);
  }
  EXPECT_EQ(queue.size(), 4u);
  EXPECT_GT(queue.repliesDropped(), 900);
  // What is left is the newest: the oldest went first.
  std::string last;
  while (const auto m = queue.pop()) last = *m;
  EXPECT_EQ(last.find("999") != std::string::npos, true) << last;
}

TEST(OutboundQueue, CapacityIsAtLeastTwoSoAReplyAndAFrameFit) {
  OutboundQueue queue(0);
  EXPECT_EQ(queue.capacity(), 2u);
  queue.pushReply(text("r"));
  queue.pushFrame(text("f"));
  EXPECT_EQ(queue.size(), 2u);
}

}  // namespace
}  // namespace arm::view
