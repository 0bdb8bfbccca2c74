// The excitation planned for the shipped configs' arms: at rest at both ends, inside every limit, well
// conditioned (far better than a random start), deterministic, and a different validation trajectory.
#include <chrono>
#include <cstdio>

#include "excitation_test_support.hpp"

namespace arm {
namespace {

// Measured with the defaults (5 harmonics at 0.1 Hz, 6 restarts of 400 steps): 41.1 on config/arm.toml's arm and
// on config/physical-arm.toml's (42.1 and 39.1 for the validation variant), from the best of the random starts
// fitted to the same limits, 51.5 and 71.3.
constexpr double kConditionBound = 45.0;
constexpr double kImprovementOverRandomStart = 0.85;

ExcitationPlan plannedAndShown(const ExcitationLimits& limits, const ExcitationOptions& options = {}) {
  const auto start = std::chrono::steady_clock::now();
  ExcitationPlan plan = planExcitation(limits, options);
  const double seconds = std::chrono::duration<double>(std::chrono::steady_clock::now() - start).count();
  std::printf("condition number %.2f (random start %.2f), %.0f s long, %d evaluations in %.2f s%s\n",
              plan.condition_number, plan.start_condition_number, plan.duration_s, plan.evaluations, seconds,
              plan.ok() ? "" : (": " + plan.reason()).c_str());
  return plan;
}

void expectAGoodPlan(const ExcitationPlan& plan, const SystemConfig& config) {
  ASSERT_TRUE(plan.ok()) << plan.reason();
  expectRestAtBothEnds(plan.trajectory);
  expectInsideLimits(plan.trajectory, config);
  EXPECT_LT(plan.condition_number, kConditionBound);
  EXPECT_LT(plan.condition_number, kImprovementOverRandomStart * plan.start_condition_number);
  EXPECT_DOUBLE_EQ(plan.duration_s, plan.trajectory.periods / plan.trajectory.base_frequency_hz);
  EXPECT_TRUE(checkExcitation(plan.trajectory, limitsOf(config), {}).verdict.ok());
}

TEST(ExcitationPlan, ForTheLectureArmItIsInsideItsLimitsAndWellConditioned) {
  const SystemConfig config = lectureConfig();
  const ExcitationPlan plan = plannedAndShown(limitsOf(config));
  expectAGoodPlan(plan, config);
  EXPECT_EQ(plan.trajectory.harmonics, 5);
  EXPECT_DOUBLE_EQ(plan.duration_s, 40.0);
}

TEST(ExcitationPlan, ForThePhysicalArmItIsInsideItsLimitsAndWellConditioned) {
  // Its joint 1 may give 10 N m; stretched out, the arm needs 5.0 to be held, above the 4.5 the model may ask
  // for: the start pose and the swing must keep it out of that.
  const SystemConfig config = physicalConfig();
  const ExcitationPlan plan = plannedAndShown(limitsOf(config));
  expectAGoodPlan(plan, config);
  EXPECT_LE(plan.peak_torque_Nm[0], 4.5);
}

TEST(ExcitationPlan, AnArmTwiceAsHeavyAsItsModelStaysWithinTheTorqueLimits) {
  // The torque is linear in the inertial parameters: doubled, the model's 45 % becomes 90 %, and friction, which
  // does not double, adds at most its own share.
  const SystemConfig config = physicalConfig();
  const ExcitationPlan plan = planExcitation(limitsOf(config));
  ASSERT_TRUE(plan.ok()) << plan.reason();
  RigidBodyParams heavy = config.dynamics.rigid_body;
  for (RigidLink& link : heavy.links) {
    link.mass_kg *= 2.0;
    link.inertia_kg_m2 *= 2.0;
  }
  heavy.armature_kg_m2 *= 2.0;
  const RigidBodyDynamics model(heavy);
  const JointVector limit = config.controller.joint_control.velocity.torque_max_Nm;
  const JointVector friction_Nm = heavy.coulomb_Nm + heavy.viscous_Nm_s_rad.cwiseProduct(plan.extremes.max_speed_rad_s);
  for (int k = 0; k < 4001; ++k) {
    const FourierSample s = plan.trajectory.sample(plan.trajectory.period_s() * k / 4001);
    const JointVector tau = model.inverseDynamics(s.position_rad, s.velocity_rad_s, s.acceleration_rad_s2);
    for (int i = 0; i < kNumJoints; ++i) ASSERT_LE(std::abs(tau[i]), 0.9 * limit[i] + friction_Nm[i]) << i << " " << k;
  }
}

TEST(ExcitationPlan, TheReportedExtremesAndTorqueAreThoseOfTheTrajectory) {
  const SystemConfig config = physicalConfig();
  const ExcitationPlan plan = planExcitation(limitsOf(config));
  ASSERT_TRUE(plan.ok()) << plan.reason();
  const FourierExtremes e = extremesOf(plan.trajectory, 20000);
  EXPECT_LT((e.max_speed_rad_s - plan.extremes.max_speed_rad_s).cwiseAbs().maxCoeff(), 1e-4);
  EXPECT_LT((e.max_position_rad - plan.extremes.max_position_rad).cwiseAbs().maxCoeff(), 1e-4);
  EXPECT_LT((e.min_position_rad - plan.extremes.min_position_rad).cwiseAbs().maxCoeff(), 1e-4);
  EXPECT_GT(plan.peak_torque_Nm.minCoeff(), 0.0);
}

TEST(ExcitationPlan, TheValidationVariantDiffersAndPassesTheSameChecks) {
  for (const SystemConfig& config : {lectureConfig(), physicalConfig()}) {
    const ExcitationPlan main = planExcitation(limitsOf(config));
    ExcitationOptions validation;
    validation.variant = 1;
    const ExcitationPlan other = plannedAndShown(limitsOf(config), validation);
    expectAGoodPlan(other, config);
    EXPECT_DOUBLE_EQ(other.trajectory.base_frequency_hz, 0.125);
    EXPECT_NE(main.trajectory.a, other.trajectory.a);
    EXPECT_NE(main.trajectory.q_start, other.trajectory.q_start);
  }
}

TEST(ExcitationPlan, IsDeterministic) {
  const ExcitationLimits limits = limitsOf(physicalConfig());
  ExcitationOptions options;
  options.restarts = 2;
  options.iterations = 100;
  const ExcitationPlan first = planExcitation(limits, options), second = planExcitation(limits, options);
  EXPECT_EQ(first.trajectory.a, second.trajectory.a);
  EXPECT_EQ(first.trajectory.b, second.trajectory.b);
  EXPECT_EQ(first.trajectory.q_start, second.trajectory.q_start);
  EXPECT_EQ(first.condition_number, second.condition_number);
  options.seed = 2;
  EXPECT_NE(planExcitation(limits, options).trajectory.a, first.trajectory.a);
}

TEST(ExcitationPlan, TheOptionsShapeTheTrajectory) {
  ExcitationOptions options;
  options.base_frequency_hz = 0.2;
  options.harmonics = 3;
  options.periods = 2;
  options.restarts = 2;
  options.iterations = 100;
  const ExcitationPlan plan = planExcitation(limitsOf(lectureConfig()), options);
  ASSERT_TRUE(plan.ok()) << plan.reason();
  EXPECT_DOUBLE_EQ(plan.duration_s, 10.0);
  EXPECT_EQ(plan.trajectory.harmonics, 3);
  for (const auto& joint : plan.trajectory.a) EXPECT_EQ(joint[3], 0.0);  // no fourth harmonic

  ExcitationOptions half = options;
  half.amplitude_scale = 0.5;
  const ExcitationPlan small = planExcitation(limitsOf(lectureConfig()), half);
  ASSERT_TRUE(small.ok()) << small.reason();
  EXPECT_LE(small.extremes.max_speed_rad_s.maxCoeff(), 0.5 * 0.8 * 2.0);
}

}  // namespace
}  // namespace arm
