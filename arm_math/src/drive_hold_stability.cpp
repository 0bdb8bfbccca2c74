#include "arm_math/drive_hold_stability.hpp"

#include <Eigen/Dense>
#include <Eigen/Eigenvalues>
#include <cmath>

namespace arm {

double spectralRadius(const DriveHoldLoop& loop) {
  const double j = loop.inertia_kg_m2;
  // The fresh part, x = (q, q'): x' = A x + B u, with u the host's torque.
  Eigen::Matrix2d a;
  a << 0.0, 1.0, -(loop.stiffness_Nm_rad + loop.gravity_Nm_rad) / j, -(loop.damping_Nm_s_rad + loop.friction_Nm_s_rad) / j;
  const Eigen::Vector2d b(0.0, 1.0 / j);
  // Over one period, by RK4 in fine steps: phi = exp(A T), gamma = the integral of exp(A s) B over it.
  constexpr int kSteps = 2000;
  const double h = loop.period_s / kSteps;
  Eigen::Matrix<double, 2, 3> x = Eigen::Matrix<double, 2, 3>::Zero();  // columns: from q, from q', from u
  x(0, 0) = 1.0;
  x(1, 1) = 1.0;
  auto rate = [&](const Eigen::Matrix<double, 2, 3>& s) {
    Eigen::Matrix<double, 2, 3> d = a * s;
    d.col(2) += b;
    return d;
  };
  for (int i = 0; i < kSteps; ++i) {
    const auto k1 = rate(x);
    const auto k2 = rate(x + 0.5 * h * k1);
    const auto k3 = rate(x + 0.5 * h * k2);
    const auto k4 = rate(x + h * k3);
    x += h / 6.0 * (k1 + 2.0 * k2 + 2.0 * k3 + k4);
  }
  const Eigen::Matrix2d phi = x.leftCols<2>();
  const Eigen::Vector2d gamma = x.col(2);
  // The state with its delay line: (q, q') now, then d ticks of the past, the oldest last.
  const int d = loop.delay_ticks;
  const Eigen::Index n = 2 * (d + 1);
  Eigen::MatrixXd m = Eigen::MatrixXd::Zero(n, n);
  const Eigen::Index oldest = 2 * d;  // the state u is made from
  m.block<2, 2>(0, 0) = phi;
  const Eigen::RowVector2d feed(loop.gravity_Nm_rad, loop.friction_Nm_s_rad);
  m.block<2, 2>(0, oldest) += gamma * feed;
  for (int k = 1; k <= d; ++k) m.block<2, 2>(2 * k, 2 * (k - 1)) = Eigen::Matrix2d::Identity();
  const Eigen::EigenSolver<Eigen::MatrixXd> solver(m, false);
  double radius = 0.0;
  for (const auto& z : solver.eigenvalues()) {
    if (loop.stiffness_Nm_rad == 0.0 && std::abs(z - 1.0) < 1e-7) continue;
    radius = std::max(radius, std::abs(z));
  }
  return radius;
}

}  // namespace arm
