// Message checks: StreamOrder (new, repeated and out-of-order samples) and DropCounters (drops counted per reason).
#include "arm_lcm/message_checks.hpp"

#include <gtest/gtest.h>

#include <string>

namespace arm {
namespace {

TEST(StreamOrder, NewRepeatAndOutOfOrder) {
  StreamOrder order;
  EXPECT_EQ(order.next(5, 100), StreamOrder::Verdict::New);
  EXPECT_EQ(order.next(5, 100), StreamOrder::Verdict::Repeat) << "a state published again";
  EXPECT_EQ(order.next(7, 120), StreamOrder::Verdict::New) << "a gap is new (and lost samples), not out of order";
  EXPECT_EQ(order.next(6, 130), StreamOrder::Verdict::OutOfOrder) << "seq back";
  EXPECT_EQ(order.next(7, 125), StreamOrder::Verdict::OutOfOrder) << "same seq, other utime";
  EXPECT_EQ(order.next(8, 110), StreamOrder::Verdict::OutOfOrder) << "utime back";
  EXPECT_EQ(order.lastSeq(), 7);
  order.reset();
  EXPECT_EQ(order.next(0, 1), StreamOrder::Verdict::New) << "after a reset a restarted source counts from 0";
}

// ---------------------------------------------------------------------------------------------
// DropCounters

TEST(DropCounters, CountPerReason) {
  DropCounters counters;
  EXPECT_EQ(counters.total(), 0);
  counters.count(DropReason::Undecodable);
  counters.count(DropReason::NonFinite);
  counters.count(DropReason::NonFinite);
  counters.count(DropReason::WrongSize);
  counters.count(DropReason::NonFinite);
  EXPECT_EQ(counters.undecodable, 1);
  EXPECT_EQ(counters.wrong_size, 1);
  EXPECT_EQ(counters.non_finite, 3);
  EXPECT_EQ(counters.total(), 5);
}

TEST(DropCounters, ReasonsHaveDistinctNames) {
  const std::string a = toString(DropReason::Undecodable);
  const std::string b = toString(DropReason::WrongSize);
  const std::string c = toString(DropReason::NonFinite);
  EXPECT_FALSE(a.empty());
  EXPECT_NE(a, b);
  EXPECT_NE(b, c);
  EXPECT_NE(a, c);
}

}  // namespace
}  // namespace arm
