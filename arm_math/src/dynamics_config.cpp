#include "arm_math/dynamics_config.hpp"

namespace arm {

const char* toString(DynamicsModelKind kind) {
  switch (kind) {
    case DynamicsModelKind::Seed: return "seed";
    case DynamicsModelKind::RigidBody: return "rigid_body";
  }
  return "unknown";
}

DynamicsConfig DynamicsConfig::withPayload(double payload_kg) const {
  DynamicsConfig c = *this;
  c.seed.end_mass_kg += payload_kg;  // the seed model lumps the end mass into every joint
  c.rigid_body = rigid_body.withPayload(payload_kg);
  return c;
}

std::unique_ptr<DynamicsModel> makeDynamicsModel(const DynamicsConfig& config) {
  switch (config.model) {
    case DynamicsModelKind::Seed: return std::make_unique<SeedModel>(config.seed);
    case DynamicsModelKind::RigidBody:
      return std::make_unique<RigidBodyModel>(config.rigid_body, config.period_s, config.substeps);
  }
  return nullptr;
}

}  // namespace arm
