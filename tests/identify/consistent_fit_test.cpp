// The physically consistent parameters: where the base fit is physical they reproduce it, the prior filling what
// the torques cannot see; where it is not, the result is an arm that can exist, the bound it met is named, and it
// passes the config's checks.
#include "arm_identify/consistent_fit.hpp"

#include <gtest/gtest.h>

#include "arm_math/inertia_survey.hpp"
#include "simulated_runs.hpp"

namespace arm {
namespace {

// What the user starts from: the lecture's arm on the same lengths (point masses of 0.5 kg at the links' ends).
RigidBodyParams lecturePrior() { return RigidBodyParams::lectureArm({0.2, 0.2, 0.02}, 0.5, 0.5, 0.5, 9.81); }

// A CAD guess of the unusual arm: every mass 1.5 times too large, centred on its link, a rod's inertia; the motors'
// armature from their data sheets, 1.5 times too large too; no friction.
RigidBodyParams cadGuess() {
  RigidBodyParams p = test::unusualArm();
  for (int k = 0; k < kNumJoints; ++k) {
    RigidLink& link = p.links[static_cast<size_t>(k)];
    const double length = p.link_lengths_m[static_cast<size_t>(k)];
    link = {1.5 * link.mass_kg, length / 2.0, 1.5 * link.mass_kg * length * length / 12.0, 0.0};
  }
  p.armature_kg_m2 *= 1.5;
  p.viscous_Nm_s_rad.setZero();
  p.coulomb_Nm.setZero();
  return p;
}

// The inequalities the config checks when it loads the parameters (arm_config's readRigidBody and validate).
void expectTheConfigAccepts(const RigidBodyParams& p) {
  for (int k = 0; k < kNumJoints; ++k) {
    const RigidLink& link = p.links[static_cast<size_t>(k)];
    const double length = p.link_lengths_m[static_cast<size_t>(k)];
    EXPECT_GT(link.mass_kg, 0.0) << "link " << k + 1;
    EXPECT_GE(link.com_m, 0.0) << "link " << k + 1;
    EXPECT_LE(link.com_m, length) << "link " << k + 1;
    EXPECT_LE(std::abs(link.com_y_m), length) << "link " << k + 1;
    EXPECT_GE(link.inertia_kg_m2, 0.0) << "link " << k + 1;
    EXPECT_GE(p.armature_kg_m2[k], 0.0);
    EXPECT_GE(p.viscous_Nm_s_rad[k], 0.0);
    EXPECT_GE(p.coulomb_Nm[k], 0.0);
  }
  const RigidBodyModel model(p, 1e-3, 4);
  EXPECT_TRUE(surveyInertia(model).positiveDefinite());
}

// The consistent fit of the unusual arm's exact run from `prior`: its base parameters are the arm's to 1e-6, and
// the config accepts it.
ConsistentFit fitExactRunFrom(const RigidBodyParams& prior) {
  const RigidBodyParams arm = test::unusualArm();
  const BaseFit base = test::baseFitOf(test::exactRun(arm, test::excitation(7, 2)), arm);
  EXPECT_TRUE(base.ok()) << base.reason;
  const DynamicsRegressor regressor(arm);
  const ConsistentFit fit = fitConsistentParameters(base, regressor, prior);
  EXPECT_TRUE(fit.ok()) << fit.reason;
  const BaseParameters truth = regressor.baseOf(arm);
  EXPECT_LT(((fit.base - truth).cwiseAbs().array() / truth.cwiseAbs().array()).maxCoeff(), 1e-6);
  expectTheConfigAccepts(fit.params);
  return fit;
}

TEST(ConsistentFit, APhysicalBaseFitIsKeptAndThePriorFillsWhatTheTorquesCannotSee) {
  const ConsistentFit fit = fitExactRunFrom(cadGuess());
  EXPECT_TRUE(fit.active_bounds.empty()) << describeBound(fit.active_bounds.front());
  // m1 shows in no torque: it stays the prior's.
  EXPECT_NEAR(fit.params.links[0].mass_kg, cadGuess().links[0].mass_kg, 1e-6);
  EXPECT_LT(fit.newton_steps, 400);
}

// The lecture's point masses, far from this arm, pull the torques' unseen part against a bound; the torques are
// still fitted as well as before.
TEST(ConsistentFit, APriorFarFromTheArmMovesOnlyWhatTheTorquesCannotSee) { fitExactRunFrom(lecturePrior()); }

// Link 3 a motor on joint 3 (its mass on the joint, no inertia of its own), and a torque sensor whose tare took
// off a tool's inertia: the base fit's I3 is below zero, which no arm has.
TEST(ConsistentFit, ABaseFitNoArmCouldHaveMeetsABoundThatIsNamed) {
  RigidBodyParams arm = test::unusualArm();
  arm.links[2] = {0.3, 0.0, 0.0, 0.0};
  Recording run = test::exactRun(arm, test::excitation(7, 2));
  const FourierTrajectory trajectory = test::excitation(7, 2);
  const double tare_kg_m2 = 5e-5;
  for (RecordedTick& tick : run) {
    tick.torque_Nm -= JointVector::Constant(tare_kg_m2 * trajectory.sample(tick.t_s).acceleration_rad_s2.sum());
  }
  const BaseFit base = test::baseFitOf(run, arm);
  ASSERT_TRUE(base.ok()) << base.reason;
  EXPECT_NEAR(base.beta[kBaseInertia3], -tare_kg_m2, 1e-9);

  const ConsistentFit fit = fitConsistentParameters(base, DynamicsRegressor(arm), lecturePrior());
  ASSERT_TRUE(fit.ok()) << fit.reason;
  std::vector<std::string> met;
  for (const BoundName& b : fit.active_bounds) met.push_back(describeBound(b));
  EXPECT_NE(std::find(met.begin(), met.end(), "link 3's inertia about its centre of mass is at its bound 0"), met.end());
  EXPECT_NEAR(fit.base[kBaseInertia3], 0.0, 1e-9);
  EXPECT_GT(fit.residual_ratio, 1.0);
  expectTheConfigAccepts(fit.params);
}

TEST(ConsistentFit, NeedsABaseFitAndAPriorWithMass) {
  BaseFit singular;
  singular.error = BaseFitError::Singular;
  singular.reason = "singular fit: ...";
  const RigidBodyParams prior = lecturePrior();
  EXPECT_EQ(fitConsistentParameters(singular, DynamicsRegressor(prior), prior).error,
            ConsistentFitError::BaseFitFailed);
  const RigidBodyParams arm = test::unusualArm();
  RigidBodyParams massless = prior;
  massless.links[1].mass_kg = 0.0;
  const ConsistentFit fit =
      fitConsistentParameters(test::baseFitOf(test::exactRun(arm, test::excitation(7, 1)), arm), DynamicsRegressor(arm), massless);
  EXPECT_EQ(fit.error, ConsistentFitError::PriorNotPhysical);
  EXPECT_EQ(fit.reason, "the prior's link 2 has no positive mass: the fit needs one to start from");
}

}  // namespace
}  // namespace arm
