#pragma once
// The signal processing identification needs: a recording put on a uniform time grid, and a zero-phase low-pass
// (a 4th-order Butterworth run forward and backward, as filtfilt does), so that differentiation sees no noise
// above the excitation and no signal is delayed against another.
#include <array>
#include <vector>

#include "arm_identify/recording.hpp"

namespace arm {

// The recording on the grid t0 + k period_s, each value linearly interpolated between the ticks around it:
// the short gaps recordingProblem allows (a lost state or two) are filled, and a jittered clock is evened out.
Recording resampleUniform(const Recording& recording, double period_s);

// One second-order section, direct form II transposed.
struct Biquad {
  double b0 = 1.0, b1 = 0.0, b2 = 0.0, a1 = 0.0, a2 = 0.0;
};

class ZeroPhaseLowPass {
 public:
  // A 4th-order Butterworth at cutoff_hz (two sections from the bilinear transform, prewarped), run twice: the
  // gain is |H|^2 (-6 dB at the cutoff, 8th-order roll-off) and the phase zero.
  ZeroPhaseLowPass(double cutoff_hz, double period_s);

  // Filters x in place. Each end is padded with its odd reflection (2 x0 - x[k]: the value and the slope go on)
  // over padTicks(), and each pass starts in the steady state of its first value, so the ends keep their level.
  void apply(std::vector<double>& x) const;
  // Ticks at each end where the filter's start still shows: trim them from a fit. The padding's kink (the odd
  // reflection flips the curvature) fades tenfold per 1 / cutoff; after five, a 0.5 Hz sine is right to 1e-8.
  int edgeTicks() const { return edge_ticks_; }
  int padTicks() const { return edge_ticks_; }

 private:
  void pass(std::vector<double>& x) const;  // the sections forward over x
  std::array<Biquad, 2> sections_;
  int edge_ticks_;
};

// dx/dt at tick k by the five-point central difference (error (w dt)^4 / 30 on a sinusoid: 3e-12 at 0.5 Hz and
// 1 kHz, where the three-point one has (w dt)^2 / 6 = 2e-6). The two ticks at each end take the one-sided
// three-point formula; they fall in the trimmed edges.
std::vector<double> derivative(const std::vector<double>& x, double period_s);

}  // namespace arm
