#include "arm_math/loop_stability.hpp"

#include <Eigen/Dense>
#include <Eigen/Eigenvalues>
#include <vector>

namespace arm {
namespace {

// Coefficients of a monic polynomial, highest power first (the leading 1 left out).
std::vector<double> characteristicPolynomial(const VelocityLoop& loop) {
  const int d = loop.delay_ticks;
  const double a = loop.plant_pole;
  const double g = loop.plant_gain;
  std::vector<double> c;
  if (loop.ki == 0.0) {
    // Without integral action the integrator's mode at z = 1 is not part of the loop: z^d (z - a) + g kp.
    c.assign(static_cast<size_t>(d + 1), 0.0);
    c[0] = -a;
    c[static_cast<size_t>(d)] += g * loop.kp;
    return c;
  }
  // z^(d+2) - (1 + a) z^(d+1) + a z^d + g (kp + ki dT) z - g kp
  c.assign(static_cast<size_t>(d + 2), 0.0);
  c[0] = -(1.0 + a);
  c[1] += a;
  c[static_cast<size_t>(d)] += g * (loop.kp + loop.ki * loop.period_s);
  c[static_cast<size_t>(d + 1)] += -g * loop.kp;
  return c;
}

}  // namespace

double spectralRadius(const VelocityLoop& loop) {
  const std::vector<double> c = characteristicPolynomial(loop);
  const auto n = static_cast<Eigen::Index>(c.size());
  Eigen::MatrixXd companion = Eigen::MatrixXd::Zero(n, n);
  for (Eigen::Index j = 0; j < n; ++j) companion(0, j) = -c[static_cast<size_t>(j)];
  for (Eigen::Index i = 1; i < n; ++i) companion(i, i - 1) = 1.0;
  const Eigen::EigenSolver<Eigen::MatrixXd> solver(companion, false);
  return solver.eigenvalues().cwiseAbs().maxCoeff();
}

double loopGainLimit(const VelocityLoop& loop) {
  const double gain = loop.loopGain();
  if (gain <= 0.0) return 0.0;
  auto scaled = [&loop](double s) {
    VelocityLoop l = loop;
    l.kp *= s;
    l.ki *= s;
    return l;
  };
  double low = 0.0;
  double high = 1.0;
  while (isStable(scaled(high)) && high < 1e9) {
    low = high;
    high *= 2.0;
  }
  if (low == 0.0) low = high * 1e-9;  // the configured gains are already unstable: search below them
  for (int i = 0; i < 80; ++i) {
    const double mid = 0.5 * (low + high);
    (isStable(scaled(mid)) ? low : high) = mid;
  }
  return low * gain;
}

}  // namespace arm
