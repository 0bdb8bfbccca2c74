// A payload on the "rigid_body" model: at the end of point masses a heavier end mass, on a body the parallel axis
// theorem.
#include "arm_math/rigid_body_model.hpp"

#include <gtest/gtest.h>

#include <Eigen/Core>
#include <cmath>

#include "arm_math/angles.hpp"
#include "rigid_body_model_test_support.hpp"

namespace arm {
namespace {

TEST_F(RigidBody, PayloadAtTheEndOfPointMassesIsAHeavierEndMass) {
  const RigidBodyDynamics loaded(lecture().withPayload(0.2));
  const RigidBodyDynamics heavier(RigidBodyParams::lectureArm({0.2, 0.2, 0.02}, 0.5, 0.5, 0.7, 9.81));
  EXPECT_NEAR(loaded.params().links[2].mass_kg, 0.7, 1e-15);
  EXPECT_NEAR(loaded.params().links[2].com_m, 0.02, 1e-17);
  EXPECT_NEAR(loaded.params().links[2].inertia_kg_m2, 0.0, 1e-20);
  for (int i = 0; i < kSamples; ++i) {
    const JointVector q = randomVector(rng_, kPi);
    const JointVector w = randomVector(rng_, 5.0);
    ASSERT_LE((loaded.massMatrix(q) - heavier.massMatrix(q)).norm(), 1e-15) << "sample " << i;
    ASSERT_LE((loaded.gravity(q) - heavier.gravity(q)).norm(), 1e-14) << "sample " << i;
    ASSERT_LE((loaded.coriolis(q, w) - heavier.coriolis(q, w)).norm(), 1e-14) << "sample " << i;
  }
  const RigidBodyParams none = lecture().withPayload(0.0);
  EXPECT_EQ(none.links[2].mass_kg, 0.5);
  EXPECT_EQ(none.links[2].com_m, 0.02);
}

// A payload p at the tip of a link whose own COM is not at its end: the combined body has mass m + p,
// COM c = (m r + p L) / (m + p) and inertia I + m (r - c)^2 + p (L - c)^2 about c. Checked two ways: the
// inertia about the joint, I + m r^2 + p L^2 = I' + (m + p) c^2; and the whole arm's M and g, which must gain
// exactly a point mass's p J' J and J' (0, p g), with J the tip's linear-velocity Jacobian.
TEST_F(RigidBody, PayloadOnABodyFollowsTheParallelAxisTheorem) {
  RigidBodyParams p = lecture();
  p.link_lengths_m = {0.3, 0.25, 0.1};
  p.links = {RigidLink{1.0, 0.14, 0.006}, RigidLink{0.7, 0.1, 0.004}, RigidLink{0.4, 0.035, 0.0007}};
  constexpr double kPayload_kg = 0.3;
  const RigidBodyParams loaded = p.withPayload(kPayload_kg);
  const RigidLink& before = p.links[2];
  const RigidLink& after = loaded.links[2];
  const double length = p.link_lengths_m[2];
  EXPECT_NEAR(after.mass_kg, 0.7, 1e-15);
  EXPECT_NEAR(after.com_m, (0.4 * 0.035 + 0.3 * 0.1) / 0.7, 1e-15);
  EXPECT_NEAR(after.inertia_kg_m2 + after.mass_kg * after.com_m * after.com_m,
              before.inertia_kg_m2 + before.mass_kg * before.com_m * before.com_m + kPayload_kg * length * length,
              1e-15);
  EXPECT_EQ(loaded.links[0].mass_kg, p.links[0].mass_kg);
  EXPECT_EQ(loaded.links[1].com_m, p.links[1].com_m);

  const RigidBodyDynamics arm(p), with(loaded);
  for (int i = 0; i < kSamples; ++i) {
    const JointVector q = randomVector(rng_, kPi);
    const double t1 = q[0], t12 = q[0] + q[1], t123 = q[0] + q[1] + q[2];
    const auto& l = p.link_lengths_m;
    // The tip (x, y) = sum l_i (cos, sin) of the absolute angles; J = d(x, y)/dq.
    Eigen::Matrix<double, 2, kNumJoints> jac;
    jac << -l[0] * std::sin(t1) - l[1] * std::sin(t12) - l[2] * std::sin(t123),
        -l[1] * std::sin(t12) - l[2] * std::sin(t123), -l[2] * std::sin(t123),
        l[0] * std::cos(t1) + l[1] * std::cos(t12) + l[2] * std::cos(t123), l[1] * std::cos(t12) + l[2] * std::cos(t123),
        l[2] * std::cos(t123);
    const JointMatrix expected_m = arm.massMatrix(q) + kPayload_kg * jac.transpose() * jac;
    ASSERT_LE((with.massMatrix(q) - expected_m).norm(), 1e-14) << "sample " << i;
    const JointVector expected_g = arm.gravity(q) + jac.transpose() * Eigen::Vector2d(0.0, kPayload_kg * 9.81);
    ASSERT_LE((with.gravity(q) - expected_g).norm(), 1e-13) << "sample " << i;
  }
}

}  // namespace
}  // namespace arm
