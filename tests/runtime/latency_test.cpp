// The latency histogram (percentiles within one bucket, 1/32, of the exact value; exact max) and the
// round-trip meter's classification of ticks into on time, late and missed.
#include <gtest/gtest.h>

#include <algorithm>
#include <cmath>
#include <random>
#include <vector>

#include "arm_loop/latency_histogram.hpp"
#include "arm_loop/round_trip_meter.hpp"

namespace arm {
namespace {

TEST(LatencyHistogram, EmptyReportsZero) {
  LatencyHistogram h;
  EXPECT_EQ(h.count(), 0);
  EXPECT_EQ(h.percentile_ns(0.5), 0);
  EXPECT_EQ(h.max_ns(), 0);
}

TEST(LatencyHistogram, SmallValuesAreExact) {
  LatencyHistogram h;
  for (int v = 1; v <= 50; ++v) h.record(v);
  EXPECT_EQ(h.percentile_ns(0.5), 25);
  EXPECT_EQ(h.percentile_ns(0.99), 50);  // rank ceil(49.5) = 50
  EXPECT_EQ(h.max_ns(), 50);
  EXPECT_DOUBLE_EQ(h.mean_ns(), 25.5);
}

TEST(LatencyHistogram, PercentilesOfRandomLatenciesAreWithinOneBucket) {
  std::mt19937_64 rng(42);
  std::lognormal_distribution<double> latency(std::log(90'000.0), 0.8);  // around 90 us, a long tail
  LatencyHistogram h;
  std::vector<int64_t> values;
  for (int i = 0; i < 100'000; ++i) {
    values.push_back(static_cast<int64_t>(latency(rng)));
    h.record(values.back());
  }
  std::sort(values.begin(), values.end());
  for (const double p : {0.5, 0.9, 0.99, 0.999}) {
    const auto exact = static_cast<double>(values[static_cast<size_t>(std::ceil(p * 100'000)) - 1]);
    const auto reported = static_cast<double>(h.percentile_ns(p));
    EXPECT_GE(reported, exact) << p;
    EXPECT_LE(reported, exact * (1.0 + 1.0 / 32.0)) << p;
  }
  EXPECT_EQ(h.max_ns(), values.back());
  EXPECT_EQ(h.percentile_ns(1.0), values.back());
}

TEST(LatencyHistogram, BucketsCoverEveryValueInOrder) {
  for (uint64_t v : {0ull, 1ull, 63ull, 64ull, 65ull, 127ull, 128ull, 1000ull, 999'999ull, 1ull << 34}) {
    const int b = LatencyHistogram::bucketOf(v);
    EXPECT_LE(v, static_cast<uint64_t>(LatencyHistogram::upperBound(b))) << v;
    if (b > 0) {
      EXPECT_GT(v, static_cast<uint64_t>(LatencyHistogram::upperBound(b - 1))) << v;
    }
  }
  EXPECT_EQ(LatencyHistogram::bucketOf(uint64_t{1} << 40), LatencyHistogram::kBuckets - 1);  // clamped, not outside
  LatencyHistogram h;
  h.record(-5);  // a clock step backwards counts as 0, never as an index below the array
  EXPECT_EQ(h.percentile_ns(1.0), 0);
}

constexpr int64_t kPeriod = 1'000'000;  // 1 ms; late after 200 us

TEST(RoundTripMeter, ClassifiesEachStateWhenTheNextGoesOut) {
  RoundTripMeter m(kPeriod);
  m.statePublished(0, 0);
  m.commandArrived(0, 90'000);          // 90 us: on time
  m.statePublished(1, 1 * kPeriod);
  m.commandArrived(1, kPeriod + 450'000);  // 450 us: late
  m.statePublished(2, 2 * kPeriod);       // no answer: missed
  m.statePublished(3, 3 * kPeriod);
  m.commandArrived(2, 3 * kPeriod + 10);  // an answer to an older state is not timed
  EXPECT_EQ(m.onTime(), 1);
  EXPECT_EQ(m.late(), 1);
  EXPECT_EQ(m.missed(), 1);
  EXPECT_EQ(m.histogram().count(), 2);
  EXPECT_EQ(m.histogram().max_ns(), 450'000);
}

TEST(RoundTripMeter, CountsNothingBeforeTheFirstAnswer) {
  RoundTripMeter m(kPeriod);
  for (int64_t seq = 0; seq < 10; ++seq) m.statePublished(seq, seq * kPeriod);  // no controller yet
  m.commandArrived(9, 9 * kPeriod + 50'000);
  m.statePublished(10, 10 * kPeriod);
  EXPECT_EQ(m.missed(), 0);
  EXPECT_EQ(m.onTime(), 1);
}

TEST(RoundTripMeter, ARepeatedStateKeepsItsFirstTimeAndASecondAnswerIsNotTimed) {
  RoundTripMeter m(kPeriod);
  m.statePublished(5, 0);
  m.statePublished(5, 20'000'000);  // lockstep resend
  m.commandArrived(5, 20'100'000);
  m.commandArrived(5, 20'200'000);
  EXPECT_EQ(m.histogram().count(), 1);
  EXPECT_EQ(m.histogram().max_ns(), 20'100'000);
}

}  // namespace
}  // namespace arm
