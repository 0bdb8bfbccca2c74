#pragma once
// A sustained oscillation of steady or growing amplitude, per joint: what an unstable loop looks like before any
// other limit is reached. The signal (the velocity error, w - w_ref) goes through a Schmitt trigger at +-floor;
// each swing from one side to the other is a half cycle, with the peak |signal| of the swing it ends. It trips when
// the last `half_cycles` half cycles all came within the window and no peak fell below `sustain_ratio` times the
// one before. A move's settling decays faster than that, and a move's own velocity swings once per move.
// Fixed-size state: no allocation, no exception.
#include <array>
#include <cstdint>

#include "arm_math/types.hpp"

namespace arm {

struct OscillationConfig {
  double floor_rad_s = 0.5;   // the amplitude a swing must pass on each side
  int half_cycles = 6;        // three full cycles...
  double window_s = 1.0;      // ...within this time: 3 Hz or faster
  double sustain_ratio = 0.8; // a peak below this fraction of the one before is a decaying (settling) swing
};

class OscillationDetector {
 public:
  static constexpr int kMaxHalfCycles = 32;

  // Throws std::invalid_argument for a config outside its ranges (a floor <= 0, half_cycles outside 2..32, ...).
  OscillationDetector(const OscillationConfig& config, double period_s);

  // One tick of each joint's signal. Returns the first joint (0-based) that oscillates, or -1.
  int update(const JointVector& signal_rad_s) noexcept;
  // The last peak of joint i: the amplitude reported when it trips.
  double amplitude(int joint) const noexcept { return joints_[static_cast<size_t>(joint)].last_peak; }
  void reset() noexcept;

 private:
  struct HalfCycle {
    int64_t end_tick = 0;
    double peak = 0.0;
  };
  struct Joint {
    int side = 0;        // +1 above +floor, -1 below -floor, 0 neither yet
    double peak = 0.0;   // of the swing in progress
    double last_peak = 0.0;
    std::array<HalfCycle, kMaxHalfCycles> ring{};
    int count = 0;       // half cycles in the ring, at most half_cycles
    int head = 0;        // the next slot
  };
  bool step(Joint& joint, double signal) noexcept;
  bool sustained(const Joint& joint) const noexcept;

  OscillationConfig config_;
  int64_t window_ticks_;
  int64_t tick_ = 0;
  std::array<Joint, kNumJoints> joints_{};
};

}  // namespace arm
