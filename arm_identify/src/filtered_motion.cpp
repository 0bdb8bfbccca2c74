#include "arm_identify/filtered_motion.hpp"

#include <algorithm>
#include <cmath>

namespace arm {

namespace {

std::vector<double> component(const std::vector<JointVector>& v, int joint) {
  std::vector<double> out(v.size());
  for (size_t k = 0; k < v.size(); ++k) out[k] = v[k][joint];
  return out;
}

void setComponent(std::vector<JointVector>& v, int joint, const std::vector<double>& values) {
  for (size_t k = 0; k < v.size(); ++k) v[k][joint] = values[k];
}

// The torque at each tick's instant, from torques that act `lag` periods after their tick: linear between ticks.
// The joints at_ticks are left as they are.
void alignTorque(std::vector<JointVector>& torque, double lag, const std::array<bool, kNumJoints>& at_ticks) {
  if (lag == 0.0 || torque.size() < 2) return;
  const std::vector<JointVector> recorded = torque;
  const auto last = static_cast<double>(recorded.size() - 1);
  for (size_t k = 0; k < torque.size(); ++k) {
    const double at = std::clamp(static_cast<double>(k) - lag, 0.0, last);
    const auto below = static_cast<size_t>(std::min(std::floor(at), last - 1.0));
    const double s = at - static_cast<double>(below);
    for (int j = 0; j < kNumJoints; ++j) {
      if (!at_ticks[static_cast<size_t>(j)]) torque[k][j] = (1.0 - s) * recorded[below][j] + s * recorded[below + 1][j];
    }
  }
}

}  // namespace

FilteredMotion filterMotion(const Recording& recording, const FilterOptions& options) {
  const Recording grid = resampleUniform(recording, options.period_s);
  FilteredMotion m;
  const size_t n = grid.size();
  m.t_s.resize(n);
  m.q.resize(n);
  m.w.resize(n);
  m.a.resize(n);
  m.torque_Nm.resize(n);
  for (size_t k = 0; k < n; ++k) {
    m.t_s[k] = grid[k].t_s;
    m.q[k] = grid[k].position_rad;
    m.w[k] = grid[k].velocity_rad_s;
    m.torque_Nm[k] = grid[k].torque_Nm;
  }
  alignTorque(m.torque_Nm, options.torque_lag_periods, options.torque_at_ticks);
  if (options.enabled) m.filter.emplace(options.cutoff_hz, options.period_s);
  for (int j = 0; j < kNumJoints; ++j) {
    std::vector<double> q = component(m.q, j), w = component(m.w, j), tau = component(m.torque_Nm, j);
    m.filterLikeTheTorque(q);
    m.filterLikeTheTorque(w);
    m.filterLikeTheTorque(tau);
    setComponent(m.q, j, q);
    setComponent(m.w, j, w);
    setComponent(m.torque_Nm, j, tau);
    setComponent(m.a, j, derivative(w, options.period_s));
  }
  // Two filter time constants at each end; without the filter, the derivative's one-sided ends.
  const int edge = m.filter ? m.filter->edgeTicks() : 2;
  m.first_tick = std::min(edge, static_cast<int>(n));
  m.end_tick = std::max(m.first_tick, static_cast<int>(n) - edge);
  return m;
}

}  // namespace arm
