#pragma once
// One clock per node. Deadlines, ages and dt come from CLOCK_MONOTONIC; the LCM utime stamps are derived
// from it (the wall clock read once, at start, plus the monotonic time elapsed since), so that an NTP step
// of the wall clock never reorders a node's stamps nor stretches the dt a receiver integrates over.
// The source is injected: tests drive a node with a ManualClock and step its wall clock at will.
#include <cstdint>

namespace arm {

class ClockSource {
 public:
  virtual ~ClockSource() = default;
  virtual int64_t monotonicNs() const = 0;
  virtual int64_t wallUtime() const = 0;  // microseconds since the epoch
};

// The kernel's clocks.
const ClockSource& systemClock();

// A clock a test sets by hand. Monotonic time only goes forward; the wall clock may be stepped either way.
class ManualClock final : public ClockSource {
 public:
  explicit ManualClock(int64_t monotonic_ns = 1'000'000'000, int64_t wall_utime = 1'700'000'000'000'000)
      : monotonic_ns_(monotonic_ns), wall_utime_(wall_utime) {}
  int64_t monotonicNs() const override { return monotonic_ns_; }
  int64_t wallUtime() const override { return wall_utime_; }
  // Time passes: both clocks move on.
  void advance(int64_t ns) {
    monotonic_ns_ += ns;
    wall_utime_ += ns / 1000;
  }
  // The wall clock alone jumps (an NTP step, an operator's `date -s`).
  void stepWall(int64_t us) { wall_utime_ += us; }

 private:
  int64_t monotonic_ns_;
  int64_t wall_utime_;
};

class LoopClock {
 public:
  explicit LoopClock(const ClockSource& source)
      : source_(&source), start_ns_(source.monotonicNs()), start_utime_(source.wallUtime()) {}

  int64_t nowNs() const { return source_->monotonicNs(); }
  // The utime of monotonic instant now_ns: it rises exactly as the monotonic clock does.
  int64_t utimeAt(int64_t now_ns) const { return start_utime_ + (now_ns - start_ns_) / 1000; }
  int64_t utime() const { return utimeAt(nowNs()); }

 private:
  const ClockSource* source_;
  int64_t start_ns_;
  int64_t start_utime_;
};

}  // namespace arm
