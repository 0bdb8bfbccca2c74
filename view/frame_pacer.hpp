#pragma once
// The display's pace: the state comes at the loop's rate (1 kHz), the page is sent a frame at most `fps` times a
// second, on absolute deadlines, so that the frames stay evenly spaced whatever the wake-ups do. A pacer that
// fell behind by more than a period starts again from now instead of sending a burst.
#include <cstdint>

namespace arm::view {

class FramePacer {
 public:
  explicit FramePacer(double fps) : period_ns_(static_cast<int64_t>(1e9 / fps)) {}

  // Whether a frame is due at now_ns; each true moves the deadline on by one period.
  bool due(int64_t now_ns) {
    if (next_ns_ == 0) next_ns_ = now_ns;
    if (now_ns < next_ns_) return false;
    next_ns_ += period_ns_;
    if (next_ns_ <= now_ns) next_ns_ = now_ns + period_ns_;
    return true;
  }
  // How long until the next frame is due, for the server's timer.
  int64_t untilNext(int64_t now_ns) const { return next_ns_ <= now_ns ? 0 : next_ns_ - now_ns; }
  int64_t period_ns() const { return period_ns_; }

 private:
  int64_t period_ns_;
  int64_t next_ns_ = 0;
};

}  // namespace arm::view
