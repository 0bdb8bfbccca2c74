// The excitation's limits: honoured when tightened, and each request that nothing can fit refused with a reason
// that names the limit. checkExcitation alone refuses a trajectory that breaks one.
#include "excitation_test_support.hpp"

namespace arm {
namespace {

ExcitationOptions quick() {
  ExcitationOptions o;
  o.restarts = 2;
  o.iterations = 150;
  return o;
}

TEST(ExcitationLimits, ANarrowJointRangeIsKept) {
  SystemConfig config = lectureConfig();
  config.limits.min_rad = JointVector(-0.5, 0.2, -0.4);
  config.limits.max_rad = JointVector(0.5, 0.6, 0.4);
  const ExcitationPlan plan = planExcitation(limitsOf(config), quick());
  ASSERT_TRUE(plan.ok()) << plan.reason();
  expectRestAtBothEnds(plan.trajectory);
  expectInsideLimits(plan.trajectory, config);
}

TEST(ExcitationLimits, ALowVelocityLimitIsKept) {
  SystemConfig config = physicalConfig();
  config.controller.joint_control.velocity_max_rad_s = JointVector(0.4, 0.3, 0.5);
  const ExcitationPlan plan = planExcitation(limitsOf(config), quick());
  ASSERT_TRUE(plan.ok()) << plan.reason();
  expectInsideLimits(plan.trajectory, config);
  for (int i = 0; i < kNumJoints; ++i) EXPECT_EQ(plan.bound_by[static_cast<size_t>(i)], AmplitudeBound::Speed) << i;
}

TEST(ExcitationLimits, TighterMarginsAreKept) {
  const SystemConfig config = physicalConfig();
  ExcitationOptions options = quick();
  options.margins.position_margin_rad = 0.5;
  options.margins.speed_share = 0.5;
  options.margins.acceleration_limit_rad_s2 = 2.0;
  options.margins.torque_share = 0.3;
  const ExcitationPlan plan = planExcitation(limitsOf(config), options);
  ASSERT_TRUE(plan.ok()) << plan.reason();
  expectInsideLimits(plan.trajectory, config, options.margins);
}

TEST(ExcitationLimits, ATorqueLimitBelowTheHoldTorqueIsNamed) {
  // Near stretched out (every joint within 0.2 rad of 0), holding the arm takes about 4.8 N m at joint 1, above
  // 45 % of its 10 N m.
  SystemConfig config = physicalConfig();
  config.limits.min_rad = JointVector::Constant(-0.3);
  config.limits.max_rad = JointVector::Constant(0.3);
  const ExcitationPlan plan = planExcitation(limitsOf(config), quick());
  ASSERT_FALSE(plan.ok());
  EXPECT_EQ(plan.verdict.fault, ExcitationFault::HoldTorqueTooHigh);
  EXPECT_EQ(plan.verdict.joint, 0);
  EXPECT_GT(plan.verdict.value, 4.5);
  EXPECT_EQ(plan.trajectory.sample(3.0).velocity_rad_s, JointVector::Zero());  // nothing to play by mistake
  EXPECT_NE(plan.reason().find("joint 1 needs"), std::string::npos) << plan.reason();
  EXPECT_NE(plan.reason().find("45 % of controller.torque_limit_Nm (4.500 of 10.000 N m)"), std::string::npos)
      << plan.reason();
}

TEST(ExcitationLimits, AJointRangeNarrowerThanItsMarginsIsNamed) {
  SystemConfig config = lectureConfig();
  config.limits.min_rad[1] = 0.0;
  config.limits.max_rad[1] = 0.15;
  const ExcitationPlan plan = planExcitation(limitsOf(config), quick());
  ASSERT_FALSE(plan.ok());
  EXPECT_EQ(plan.verdict.fault, ExcitationFault::JointRangeTooNarrow);
  EXPECT_EQ(plan.reason(),
            "joint 2's range (arm.joint_min_rad to arm.joint_max_rad) is 0.150 rad, no wider than its margins at both "
            "ends (0.200 rad): it has no room to move");
}

TEST(ExcitationLimits, LimitsThatLeaveTooLittleMotionAreNamed) {
  SystemConfig config = lectureConfig();
  config.controller.joint_control.velocity_max_rad_s = JointVector::Constant(0.01);
  const ExcitationPlan plan = planExcitation(limitsOf(config), quick());
  ASSERT_FALSE(plan.ok());
  EXPECT_EQ(plan.verdict.fault, ExcitationFault::PoorlyConditioned);
  EXPECT_NE(plan.reason().find("above max_condition_number (1000)"), std::string::npos) << plan.reason();
  EXPECT_NE(plan.reason().find("what sets each joint's amplitude: joint 1: speed"), std::string::npos) << plan.reason();
  expectInsideLimits(plan.trajectory, config);  // what was found is still inside: it is refused for its use
}

TEST(ExcitationLimits, AnOptionOutOfRangeIsNamed) {
  ExcitationOptions options;
  options.harmonics = 9;
  EXPECT_EQ(planExcitation(limitsOf(lectureConfig()), options).reason(), "harmonics is 9: expected 1 to 8");
  options = {};
  options.margins.speed_share = 1.5;
  EXPECT_EQ(planExcitation(limitsOf(lectureConfig()), options).reason(), "speed_share is 1.5: expected in (0, 1]");
}

TEST(ExcitationLimits, WithoutGravityLinkOnesMomentsAreReportedUnexcited) {
  ExcitationLimits limits = limitsOf(lectureConfig());
  limits.model.gravity_m_s2 = 0.0;
  const ExcitationPlan plan = planExcitation(limits, quick());
  ASSERT_TRUE(plan.ok()) << plan.reason();
  EXPECT_EQ(plan.unexcited_parameters, (std::vector<int>{kBaseMomentX1, kBaseMomentY1}));
  EXPECT_TRUE(planExcitation(limitsOf(lectureConfig()), quick()).unexcited_parameters.empty());
}

// A trajectory of one harmonic on joint 1, at rest at its start: b = 0 and a single a is not at rest.
FourierTrajectory oneHarmonic(double amplitude_rad) {
  FourierTrajectory t;
  t.harmonics = 2;
  t.q_start = JointVector(-1.5, 0.0, 0.0);
  t.a[0] = {2.0 * amplitude_rad, -amplitude_rad};  // sum l a_l = 0
  return t;
}

TEST(ExcitationCheck, EachBrokenLimitIsNamed) {
  const SystemConfig config = lectureConfig();
  const ExcitationLimits limits = limitsOf(config);
  EXPECT_TRUE(checkExcitation(oneHarmonic(0.5), limits, {}).verdict.ok());

  FourierTrajectory moving = oneHarmonic(0.5);
  moving.a[1][0] = 0.1;
  EXPECT_EQ(checkExcitation(moving, limits, {}).verdict.fault, ExcitationFault::NotAtRest);

  FourierTrajectory fast = oneHarmonic(0.5);
  fast.base_frequency_hz = 0.4;
  const ExcitationVerdict too_fast = checkExcitation(fast, limits, {}).verdict;
  EXPECT_EQ(too_fast.fault, ExcitationFault::TooFast);
  EXPECT_EQ(too_fast.joint, 0);
  EXPECT_NE(describe(too_fast).find("above 80 % of its velocity limit (1.600 of 2.000 rad/s, the least of "
                                    "controller.velocity_limit_rad_s and arm.joint_velocity_limit_rad_s)"),
            std::string::npos)
      << describe(too_fast);

  FourierTrajectory far = oneHarmonic(1.2);
  far.base_frequency_hz = 0.02;
  const ExcitationVerdict below = checkExcitation(far, limits, {}).verdict;
  EXPECT_EQ(below.fault, ExcitationFault::BelowJointMin) << describe(below);
  EXPECT_NE(describe(below).find("past arm.joint_min_rad plus its margin (-3.042 rad)"), std::string::npos)
      << describe(below);

  ExcitationLimits weak = limits;
  weak.torque_limit_Nm = JointVector::Constant(1.0);
  const ExcitationVerdict torque = checkExcitation(oneHarmonic(0.5), weak, {}).verdict;
  EXPECT_EQ(torque.fault, ExcitationFault::TooMuchTorque) << describe(torque);
  EXPECT_NE(describe(torque).find("controller.torque_limit_Nm"), std::string::npos) << describe(torque);
}

}  // namespace
}  // namespace arm
