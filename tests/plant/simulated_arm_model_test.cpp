// SimulatedArm without deviations is its [dynamics] model bit for bit; with a payload, the model of the arm
// carrying it.
#include "simulated_arm.hpp"

#include <gtest/gtest.h>

#include <string>

#include "arm_math/dynamics_config.hpp"
#include "arm_math/rigid_body_model.hpp"
#include "arm_math/seed_model.hpp"
#include "simulated_arm_test_support.hpp"

namespace arm {
namespace {

// ---------------------------------------------------------------------------------------------
// No deviations: the arm is its model, bit for bit

TEST(SimulatedArm, WithoutDeviationsTheSeedArmIsTheSeedModel) {
  const SystemConfig config = configWith(kSeed);
  SimulatedArm arm(simulatedArmConfig(config));
  EXPECT_STREQ(arm.modelName(), "seed");
  const SeedModel model(config.dynamics.seed);
  JointState expected;
  expected.position_rad = JointVector(0.3, -0.5, 0.8);
  expectSameState(arm.truth(), expected, "start");
  expectSameState(arm.measured(), expected, "start, measured");
  EXPECT_EQ(arm.tick(), 0);
  for (int k = 0; k < 100; ++k) {
    driveOneTick(arm, torqueAt(k));
    model.step(expected, torqueAt(k));
    expectSameState(arm.truth(), expected, atTick(k));
    expectSameState(arm.measured(), expected, atTick(k) + ", measured");  // exact encoders, no noise
    EXPECT_EQ(arm.appliedTorque(), torqueAt(k)) << atTick(k);
    EXPECT_EQ(arm.tick(), k + 1);
  }
  // The arm did move: the comparison is not of two arms at rest.
  EXPECT_GT((arm.truth().position_rad - JointVector(0.3, -0.5, 0.8)).norm(), 0.01);
}

TEST(SimulatedArm, WithoutDeviationsTheRigidBodyArmIsTheRigidBodyModel) {
  const SystemConfig config = configWith(kRigidBody);
  SimulatedArm arm(simulatedArmConfig(config));
  EXPECT_STREQ(arm.modelName(), "rigid_body");
  EXPECT_EQ(arm.model().substeps(), 4);
  const RigidBodyModel model(config.dynamics.rigid_body, config.dynamics.period_s, config.dynamics.substeps);
  JointState expected;
  expected.position_rad = JointVector(0.3, -0.5, 0.8);
  for (int k = 0; k < 100; ++k) {
    driveOneTick(arm, torqueAt(k));
    model.step(expected, torqueAt(k));
    expectSameState(arm.truth(), expected, atTick(k));
    expectSameState(arm.measured(), expected, atTick(k) + ", measured");
  }
  EXPECT_GT((arm.truth().position_rad - JointVector(0.3, -0.5, 0.8)).norm(), 0.01);
}

// ---------------------------------------------------------------------------------------------
// Payload: an extra mass the [dynamics] model does not know

TEST(SimulatedArm, PayloadIsTheModelOfTheArmWithThePayload) {
  for (const auto& base : {kSeed, kRigidBody}) {
    const SystemConfig config = configWith(plus(base, "plant.payload_kg = 0.1"));
    SimulatedArm arm(simulatedArmConfig(config));
    SCOPED_TRACE(arm.modelName());
    const auto with_payload = makeDynamicsModel(config.dynamics.withPayload(0.1));
    const auto without = makeDynamicsModel(config.dynamics);  // the controller's model: no payload
    JointState expected, unloaded;
    expected.position_rad = unloaded.position_rad = config.plant.initial_position_rad;
    for (int k = 0; k < 100; ++k) {
      driveOneTick(arm, torqueAt(k));
      with_payload->step(expected, torqueAt(k));
      without->step(unloaded, torqueAt(k));
      expectSameState(arm.truth(), expected, atTick(k));
    }
    EXPECT_GT((arm.truth().position_rad - unloaded.position_rad).norm(), 1e-4) << "the payload has an effect";
  }
}

TEST(SimulatedArm, PayloadHandNumbers) {
  const JointVector q(0.3, -0.5, 0.8);
  {
    // Seed: Mend 0.5 + 0.1 = 0.6 lumps into every joint, M = (1.6, 1.1, 0.6), and M L = (0.32, 0.22, 0.012).
    SimulatedArm arm(simulatedArmConfig(configWith(plus(kSeed, "plant.payload_kg = 0.1"))));
    const JointMatrix m = arm.model().massMatrix(q);
    EXPECT_NEAR(m(0, 0), 0.32, 1e-15);
    EXPECT_NEAR(m(1, 1), 0.22, 1e-15);
    EXPECT_NEAR(m(2, 2), 0.012, 1e-15);
  }
  {
    // Rigid body: the point mass at the end of link 3 becomes 0.6 kg, so joint 3 moves 0.6 * 0.02^2.
    SimulatedArm arm(simulatedArmConfig(configWith(plus(kRigidBody, "plant.payload_kg = 0.1"))));
    EXPECT_NEAR(arm.model().massMatrix(q)(2, 2), 0.6 * 0.02 * 0.02, 1e-18);
    SimulatedArm unloaded(simulatedArmConfig(configWith(kRigidBody)));
    EXPECT_NEAR(unloaded.model().massMatrix(q)(2, 2), 0.5 * 0.02 * 0.02, 1e-18);
  }
}

}  // namespace
}  // namespace arm
