#include "arm_math/fourier_trajectory.hpp"

#include <algorithm>
#include <cmath>

namespace arm {

namespace {
constexpr double kTwoPi = 6.283185307179586476925286766559;
}

FourierSample FourierTrajectory::sample(double t_s) const {
  FourierSample s;
  const double w = kTwoPi * base_frequency_hz;
  const int count = std::clamp(harmonics, 0, kMaxFourierHarmonics);  // never past the coefficient arrays
  for (int l = 1; l <= count; ++l) {
    const double lw = l * w;
    const double sn = std::sin(lw * t_s), cs = std::cos(lw * t_s);
    for (int i = 0; i < kNumJoints; ++i) {
      const double ai = a[static_cast<size_t>(i)][static_cast<size_t>(l - 1)];
      const double bi = b[static_cast<size_t>(i)][static_cast<size_t>(l - 1)];
      s.position_rad[i] += ai * sn + bi * (cs - 1.0);
      s.velocity_rad_s[i] += lw * (ai * cs - bi * sn);
      s.acceleration_rad_s2[i] -= lw * lw * (ai * sn + bi * cs);
    }
  }
  s.position_rad += q_start;
  return s;
}

void FourierTrajectory::makeRestAtStart() {
  // Project each coefficient vector c onto {c : k . c = 0}: c -= k (k . c) / (k . k).
  const int count = std::clamp(harmonics, 0, kMaxFourierHarmonics);
  if (count == 0) return;
  auto project = [count](std::array<double, kMaxFourierHarmonics>& c, int power) {
    double kc = 0.0, kk = 0.0;
    for (int l = 1; l <= count; ++l) {
      const double k = std::pow(static_cast<double>(l), power);
      kc += k * c[static_cast<size_t>(l - 1)];
      kk += k * k;
    }
    for (int l = 1; l <= count; ++l) c[static_cast<size_t>(l - 1)] -= std::pow(static_cast<double>(l), power) * kc / kk;
  };
  for (int i = 0; i < kNumJoints; ++i) {
    project(a[static_cast<size_t>(i)], 1);
    project(b[static_cast<size_t>(i)], 2);
  }
}

double FourierTrajectory::startSpeed() const { return sample(0.0).velocity_rad_s.cwiseAbs().maxCoeff(); }

double FourierTrajectory::startAcceleration() const { return sample(0.0).acceleration_rad_s2.cwiseAbs().maxCoeff(); }

FourierExtremes extremesOf(const FourierTrajectory& trajectory, int samples) {
  FourierExtremes e;
  e.min_position_rad = trajectory.q_start;
  e.max_position_rad = trajectory.q_start;
  const int n = std::max(samples, 2);
  for (int k = 0; k < n; ++k) {
    const FourierSample s = trajectory.sample(trajectory.period_s() * k / n);
    e.min_position_rad = e.min_position_rad.cwiseMin(s.position_rad);
    e.max_position_rad = e.max_position_rad.cwiseMax(s.position_rad);
    e.max_speed_rad_s = e.max_speed_rad_s.cwiseMax(s.velocity_rad_s.cwiseAbs());
    e.max_acceleration_rad_s2 = e.max_acceleration_rad_s2.cwiseMax(s.acceleration_rad_s2.cwiseAbs());
  }
  return e;
}

}  // namespace arm
