#pragma once
// A latency histogram that never allocates: fixed log-linear buckets (32 per octave, so a reported
// percentile is within 1/32 of the true value), in nanoseconds from 0 to about 35 s. Exact count, sum and max.
#include <array>
#include <bit>
#include <cstddef>
#include <cstdint>

namespace arm {

class LatencyHistogram {
 public:
  static constexpr int kSubBucketBits = 5;                    // 32 buckets per octave
  static constexpr int kLinearLimitBits = kSubBucketBits + 1;  // values < 64 ns have a bucket each
  static constexpr int kMaxBits = 35;                          // 2^35 ns = 34 s; larger values land in the top bucket
  static constexpr int kBuckets = (kMaxBits - kLinearLimitBits + 1) * (1 << kSubBucketBits) + (1 << kSubBucketBits);

  void record(int64_t value_ns) {
    const uint64_t v = value_ns < 0 ? 0 : static_cast<uint64_t>(value_ns);
    ++counts_[static_cast<std::size_t>(bucketOf(v))];
    ++count_;
    sum_ns_ += static_cast<double>(v);
    if (value_ns > max_ns_) max_ns_ = value_ns;
  }

  int64_t count() const { return count_; }
  int64_t max_ns() const { return count_ == 0 ? 0 : max_ns_; }
  double mean_ns() const { return count_ == 0 ? 0.0 : sum_ns_ / static_cast<double>(count_); }

  // The smallest bucket bound that at least fraction p (0..1] of the values do not exceed; never above max.
  // 0 when empty.
  int64_t percentile_ns(double p) const {
    if (count_ == 0) return 0;
    const double wanted = p * static_cast<double>(count_);
    int64_t rank = static_cast<int64_t>(wanted);
    if (static_cast<double>(rank) < wanted) ++rank;
    if (rank < 1) rank = 1;
    int64_t seen = 0;
    for (int b = 0; b < kBuckets; ++b) {
      seen += static_cast<int64_t>(counts_[static_cast<std::size_t>(b)]);
      if (seen >= rank) {
        const int64_t upper = upperBound(b);
        return upper < max_ns_ ? upper : max_ns_;
      }
    }
    return max_ns_;
  }

  void reset() { *this = LatencyHistogram(); }

  // Bucket index of a value, and the largest value in a bucket (public for tests).
  static int bucketOf(uint64_t v) {
    const int width = static_cast<int>(std::bit_width(v));
    if (width <= kLinearLimitBits) return static_cast<int>(v);
    if (width > kMaxBits) return kBuckets - 1;
    const int shift = width - kLinearLimitBits;
    return shift * (1 << kSubBucketBits) + static_cast<int>(v >> shift);
  }
  static int64_t upperBound(int bucket) {
    const int half = 1 << kSubBucketBits;
    if (bucket < 2 * half) return bucket;
    const int shift = bucket / half - 1;
    const int64_t mantissa = bucket - shift * half;  // in [32, 64)
    return ((mantissa + 1) << shift) - 1;
  }

 private:
  std::array<uint32_t, static_cast<std::size_t>(kBuckets)> counts_{};
  int64_t count_ = 0;
  double sum_ns_ = 0.0;
  int64_t max_ns_ = 0;
};

}  // namespace arm
