// The collision reflex: the momentum observer's estimate of the external torque, against libfranka's pair of
// thresholds per joint. Above the lower one `contact` is flagged, above the upper one the reflex trips; the estimate
// is in the result on every tick, latched or not. The arm is the seed model held by a PD law, so that it settles
// against a steady external torque.
#include <gtest/gtest.h>

#include "arm_math/seed_model.hpp"
#include "reflexes.hpp"
#include "reflexes_test_support.hpp"

namespace arm {
namespace {

using Config = ReflexSupervisor::Config;

// The seed arm at q0, held by gravity compensation and a 5 Hz PD law; an external torque pushes it.
class HeldArm {
 public:
  explicit HeldArm(const Config& config) : model_(SeedModelConfig{}), driver(config, &model_) {
    state_.position_rad = q0_;
    driver.input.position_rad = q0_;
  }
  const ReflexResult& tick(const JointVector& external_Nm) {
    const JointVector& q = state_.position_rad;
    const JointVector& w = state_.velocity_rad_s;
    const JointVector mass = model_.massMatrix(q).diagonal();
    const double omega = 2.0 * 3.141592653589793 * 5.0;
    const JointVector torque =
        model_.bias(q, w) + mass.cwiseProduct(omega * omega * (q0_ - q) - 1.4 * omega * w);
    model_.step(state_, torque + external_Nm);
    driver.input.position_rad = state_.position_rad;
    driver.input.velocity_rad_s = state_.velocity_rad_s;
    driver.input.applied_torque_Nm = torque;
    return driver.tick();
  }
  // n states lost: the arm moves under the external torque, the supervisor never sees them.
  void lose(int n, const JointVector& external_Nm) {
    for (int i = 0; i < n; ++i) model_.step(state_, model_.bias(state_.position_rad, state_.velocity_rad_s) + external_Nm);
    driver.seq += n;
  }
  const ReflexResult& ticks(int n, const JointVector& external_Nm) {
    for (int i = 1; i < n; ++i) tick(external_Nm);
    return tick(external_Nm);
  }

 private:
  SeedModel model_;
  JointVector q0_{0.3, -0.5, 0.8};
  JointState state_;

 public:
  ReflexDriver driver;
};

Config collisionConfig() {
  Config c;
  c.observer.gain_per_s = 50.0;
  c.contact_threshold_Nm = {2.0, 1.0, 0.2};
  c.collision_threshold_Nm = {5.0, 3.0, 0.5};
  return c;
}

TEST(ReflexesCollision, TripsAboveTheUpperThresholdAndNotBelow) {
  HeldArm below(collisionConfig());
  const ReflexResult& settled = below.ticks(2000, {0.0, -0.99 * 3.0, 0.0});
  EXPECT_FALSE(settled.tripped());
  EXPECT_TRUE(settled.contact);
  EXPECT_NEAR(settled.external_torque_Nm[1], -0.99 * 3.0, 1e-6);

  HeldArm above(collisionConfig());
  int ticks = 0;
  while (!above.tick({0.0, -1.01 * 3.0, 0.0}).tripped() && ticks < 2000) ++ticks;
  const ReflexResult& r = above.driver.supervisor.result();
  ASSERT_EQ(r.reflex, Reflex::Collision);
  EXPECT_EQ(r.joint, 2);
  EXPECT_LT(r.value, -3.0);
  EXPECT_GT(r.value, -1.01 * 3.0);
  EXPECT_EQ(r.threshold, -3.0);
  EXPECT_TRUE(r.contact);
  // 1 - exp(-K t) = 3 / 3.03 at t = ln(101) / K: 92 ms at K = 50 /s.
  EXPECT_NEAR(ticks + 1, 92, 2);
}

TEST(ReflexesCollision, ContactIsFlaggedAboveTheLowerThresholdAndClearsWhenThePushEnds) {
  HeldArm arm(collisionConfig());
  EXPECT_FALSE(arm.ticks(2000, {0.0, 0.0, 0.99 * 0.2}).contact);
  const ReflexResult& pushed = arm.ticks(2000, {0.0, 0.0, 1.01 * 0.2});
  EXPECT_TRUE(pushed.contact);
  EXPECT_FALSE(pushed.tripped());
  const ReflexResult& released = arm.ticks(2000, JointVector::Zero());
  EXPECT_FALSE(released.contact);
  EXPECT_NEAR(released.external_torque_Nm.cwiseAbs().maxCoeff(), 0.0, 1e-9);
}

TEST(ReflexesCollision, TheEstimateIsReportedEveryTickWhileLatched) {
  HeldArm arm(collisionConfig());
  arm.ticks(1000, {6.0, 0.0, 0.0});
  ASSERT_EQ(arm.driver.supervisor.result().reflex, Reflex::Collision);
  const double at_trip = arm.driver.supervisor.result().value;
  const ReflexResult& later = arm.ticks(2000, JointVector::Zero());
  EXPECT_EQ(later.reflex, Reflex::Collision);
  EXPECT_EQ(later.value, at_trip);
  EXPECT_NEAR(later.external_torque_Nm[0], 0.0, 1e-6) << "the estimate goes on";
  arm.driver.supervisor.reset();
  const ReflexResult& after_reset = arm.tick(JointVector::Zero());
  EXPECT_FALSE(after_reset.tripped());
  EXPECT_EQ(after_reset.external_torque_Nm, JointVector::Zero()) << "the observer starts again at this state";
}

TEST(ReflexesCollision, ALostStateIsNoCollision) {
  HeldArm arm(collisionConfig());
  arm.ticks(500, {1.0, 0.0, 0.0});
  const double before = arm.driver.supervisor.result().external_torque_Nm[0];
  arm.lose(3, {20.0, 0.0, 0.0});  // a kick in three lost states: what they held is unknown, not a collision
  arm.tick({1.0, 0.0, 0.0});
  EXPECT_EQ(arm.driver.supervisor.result().external_torque_Nm[0], before) << "kept across the gap";
  const ReflexResult& r = arm.ticks(500, {1.0, 0.0, 0.0});
  EXPECT_FALSE(r.tripped());
  EXPECT_NEAR(r.external_torque_Nm[0], 1.0, 1e-6);
}

TEST(ReflexesCollision, WithoutAModelThereIsNoEstimate) {
  ReflexDriver d(collisionConfig());
  d.input.applied_torque_Nm = {9.0, 9.0, 9.0};
  const ReflexResult& r = d.ticks(1000);
  EXPECT_FALSE(r.tripped());
  EXPECT_FALSE(r.contact);
  EXPECT_EQ(r.external_torque_Nm, JointVector::Zero());
}

}  // namespace
}  // namespace arm
