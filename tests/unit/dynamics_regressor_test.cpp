// The regressor of the rigid-body model: Y(q, w, a) pi and Y_b(q, w, a) beta both equal the model's inverse
// dynamics to 1e-12, for the lecture's arm and random arms with off-axis centres of mass, armature and friction;
// the base parameters are exactly what the torques can tell apart (the stacked regressors have rank 17), and
// without gravity the two moments of link 1 drop out.
#include "arm_math/dynamics_regressor.hpp"

#include <gtest/gtest.h>

#include <Eigen/QR>
#include <algorithm>

#include "arm_math/angles.hpp"
#include "rigid_body_model_test_support.hpp"

namespace arm {
namespace {

double torqueScale(const RigidBodyDynamics& d, const JointVector& q, const JointVector& w, const JointVector& a) {
  return std::max({(d.massMatrix(q) * a).norm(), d.coriolis(q, w).norm(), d.gravity(q).norm(),
                   d.friction(w).norm(), 1e-3});
}

TEST_F(RigidBody, TheRegressorTimesTheParametersIsTheInverseDynamics) {
  for (const RigidBodyParams& p : parameterSets(rng_)) {
    const RigidBodyDynamics d(p);
    const DynamicsRegressor regressor(p);
    const StandardParameters pi = standardParameters(p);
    const BaseParameters beta = regressor.baseOf(p);
    for (int i = 0; i < kSamples; ++i) {
      const JointVector q = randomVector(rng_, kPi);
      const JointVector w = randomVector(rng_, 5.0);
      const JointVector a = randomVector(rng_, 50.0);
      const JointVector tau = d.inverseDynamics(q, w, a);
      const double scale = torqueScale(d, q, w, a);
      ASSERT_LE((regressor.standard(q, w, a) * pi - tau).norm(), 1e-12 * scale) << "sample " << i;
      ASSERT_LE((regressor.base(q, w, a) * beta - tau).norm(), 1e-12 * scale) << "sample " << i;
    }
  }
}

TEST_F(RigidBody, AnArmIsItsStandardParameters) {
  for (const RigidBodyParams& p : parameterSets(rng_)) {
    const RigidBodyParams back = fromStandard(standardParameters(p), p);
    for (size_t k = 0; k < kNumJoints; ++k) {
      EXPECT_NEAR(back.links[k].mass_kg, p.links[k].mass_kg, 1e-15);
      EXPECT_NEAR(back.links[k].com_m, p.links[k].com_m, 1e-15);
      EXPECT_NEAR(back.links[k].com_y_m, p.links[k].com_y_m, 1e-15);
      EXPECT_NEAR(back.links[k].inertia_kg_m2, p.links[k].inertia_kg_m2, 1e-14);
    }
    EXPECT_EQ(back.armature_kg_m2, p.armature_kg_m2);
    EXPECT_EQ(back.viscous_Nm_s_rad, p.viscous_Nm_s_rad);
    EXPECT_EQ(back.coulomb_Nm, p.coulomb_Nm);
  }
}

// Stacked over many random states, a regressor has the rank of what the torques can tell apart.
template <class Regressor>
Eigen::Index stackedRank(const Regressor& one_state, std::mt19937_64& rng, int columns) {
  constexpr int kStates = 200;
  Eigen::MatrixXd stacked(kStates * kNumJoints, columns);
  for (int i = 0; i < kStates; ++i) {
    stacked.middleRows(i * kNumJoints, kNumJoints) =
        one_state(randomVector(rng, kPi), randomVector(rng, 3.0), randomVector(rng, 20.0));
  }
  Eigen::ColPivHouseholderQR<Eigen::MatrixXd> qr(stacked);
  qr.setThreshold(1e-10);
  return qr.rank();
}

TEST_F(RigidBody, TheBaseParametersAreWhatTheTorquesTellApart) {
  const RigidBodyParams p = randomArm(rng_, true);
  const DynamicsRegressor regressor(p);
  auto base = [&](const JointVector& q, const JointVector& w, const JointVector& a) { return regressor.base(q, w, a); };
  auto standard = [&](const JointVector& q, const JointVector& w, const JointVector& a) {
    return regressor.standard(q, w, a);
  };
  EXPECT_EQ(stackedRank(base, rng_, kBaseParameters), kBaseParameters);
  EXPECT_EQ(stackedRank(standard, rng_, kStandardParameters), kBaseParameters);
}

TEST_F(RigidBody, WithoutGravityLinkOnesMomentsDropOut) {
  RigidBodyParams p = randomArm(rng_, true);
  p.gravity_m_s2 = 0.0;
  const DynamicsRegressor regressor(p);
  for (int i = 0; i < 20; ++i) {
    const BaseRegressor y = regressor.base(randomVector(rng_, kPi), randomVector(rng_, 3.0), randomVector(rng_, 20.0));
    EXPECT_EQ(y.col(kBaseMomentX1).norm(), 0.0);
    EXPECT_EQ(y.col(kBaseMomentY1).norm(), 0.0);
  }
}

TEST(DynamicsRegressorNames, EveryParameterHasAFormulaAndAUnit) {
  for (int i = 0; i < kBaseParameters; ++i) EXPECT_NE(std::string(baseParameterName(i)).find('['), std::string::npos);
  for (int i = 0; i < kStandardParameters; ++i) {
    EXPECT_NE(std::string(standardParameterName(i)).find('['), std::string::npos);
  }
  EXPECT_STREQ(baseParameterName(kBaseInertia1), "I1 + (m2+m3) L1^2 + J1 [kg m^2]");
  EXPECT_STREQ(baseParameterName(kBaseParameters), "?");
}

}  // namespace
}  // namespace arm
