#pragma once
// Plans the excitation that identification plays: a periodic finite Fourier series per joint (Swevers et al.,
// 1997) whose coefficients and start pose minimise the condition number of the base regressor over one period,
// inside every limit with its margin (excitation_check.hpp). Derivative-free and deterministic: restarts from
// seeded random shapes, each improved by a (1+1) evolution strategy, every candidate fitted to the limits
// (excitation_fit.hpp). When nothing fits, the plan holds the reason instead of a trajectory.
#include <array>
#include <cstdint>
#include <string>
#include <vector>

#include "arm_identify/excitation_fit.hpp"
#include "arm_math/dynamics_regressor.hpp"

namespace arm {

struct ExcitationOptions {
  double base_frequency_hz = 0.1;  // one period: 10 s
  int harmonics = 5;               // the fastest moves at 5 x 0.1 Hz
  int periods = 4;                 // played this many times, to average over and to see the noise
  double amplitude_scale = 1.0;    // the share of what the limits allow
  ExcitationMargins margins;       // margins.speed_share: the speed, as a share of the velocity limits
  // 0: the identification's trajectory. 1, 2, ...: different ones for validation, from another seed and a base
  // frequency of base_frequency_hz (1 + variant / 4).
  int variant = 0;
  std::uint64_t seed = 1;
  int restarts = 6;
  int iterations = 400;                  // per restart
  int samples = 0;                       // per period, while searching; 0: 24 per cycle of the fastest harmonic
  double max_condition_number = 1000.0;  // a trajectory worse than this is refused: it excites too little
};

struct ExcitationPlan {
  ExcitationVerdict verdict;  // ok, or why no trajectory fits
  // When nothing fits, it stays still at the start pose found. When the best is refused as poorly conditioned,
  // it is that trajectory, inside the limits.
  FourierTrajectory trajectory;
  double condition_number = 0.0;
  double start_condition_number = 0.0;  // the first random start, fitted: what the search improved on
  double duration_s = 0.0;
  FourierExtremes extremes;
  JointVector peak_torque_Nm = JointVector::Zero();  // |model torque|
  AmplitudeBounds bound_by{};                        // what set each joint's amplitude
  std::vector<int> unexcited_parameters;             // BaseParameter indices no motion of this arm shows
  int evaluations = 0;

  bool ok() const { return verdict.ok(); }
  std::string reason() const;  // "" when ok
};

ExcitationPlan planExcitation(const ExcitationLimits& limits, const ExcitationOptions& options = {});

}  // namespace arm
