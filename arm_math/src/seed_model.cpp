#include "arm_math/seed_model.hpp"

#include <cmath>

namespace arm {

SeedModel::SeedModel(const SeedModelConfig& config) : config_(config) {
  const double m_end = config.end_mass_kg;
  lumped_mass_kg_ = {config.link2_mass_kg + config.link3_mass_kg + m_end, config.link3_mass_kg + m_end, m_end};
  length_m_ = {config.link_lengths_m[0], config.link_lengths_m[1], config.link_lengths_m[2]};
}

void SeedModel::step(JointState& state, const JointVector& torque_Nm) const {
  const double dt = config_.period_s;
  for (int i = 0; i < kNumJoints; ++i) {
    const double q = state.position_rad[i];
    const double w = state.velocity_rad_s[i];
    const double m = lumped_mass_kg_[i];
    const double l = length_m_[i];
    state.velocity_rad_s[i] = w - config_.gravity_m_s2 * dt * std::cos(q) - (config_.damping * l / m) * dt * w +
                              dt * torque_Nm[i] / (m * l);
    state.position_rad[i] = q + dt * w;
  }
}

JointMatrix SeedModel::massMatrix(const JointVector&) const {
  return lumped_mass_kg_.cwiseProduct(length_m_).asDiagonal();
}

JointVector SeedModel::motionBias(const JointVector& q, const JointVector&) const {
  JointVector b;
  for (int i = 0; i < kNumJoints; ++i) b[i] = lumped_mass_kg_[i] * length_m_[i] * config_.gravity_m_s2 * std::cos(q[i]);
  return b;
}

JointVector SeedModel::friction(const JointVector& w) const {
  return config_.damping * length_m_.cwiseProduct(length_m_).cwiseProduct(w);
}

}  // namespace arm
