#pragma once
// Whether the loop runs with the delay its stability check assumed (the worst case it is proven stable with). Each
// state is on time or late: late when its measured loop delay is beyond the worst case, or when it is sent again.
// The states lost before one (a gap in the seq) are late with it: they were part of the same stall; after a state on
// time (a lossy link's scattered gaps) they are not; when the delay is unknown, each lost one is late. It trips when more than `late_or_lost_limit` of the last `window_ticks` states were late: a persistent excess,
// which is what destabilises a loop, not one stall nor a lossy link. Fixed-size: no allocation, no exception.
#include <array>
#include <cstdint>

namespace arm {

struct LoopDelayConfig {
  int worst_case_delay_ticks = 0;  // what the stability check assumed
  int window_ticks = 100;
  int late_or_lost_limit = 50;     // trips above this many late states in the window: more than half of them
};

class LoopDelayMonitor {
 public:
  static constexpr int kMaxWindowTicks = 1000;

  // Throws std::invalid_argument for a window outside 1..1000 or a limit outside 0..window - 1.
  explicit LoopDelayMonitor(const LoopDelayConfig& config);

  // One state: its seq, and the loop delay the controller measured for it (ticks; negative when unknown, which
  // counts as on time). A seq that does not increase starts afresh (the plant restarted). True when it trips.
  bool update(int64_t state_seq, int delay_ticks) noexcept;
  int lateOrLost() const noexcept { return bad_; }  // late states in the window
  int64_t lost() const noexcept { return lost_total_; }  // since the last reset
  // The last state came right after the one before it: nothing lost, no restart, not the first.
  bool continuous() const noexcept { return continuous_; }
  void reset() noexcept;

 private:
  void push(bool late) noexcept;

  LoopDelayConfig config_;
  bool has_seq_ = false;
  bool continuous_ = false;
  int64_t last_seq_ = 0;
  std::array<uint8_t, kMaxWindowTicks> window_{};
  int head_ = 0;
  int filled_ = 0;
  int bad_ = 0;
  int64_t lost_total_ = 0;
};

}  // namespace arm
