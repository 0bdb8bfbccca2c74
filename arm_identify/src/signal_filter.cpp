#include "arm_identify/signal_filter.hpp"

#include <algorithm>
#include <cmath>

#include "arm_math/angles.hpp"

namespace arm {

Recording resampleUniform(const Recording& recording, double period_s) {
  Recording out;
  if (recording.empty()) return out;
  const double t0 = recording.front().t_s;
  const auto ticks = static_cast<size_t>(std::floor((recording.back().t_s - t0) / period_s + 1e-9)) + 1;
  out.resize(ticks);
  size_t j = 0;  // recording[j].t_s <= t < recording[j + 1].t_s
  for (size_t k = 0; k < ticks; ++k) {
    const double t = t0 + static_cast<double>(k) * period_s;
    while (j + 1 < recording.size() && recording[j + 1].t_s <= t) ++j;
    RecordedTick& tick = out[k];
    if (j + 1 >= recording.size()) {
      tick = recording.back();
    } else {
      const RecordedTick& a = recording[j];
      const RecordedTick& b = recording[j + 1];
      const double s = (t - a.t_s) / (b.t_s - a.t_s);
      tick.position_rad = a.position_rad + s * (b.position_rad - a.position_rad);
      tick.velocity_rad_s = a.velocity_rad_s + s * (b.velocity_rad_s - a.velocity_rad_s);
      tick.torque_Nm = a.torque_Nm + s * (b.torque_Nm - a.torque_Nm);
    }
    tick.t_s = t;
  }
  return out;
}

namespace {

// A Butterworth low-pass section of quality q at w0 = 2 pi fc dt (the bilinear transform, prewarped at w0).
Biquad lowPassSection(double w0, double q) {
  const double c = std::cos(w0), alpha = std::sin(w0) / (2.0 * q), a0 = 1.0 + alpha;
  Biquad s;
  s.b0 = (1.0 - c) / 2.0 / a0;
  s.b1 = (1.0 - c) / a0;
  s.b2 = s.b0;
  s.a1 = -2.0 * c / a0;
  s.a2 = (1.0 - alpha) / a0;
  return s;
}

}  // namespace

ZeroPhaseLowPass::ZeroPhaseLowPass(double cutoff_hz, double period_s) {
  const double w0 = kTwoPi * cutoff_hz * period_s;
  // The poles of a 4th-order Butterworth in two pairs: q = 1 / (2 cos(pi/8)) and 1 / (2 cos(3 pi/8)).
  sections_ = {lowPassSection(w0, 1.0 / (2.0 * std::cos(kPi / 8.0))),
               lowPassSection(w0, 1.0 / (2.0 * std::cos(3.0 * kPi / 8.0)))};
  edge_ticks_ = std::max(4, static_cast<int>(std::ceil(5.0 / (cutoff_hz * period_s))));
}

void ZeroPhaseLowPass::pass(std::vector<double>& x) const {
  for (const Biquad& s : sections_) {
    // The steady state of a constant input x0 (unit gain at DC: the output is x0 too).
    double z1 = (1.0 - s.b0) * x.front(), z2 = (s.b2 - s.a2) * x.front();
    for (double& v : x) {
      const double in = v, out = s.b0 * in + z1;
      z1 = s.b1 * in - s.a1 * out + z2;
      z2 = s.b2 * in - s.a2 * out;
      v = out;
    }
  }
}

void ZeroPhaseLowPass::apply(std::vector<double>& x) const {
  if (x.size() < 2) return;
  const auto n = static_cast<long>(x.size());
  const long pad = std::min<long>(padTicks(), n - 1);
  std::vector<double> padded(static_cast<size_t>(n + 2 * pad));
  for (long k = 0; k < pad; ++k) {
    padded[static_cast<size_t>(k)] = 2.0 * x.front() - x[static_cast<size_t>(pad - k)];
    padded[static_cast<size_t>(n + pad + k)] = 2.0 * x.back() - x[static_cast<size_t>(n - 2 - k)];
  }
  std::copy(x.begin(), x.end(), padded.begin() + pad);
  pass(padded);
  std::reverse(padded.begin(), padded.end());
  pass(padded);
  std::reverse(padded.begin(), padded.end());
  std::copy(padded.begin() + pad, padded.begin() + pad + n, x.begin());
}

std::vector<double> derivative(const std::vector<double>& x, double period_s) {
  const size_t n = x.size();
  std::vector<double> d(n, 0.0);
  if (n < 5) return d;
  for (size_t k = 2; k + 2 < n; ++k) {
    d[k] = (x[k - 2] - 8.0 * x[k - 1] + 8.0 * x[k + 1] - x[k + 2]) / (12.0 * period_s);
  }
  d[0] = (-3.0 * x[0] + 4.0 * x[1] - x[2]) / (2.0 * period_s);
  d[1] = (x[2] - x[0]) / (2.0 * period_s);
  d[n - 2] = (x[n - 1] - x[n - 3]) / (2.0 * period_s);
  d[n - 1] = (3.0 * x[n - 1] - 4.0 * x[n - 2] + x[n - 3]) / (2.0 * period_s);
  return d;
}

}  // namespace arm
