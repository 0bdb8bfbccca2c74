#pragma once
// A periodic joint trajectory as a finite Fourier series per joint (Swevers et al., 1997), the excitation that
// identification plays on the arm. Written so that it starts at q_start:
//   q_i(t) = q_start_i + sum_l [ a_il sin(l w t) + b_il (cos(l w t) - 1) ],  w = 2 pi base_frequency_hz,
// at rest when sum_l l a_il = 0 (no speed) and sum_l l^2 b_il = 0 (no acceleration). Being periodic, it is at
// rest at q_start again after every whole period. Harmonics outside 1..8 are read as clamped into 0..8. Nothing
// allocates.
#include <array>

#include "arm_math/types.hpp"

namespace arm {

inline constexpr int kMaxFourierHarmonics = 8;
// What any excitation may be, wherever it is checked (the planner, the controller): at most this long, and its base
// frequency at most this (its top harmonic then moves at most 8 Hz: a 1 kHz loop samples it 125 times a cycle).
inline constexpr double kMaxExcitationDuration_s = 600.0;
inline constexpr double kMaxExcitationBaseFrequency_hz = 1.0;

struct FourierSample {
  JointVector position_rad = JointVector::Zero();
  JointVector velocity_rad_s = JointVector::Zero();
  JointVector acceleration_rad_s2 = JointVector::Zero();
};

struct FourierTrajectory {
  double base_frequency_hz = 0.1;
  int harmonics = 5;  // 1..kMaxFourierHarmonics
  int periods = 1;    // played this many times: the duration is periods / base_frequency_hz
  JointVector q_start = JointVector::Zero();
  // Coefficients [joint][harmonic - 1], rad.
  std::array<std::array<double, kMaxFourierHarmonics>, kNumJoints> a{};
  std::array<std::array<double, kMaxFourierHarmonics>, kNumJoints> b{};

  double period_s() const { return 1.0 / base_frequency_hz; }
  double duration_s() const { return periods / base_frequency_hz; }
  FourierSample sample(double t_s) const;
  // Makes joint i start (and so end) at rest: each coefficient set is shifted the least, in the least-squares
  // sense, onto sum_l l a_il = 0 and sum_l l^2 b_il = 0.
  void makeRestAtStart();
  // The speed and acceleration at t = 0 in rad/s and rad/s^2, largest over the joints: 0 for a trajectory at rest.
  double startSpeed() const;
  double startAcceleration() const;
};

// The extremes of a trajectory over one period, sampled at `samples` points.
struct FourierExtremes {
  JointVector min_position_rad = JointVector::Zero();
  JointVector max_position_rad = JointVector::Zero();
  JointVector max_speed_rad_s = JointVector::Zero();
  JointVector max_acceleration_rad_s2 = JointVector::Zero();
};
FourierExtremes extremesOf(const FourierTrajectory& trajectory, int samples);

}  // namespace arm
