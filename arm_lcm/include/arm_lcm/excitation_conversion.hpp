#pragma once
// An ARM_EXCITATION message's trajectory, field for field: the one reading of excitation_t, for the controller
// (after its checks, controller/excitation_from_message.cpp) and for armctl reading a log back. The harmonics are
// clamped to the arrays' size, so an unchecked message is never read past them.
#include <arm/excitation_t.hpp>

#include <algorithm>
#include <cstdint>

#include "arm_math/fourier_trajectory.hpp"

namespace arm {

inline FourierTrajectory fourierTrajectoryOf(const arm::excitation_t& m) {
  FourierTrajectory t;
  t.base_frequency_hz = m.base_frequency_hz;
  t.harmonics = std::clamp(m.harmonics, int32_t{0}, static_cast<int32_t>(kMaxFourierHarmonics));
  t.periods = m.periods;
  for (int i = 0; i < kNumJoints; ++i) {
    t.q_start[i] = m.q_start[i];
    for (int l = 0; l < kMaxFourierHarmonics; ++l) {
      t.a[static_cast<size_t>(i)][static_cast<size_t>(l)] = m.a[i][l];
      t.b[static_cast<size_t>(i)][static_cast<size_t>(l)] = m.b[i][l];
    }
  }
  return t;
}

}  // namespace arm
