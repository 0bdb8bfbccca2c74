#pragma once
// A recording made ready for the regressor: on a uniform grid, q, q' and the torque low-passed with zero phase,
// and q'' the derivative of the filtered q'. q'' comes from q' rather than from q twice: the encoder's
// quantisation (1.5 mrad at 4096 counts) differentiated twice at 1 kHz is 1e3 times worse than the velocity's
// noise differentiated once, and the drives measure q' themselves.
#include <array>
#include <optional>
#include <vector>

#include "arm_identify/recording.hpp"
#include "arm_identify/signal_filter.hpp"

namespace arm {

struct FilterOptions {
  double period_s = 1e-3;  // the loop's period: the grid
  // Off: the recording is used as it is (exact, noise-free data), and q'' is the plain derivative of q'.
  bool enabled = true;
  // Ten times the top harmonic of the default excitation (0.1 Hz, 5 harmonics): its gain there is 1 - 1e-8,
  // and it keeps 1 % of the noise's bandwidth at 1 kHz.
  double cutoff_hz = 5.0;
  // Fit every n-th tick. After a 5 Hz filter neighbouring ticks carry the same information; 200 Hz is still
  // 40 times the cutoff, and the stacked regressor is five times smaller to factor.
  int decimation = 5;
  // Where the recorded torque acts, in periods after its state: 0 for a torque measured with the state (a drive's
  // current), 0.5 for one held over the tick after it (a zero-order hold): the state halfway through that tick is
  // the one it accelerates. Left uncorrected, half a tick biases the viscous friction by dg/dq dt / 2 (5 % here).
  double torque_lag_periods = 0.0;
  // Joints whose torque is already at its tick's instant (the drives' reports, placed by useReportedTorque): the lag
  // above is the states' torque's, not theirs.
  std::array<bool, kNumJoints> torque_at_ticks{};
};

struct FilteredMotion {
  std::vector<double> t_s;
  std::vector<JointVector> q, w, a, torque_Nm;  // every tick of the grid
  int first_tick = 0, end_tick = 0;             // [first, end): the ticks a fit uses, the filter's edges trimmed
  std::optional<ZeroPhaseLowPass> filter;       // absent when filtering is off

  int ticks() const { return static_cast<int>(t_s.size()); }
  // The filter the torque saw, applied to a series derived from the motion (a regressor column, a predicted
  // torque): "parallel filtering". tau = Y(q, q', q'') pi holds tick by tick, so it holds after one linear filter
  // on both sides too, even where Y is not smooth (Coulomb friction's tanh at a reversal), which filtering the
  // torque alone would break.
  void filterLikeTheTorque(std::vector<double>& series) const {
    if (filter) filter->apply(series);
  }
};

// Needs a recording that recordingProblem accepts.
FilteredMotion filterMotion(const Recording& recording, const FilterOptions& options);

}  // namespace arm
