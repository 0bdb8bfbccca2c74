#pragma once
// The lecture's per-joint model, "seed" (DESIGN.md "Dynamics"), kept exactly as given:
//   w(k+1) = w(k) - g dT cos q(k) - (b L / M) dT w(k) + dT T(k) / (M L)
//   q(k+1) = q(k) + dT w(k)
// Each joint carries the lumped mass it moves (M1 = M2 + M3 + Mend, M2' = M3 + Mend, M3' = Mend),
// gravity acts on each joint's own relative angle, and the joints are not coupled.
#include <array>

#include "arm_math/dynamics_model.hpp"

namespace arm {

struct SeedModelConfig {
  double period_s = 0.001;
  std::array<double, kNumJoints> link_lengths_m{0.2, 0.2, 0.02};
  double link2_mass_kg = 0.5;  // M2
  double link3_mass_kg = 0.5;  // M3
  double end_mass_kg = 0.5;    // Mend
  double damping = 0.8;        // b
  double gravity_m_s2 = 9.81;  // g
};

class SeedModel final : public DynamicsModel {
 public:
  explicit SeedModel(const SeedModelConfig& config);

  const char* name() const override { return "seed"; }
  void step(JointState& state, const JointVector& torque_Nm) const override;
  // The same equation read as torque = M a + bias: M = diag(M_i L_i), gravity M_i L_i g cos q_i and the
  // damping b L_i^2 w_i as friction.
  JointMatrix massMatrix(const JointVector& q) const override;
  JointVector motionBias(const JointVector& q, const JointVector& w) const override;
  JointVector friction(const JointVector& w) const override;

  const JointVector& lumpedMass_kg() const { return lumped_mass_kg_; }
  const SeedModelConfig& config() const { return config_; }

 private:
  SeedModelConfig config_;
  JointVector lumped_mass_kg_;
  JointVector length_m_;
};

}  // namespace arm
