#pragma once
// A small excitation for the tests: 0.1 Hz, 3 harmonics, about 0.3 rad on each joint, at rest at its start, and
// well inside the default joint trajectory's limits (1 rad/s, 0.5 rad/s^2).
#include "arm_math/fourier_trajectory.hpp"

namespace arm::test {

inline FourierTrajectory smallExcitation(const JointVector& q_start, double scale = 1.0, int periods = 1) {
  FourierTrajectory t;
  t.base_frequency_hz = 0.1;
  t.harmonics = 3;
  t.periods = periods;
  t.q_start = q_start;
  const double a[3][3] = {{0.20, 0.06, 0.02}, {-0.15, 0.08, -0.02}, {0.10, -0.05, 0.03}};
  const double b[3][3] = {{0.10, -0.04, 0.01}, {0.12, 0.03, -0.02}, {-0.08, 0.04, 0.01}};
  for (size_t i = 0; i < 3; ++i) {
    for (size_t l = 0; l < 3; ++l) {
      t.a[i][l] = scale * a[i][l];
      t.b[i][l] = scale * b[i][l];
    }
  }
  t.makeRestAtStart();
  return t;
}

}  // namespace arm::test
