// MotionController's elbow choices, closed over the seed model in-process: down from up in joint space, and
// "nearest" picking the IK solution nearest the joints.
#include "motion_controller.hpp"

#include <gtest/gtest.h>

#include <vector>

#include "arm_math/angles.hpp"
#include "closed_loop_sim.hpp"
#include "motion_controller_test_support.hpp"

namespace arm {
namespace {

TEST(MotionController, ElbowDownFromElbowUpMovesInJointSpace) {
  Sim sim(defaults());
  moveToReachable(sim, 1);
  ASSERT_LT(sim.q()[1], -0.1);
  const TargetDecision d = sim.controller().setPoseTarget(kReachable, ElbowChoice::Down, 2);
  ASSERT_TRUE(d.accepted) << d.message;
  EXPECT_TRUE(contains(d.message, "joint space")) << d.message;
  EXPECT_EQ(sim.controller().targetElbow(), Elbow::Down);
  EXPECT_EQ(sim.controller().mode(), ControllerMode::Moving);
  ASSERT_GT(sim.runUntilHolding(15.0), 0.0) << "never held";
  sim.run(1.0);
  EXPECT_GT(sim.q()[1], 0.0) << "q = " << sim.q().transpose();
  EXPECT_TRUE(poseNear(sim.pose(), kReachable, 1e-3, 2e-3));
  const IkResult ik = inverseKinematics(sim.controller().geometry(), kReachable);
  EXPECT_LT((sim.q() - ik.solution(Elbow::Down).q).cwiseAbs().maxCoeff(), 2e-3);
}

// The IK branch whose joints are nearer the arm's (angles compared the short way round).
Elbow nearerBranch(const ArmGeometry& geometry, const Pose2d& pose, const JointVector& q) {
  const IkResult ik = inverseKinematics(geometry, pose, q[0]);
  auto distance = [&](Elbow e) {
    JointVector d;
    for (int i = 0; i < kNumJoints; ++i) d[i] = wrapToPi(ik.solution(e).q[i] - q[i]);
    return d.norm();
  };
  return distance(Elbow::Up) <= distance(Elbow::Down) ? Elbow::Up : Elbow::Down;
}

TEST(MotionController, ElbowNearestPicksTheSolutionNearestTheJoints) {
  const Pose2d goal{0.15, 0.25, degToRad(60.0)};
  struct Case {
    const char* name;
    JointVector q0;  // held in joint space first
  };
  std::vector<Elbow> chosen;
  for (const Case& c : {Case{"from elbow up", {0.9, -1.2, 0.5}}, Case{"from elbow down", {0.2, 1.3, -0.4}}}) {
    SCOPED_TRACE(c.name);
    Sim sim(defaults());
    sim.run(0.01);
    ASSERT_TRUE(sim.controller().setJointTarget(c.q0, 1).accepted);
    ASSERT_GT(sim.runUntilHolding(10.0), 0.0);
    const Elbow expected = nearerBranch(sim.controller().geometry(), goal, sim.q());
    const TargetDecision d = sim.controller().setPoseTarget(goal, ElbowChoice::Nearest, 2);
    ASSERT_TRUE(d.accepted) << d.message;
    EXPECT_EQ(sim.controller().targetElbow(), expected);
    ASSERT_GT(sim.runUntilHolding(15.0), 0.0);
    sim.run(1.0);
    EXPECT_TRUE(poseNear(sim.pose(), goal, 1e-3, 2e-3));
    EXPECT_EQ(elbowOf(sim.q()), expected) << "q = " << sim.q().transpose();
    chosen.push_back(expected);
  }
  // The two starts really were nearer different branches.
  ASSERT_EQ(chosen.size(), 2u);
  EXPECT_EQ(chosen[0], Elbow::Up);
  EXPECT_EQ(chosen[1], Elbow::Down);
}

}  // namespace
}  // namespace arm
