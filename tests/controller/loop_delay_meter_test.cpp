// The loop's delay from the commands the controller sent and the command each state says was applied.
#include "loop_delay_meter.hpp"

#include <gtest/gtest.h>

namespace arm {
namespace {

TEST(LoopDelayMeter, ACommandAppliedWithinItsTickIsNoDelay) {
  LoopDelayMeter meter;
  meter.sent(0, 100);                      // command 0 answers state 100
  EXPECT_EQ(meter.delayTicks(101, 0), 0);  // state 101 shows it applied
  EXPECT_EQ(meter.delayTicks(103, 0), 2);  // states 101 and 102 still showed an older one
}

TEST(LoopDelayMeter, UnknownWithoutACommandOrForOneItDidNotSendOrForgot) {
  LoopDelayMeter meter;
  EXPECT_EQ(meter.delayTicks(10, -1), -1) << "no command applied yet";
  EXPECT_EQ(meter.delayTicks(10, 3), -1) << "never sent";
  for (int64_t c = 0; c < 2 * LoopDelayMeter::kCapacity; ++c) meter.sent(c, 1000 + c);
  EXPECT_EQ(meter.delayTicks(1000 + 2 * LoopDelayMeter::kCapacity, 2), -1) << "forgotten";
  EXPECT_EQ(meter.delayTicks(1128, 127), 0);
  EXPECT_EQ(meter.delayTicks(1127, 127), -1) << "a state before the one it answered";
  meter.reset();
  EXPECT_EQ(meter.delayTicks(1128, 127), -1);
}

TEST(LoopDelayMeter, ALostCommandShowsAsDelay) {
  LoopDelayMeter meter;
  meter.sent(0, 0);
  meter.sent(1, 1);  // lost on its way: state 2 still shows command 0
  EXPECT_EQ(meter.delayTicks(1, 0), 0);
  EXPECT_EQ(meter.delayTicks(2, 0), 1);
}

}  // namespace
}  // namespace arm
