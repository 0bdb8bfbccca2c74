#include "config/sections.hpp"

namespace arm {
namespace {

void readSeed(TableReader seed, SeedModelConfig& out) {
  seed.number("link2_mass_kg", out.link2_mass_kg, kPositive);
  seed.number("link3_mass_kg", out.link3_mass_kg, kPositive);
  seed.number("end_mass_kg", out.end_mass_kg, kPositive);
  seed.number("damping", out.damping, kNonNegative);
  seed.rejectUnknownKeys();
}

void readRigidBody(TableReader rigid, const ArmGeometry& geometry, DynamicsConfig& d) {
  RigidBodyParams& r = d.rigid_body;
  const auto& lengths = geometry.link_lengths_m;
  // By default each link's mass sits at its end: the lecture's point masses.
  JointVector mass(r.links[0].mass_kg, r.links[1].mass_kg, r.links[2].mass_kg);
  std::array<double, kNumJoints> com = lengths;
  std::array<double, kNumJoints> com_y{};  // on the link's axis unless given: older configs mean y = 0
  JointVector inertia(r.links[0].inertia_kg_m2, r.links[1].inertia_kg_m2, r.links[2].inertia_kg_m2);
  rigid.joints("link_mass_kg", mass, kNonNegative);
  rigid.jointPoints("link_com_m", com, com_y, kNonNegative, kFinite);
  rigid.joints("link_inertia_kg_m2", inertia, kNonNegative);
  rigid.joints("armature_kg_m2", r.armature_kg_m2, kNonNegative);
  rigid.joints("viscous_friction_Nm_s_rad", r.viscous_Nm_s_rad, kNonNegative);
  rigid.joints("coulomb_friction_Nm", r.coulomb_Nm, kNonNegative);
  rigid.number("coulomb_smoothing_rad_s", r.coulomb_smoothing_rad_s, kPositive);
  rigid.choice<RigidBodyIntegrator>("integrator", d.integrator, {{"rk4", RigidBodyIntegrator::RungeKutta4}});
  rigid.integer("substeps", d.substeps, 1, 1000);
  rigid.rejectUnknownKeys();
  for (size_t i = 0; i < kNumJoints; ++i) {
    const auto k = static_cast<Eigen::Index>(i);
    r.links[i] = {mass[k], com[i], inertia[k], com_y[i]};
  }
}

}  // namespace

void readDynamics(TableReader dynamics, const ArmGeometry& geometry, const LoopConfig& loop, DynamicsConfig& out) {
  dynamics.choice<DynamicsModelKind>("model", out.model,
                                     {{"seed", DynamicsModelKind::Seed}, {"rigid_body", DynamicsModelKind::RigidBody}});
  double gravity = out.seed.gravity_m_s2;  // one gravity for both models
  dynamics.number("gravity_m_s2", gravity, kFinite);
  readSeed(dynamics.section("seed"), out.seed);
  readRigidBody(dynamics.section("rigid_body"), geometry, out);
  dynamics.rejectUnknownKeys();

  // The models carry their own copies of what other sections set.
  out.period_s = loop.period_s();
  out.seed.period_s = out.period_s;
  out.seed.link_lengths_m = geometry.link_lengths_m;
  out.seed.gravity_m_s2 = gravity;
  out.rigid_body.link_lengths_m = geometry.link_lengths_m;
  out.rigid_body.gravity_m_s2 = gravity;
}

}  // namespace arm
