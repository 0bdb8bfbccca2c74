#pragma once
// Which dynamic model the arm is, with its physical parameters ([dynamics] in the config). The plant
// simulates it; a model-based controller uses the same numbers as its model of the arm.
#include <memory>

#include "arm_math/rigid_body_model.hpp"
#include "arm_math/seed_model.hpp"

namespace arm {

enum class DynamicsModelKind { Seed, RigidBody };
const char* toString(DynamicsModelKind kind);

struct DynamicsConfig {
  DynamicsModelKind model = DynamicsModelKind::Seed;
  SeedModelConfig seed;          // period, link lengths and gravity are filled in from the rest of the config
  RigidBodyParams rigid_body;    // link lengths and gravity likewise
  RigidBodyIntegrator integrator = RigidBodyIntegrator::RungeKutta4;
  int substeps = 4;              // rigid_body: integrator steps per plant tick
  double period_s = 0.001;

  // The same arm carrying an extra mass at the end of its last link.
  DynamicsConfig withPayload(double payload_kg) const;
};

std::unique_ptr<DynamicsModel> makeDynamicsModel(const DynamicsConfig& config);

}  // namespace arm
