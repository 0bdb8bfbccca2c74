#pragma once
// Whether the loop runs with the delay its stability check assumed (the worst case it is proven stable with). Each
// state counts its lateness in ticks: 0 on time, d when its measured loop delay is d ticks beyond the worst case, 1
// when sent again, and a lost one (a gap in the states' seq) 1 only when the state after the gap has no measured
// delay (with one, that delay counts the gap: it answers a command from before it). It trips when the lateness of the last
// `window_ticks` states adds up to more than `late_or_lost_limit` ticks: a persistent excess, which is what
// destabilises a loop, not one late state nor a lossy link's scattered gaps. Fixed-size: no allocation, no exception.
#include <array>
#include <cstdint>

namespace arm {

struct LoopDelayConfig {
  int worst_case_delay_ticks = 0;  // what the stability check assumed
  int window_ticks = 200;
  int late_or_lost_limit = 100;    // trips above this many ticks of lateness in the window: half a tick on average
};

class LoopDelayMonitor {
 public:
  static constexpr int kMaxWindowTicks = 1000;

  // Throws std::invalid_argument for a window outside 1..1000 or a limit outside 0..1000 window - 1.
  explicit LoopDelayMonitor(const LoopDelayConfig& config);

  // One state: its seq, and the loop delay the controller measured for it (ticks; negative when unknown, which
  // counts as on time). A seq that does not increase starts afresh (the plant restarted). True when it trips.
  bool update(int64_t state_seq, int delay_ticks) noexcept;
  int lateOrLost() const noexcept { return bad_; }  // ticks of lateness in the window
  int64_t lost() const noexcept { return lost_total_; }  // since the last reset
  // The last state came right after the one before it: nothing lost, no restart, not the first.
  bool continuous() const noexcept { return continuous_; }
  void reset() noexcept;

 private:
  void push(int late_ticks) noexcept;

  LoopDelayConfig config_;
  bool has_seq_ = false;
  bool continuous_ = false;
  int64_t last_seq_ = 0;
  std::array<uint16_t, kMaxWindowTicks> window_{};
  int head_ = 0;
  int filled_ = 0;
  int bad_ = 0;
  int64_t lost_total_ = 0;
};

}  // namespace arm
