// Programs in the motion controller, closed over the simulated arm on both models: five moves with blends run to
// completion and keep within each blend's radius, with a continuous reference velocity; one bad move refuses the
// whole program and names it; an arc passes its via point; a dwell holds; stop and pause act on a program too.
#include <gtest/gtest.h>

#include <cmath>
#include <string>
#include <vector>

#include "motion_controller_test_support.hpp"

#ifndef ARM_PHYSICAL_CONFIG
#error "ARM_PHYSICAL_CONFIG must be the path of config/physical-arm.toml"
#endif

namespace arm::program_test {
namespace {

enum class Model { Lecture, PhysicalArm };

ProgramMove poseMove(double x, double y, double alpha_deg, double blend = 0.0) {
  ProgramMove m;
  m.kind = ProgramMove::Kind::Pose;
  m.target = {x, y, degToRad(alpha_deg)};
  m.blend_radius = blend;
  return m;
}

// Five moves around the workspace, elbow up, each corner blended within 2 cm.
std::vector<ProgramMove> fiveMoves() {
  return {poseMove(0.30, 0.10, 30.0, 0.02), poseMove(0.22, 0.20, 60.0, 0.02), poseMove(0.10, 0.28, 90.0, 0.02),
          poseMove(0.18, 0.12, 45.0, 0.02), poseMove(0.30, 0.05, 0.0)};
}

class Programs : public ::testing::TestWithParam<Model> {
 protected:
  Programs()
      : config_(GetParam() == Model::Lecture ? defaults() : loadConfigFile(ARM_PHYSICAL_CONFIG)), sim_(config_) {
    sim_.run(0.05);
  }
  MotionController& controller() { return sim_.controller(); }
  TargetDecision run(const std::vector<ProgramMove>& moves, int64_t id = 1) {
    return controller().setProgram(moves.data(), static_cast<int>(moves.size()), id);
  }
  double dt() const { return config_.loop.period_s(); }

  SystemConfig config_;
  Sim sim_;
};

TEST_P(Programs, FiveMovesWithBlendsRunToCompletionWithinEveryRadius) {
  const auto moves = fiveMoves();
  const TargetDecision d = run(moves);
  ASSERT_TRUE(d.accepted) << d.message;
  EXPECT_EQ(d.message.rfind("program of 5 moves", 0), 0u) << d.message;
  EXPECT_NE(d.message.find("4 corners blended"), std::string::npos) << d.message;
  EXPECT_EQ(controller().targetKind(), TargetKind::Program);
  EXPECT_EQ(controller().moveCount(), 5);

  // The reference, in the tool's space: near each corner it stays within the corner's radius, and it never stops
  // on the way (the blends flow); in joint space its velocity changes by a bounded step per tick.
  std::vector<int> seen_moves;
  double max_speed_step = 0.0;
  double min_speed_mid = INFINITY;
  JointVector last_ref = controller().qRef();
  double last_speed = 0.0;
  int ticks = 0;
  sim_.observe([&] {
    const JointVector ref = controller().qRef();
    const double speed = (ref - last_ref).norm() / dt();
    // After the first ticks, which go from the idle hold point (the encoder's reading plus w / kp) onto the path.
    if (ticks > 20) max_speed_step = std::max(max_speed_step, std::abs(speed - last_speed));
    const double progress = controller().trajectoryProgress();
    if (progress > 0.05 && progress < 0.95) min_speed_mid = std::min(min_speed_mid, speed);
    if (seen_moves.empty() || seen_moves.back() != controller().moveIndex()) seen_moves.push_back(controller().moveIndex());
    last_ref = ref;
    last_speed = speed;
    ++ticks;
  });
  ASSERT_GT(sim_.runUntilHolding(30.0), 0.0);
  EXPECT_EQ(seen_moves, (std::vector<int>{0, 1, 2, 3, 4}));
  EXPECT_GT(min_speed_mid, 1e-3) << "the arm stopped at a blended corner";
  // Continuous: the joint speed changes by at most 8 rad/s^2 x 1 ms a tick on this path (5.3e-3 measured on both
  // models), where a corner taken without a blend would change it by its whole value, 0.1 to 1 rad/s, at once.
  EXPECT_LT(max_speed_step, 8e-3) << "a jump in the joint-space reference velocity";
  EXPECT_TRUE(poseNear(sim_.pose(), Pose2d{0.30, 0.05, 0.0}, 1e-3, 2e-3));

  // Geometry of the path as it ran: the blends' points are within 2 cm of their corners.
  const CompositePath& path = controller().trajectory();
  for (int i = 0; i < path.pieceCount(); ++i) {
    if (path.piece(i).kind() != PathPiece::Kind::Blend) continue;
    const ProgramMove& before = moves[static_cast<size_t>(path.run(i).move - 1)];
    for (int k = 0; k <= 50; ++k) {
      const Eigen::Vector3d p = path.piece(i).point(path.piece(i).length() * k / 50);
      EXPECT_LE((p - before.target).norm(), 0.02 + 1e-12);
    }
  }
}

TEST_P(Programs, OneBadMoveRefusesTheWholeProgramAndNamesIt) {
  ASSERT_TRUE(controller().setPoseTarget(kReachable, ElbowChoice::Default, 7).accepted);
  auto moves = fiveMoves();
  moves[2] = poseMove(0.45, 0.05, 0.0);  // beyond the 0.42 m reach
  const TargetDecision d = run(moves, 8);
  EXPECT_FALSE(d.accepted);
  EXPECT_EQ(d.message.rfind("move 3: ", 0), 0u) << d.message;
  EXPECT_NE(d.message.find("out of reach"), std::string::npos) << d.message;
  EXPECT_EQ(controller().targetId(), 7) << "the active target stays in force";
  EXPECT_EQ(controller().targetKind(), TargetKind::Pose);

  moves = fiveMoves();
  moves[3].kind = ProgramMove::Kind::Joint;
  moves[3].target = {0.0, 3.5, 0.0};  // joint 2 beyond pi
  const TargetDecision limit = run(moves, 9);
  EXPECT_FALSE(limit.accepted);
  EXPECT_EQ(limit.message.rfind("move 4: joint target outside the limits", 0), 0u) << limit.message;

  moves = fiveMoves();
  moves[1].speed = 0.0;
  EXPECT_EQ(run(moves, 10).message, "move 2: speed 0 is outside (0, 1]");
  EXPECT_EQ(controller().setProgram(moves.data(), 0, 11).message, "a program has 1 to 32 moves, not 0");
  EXPECT_EQ(controller().targetId(), 7);
}

TEST_P(Programs, AnArcPassesItsViaPointAndADwellHolds) {
  ProgramMove start = poseMove(0.30, 0.0, 0.0);
  start.dwell_s = 0.5;
  ProgramMove arc = poseMove(0.0, 0.30, 90.0);
  arc.kind = ProgramMove::Kind::Arc;
  arc.via = {0.3 * std::sqrt(0.5), 0.3 * std::sqrt(0.5)};
  const std::vector<ProgramMove> moves{start, arc};
  const TargetDecision d = run(moves);
  ASSERT_TRUE(d.accepted) << d.message;
  double closest_to_via = INFINITY;
  double worst_off_circle = 0.0;
  double dwell_still = 0.0;  // the longest time the reference stood still at the first target
  double still = 0.0;
  JointVector last = controller().qRef();
  sim_.observe([&] {
    const Pose2d ref = forwardKinematics(config_.geometry, controller().qRef());
    closest_to_via = std::min(closest_to_via, std::hypot(ref.x - arc.via.x(), ref.y - arc.via.y()));
    if (controller().moveIndex() == 1) worst_off_circle = std::max(worst_off_circle, std::abs(std::hypot(ref.x, ref.y) - 0.3));
    still = (controller().qRef() - last).norm() == 0.0 && controller().moveIndex() == 0 ? still + dt() : 0.0;
    dwell_still = std::max(dwell_still, still);
    last = controller().qRef();
  });
  ASSERT_GT(sim_.runUntilHolding(30.0), 0.0);
  EXPECT_LT(closest_to_via, 1e-3);
  EXPECT_LT(worst_off_circle, 1e-9);
  EXPECT_NEAR(dwell_still, 0.5, 2 * dt());
  EXPECT_TRUE(poseNear(sim_.pose(), Pose2d{0.0, 0.30, degToRad(90.0)}, 1e-3, 2e-3));
}

TEST_P(Programs, AnArcThroughAPointOnTheLineIsRefused) {
  ProgramMove arc = poseMove(0.30, 0.10, 0.0);
  arc.kind = ProgramMove::Kind::Arc;
  const Pose2d here = controller().toolPose();  // where the controller measures the arm: the line's start
  arc.via = {0.5 * (here.x + 0.30), 0.5 * (here.y + 0.10)};
  const TargetDecision d = controller().setProgram(&arc, 1, 1);
  EXPECT_FALSE(d.accepted);
  EXPECT_NE(d.message.find("no circle passes through the start"), std::string::npos) << d.message;
}

TEST_P(Programs, StopAndPauseActOnAProgram) {
  const auto moves = fiveMoves();
  ASSERT_TRUE(run(moves).accepted);
  while (controller().moveIndex() < 2) sim_.step();
  controller().pause();
  sim_.run(2.0);
  ASSERT_EQ(controller().motionState(), MotionState::Paused);
  EXPECT_EQ(controller().moveIndex(), 2);
  controller().resume();
  while (controller().moveIndex() < 3) sim_.step();
  controller().stop();
  sim_.run(2.0);
  EXPECT_EQ(controller().mode(), ControllerMode::Holding);
  EXPECT_EQ(controller().targetKind(), TargetKind::None) << "the program is dropped";
  const Pose2d held = sim_.pose();
  sim_.run(1.0);
  EXPECT_TRUE(poseNear(sim_.pose(), held, 1e-4, 1e-3));
}

TEST_P(Programs, AProgramInterruptedByAFaultGoesOnFromTheMoveItWasIn) {
  const auto moves = fiveMoves();
  ASSERT_TRUE(run(moves).accepted);
  while (controller().moveIndex() < 2) sim_.step();
  controller().enterFault();
  sim_.run(1.0);
  EXPECT_GE(controller().moveIndex(), 2);
  EXPECT_EQ(controller().moveCount(), 5);
  ASSERT_GT(sim_.runUntilHolding(30.0), 0.0);
  EXPECT_TRUE(poseNear(sim_.pose(), Pose2d{0.30, 0.05, 0.0}, 1e-3, 2e-3));
}

INSTANTIATE_TEST_SUITE_P(BothModels, Programs, ::testing::Values(Model::Lecture, Model::PhysicalArm),
                         [](const auto& param_info) { return param_info.param == Model::Lecture ? "Lecture" : "PhysicalArm"; });

}  // namespace
}  // namespace arm::program_test
