// ARM_PROGRAM through the controller node, in-process in lockstep: a program of five blended moves runs to its end
// with its progress in the status; a program with one bad move is refused whole, naming the move, and the arm
// keeps its target; hostile programs are dropped or refused with their reason.
#include <arm/pose_target_t.hpp>
#include <arm/program_move_t.hpp>
#include <arm/program_t.hpp>
#include <gtest/gtest.h>

#include <cmath>
#include <limits>
#include <string>
#include <vector>

#include "in_process_arm.hpp"

namespace arm::test {
namespace {

arm::program_move_t pose(double x, double y, double alpha_rad, double blend) {
  arm::program_move_t m;
  m.kind = arm::program_move_t::POSE;
  m.target[0] = x;
  m.target[1] = y;
  m.target[2] = alpha_rad;
  m.via[0] = m.via[1] = 0.0;
  m.elbow = arm::pose_target_t::ELBOW_DEFAULT;
  m.speed = 1.0;
  m.blend_radius = blend;
  m.dwell_s = 0.0;
  return m;
}

arm::program_t fiveMoves() {
  arm::program_t p;
  p.utime = 0;
  p.name = "five corners";
  p.moves = {pose(0.30, 0.10, 0.52, 0.02), pose(0.22, 0.20, 1.05, 0.02), pose(0.10, 0.28, 1.57, 0.02),
             pose(0.18, 0.12, 0.79, 0.02), pose(0.30, 0.05, 0.0, 0.0)};
  p.num_moves = static_cast<int32_t>(p.moves.size());
  return p;
}

std::vector<uint8_t> encode(const arm::program_t& p) {
  std::vector<uint8_t> bytes(static_cast<size_t>(p.getEncodedSize()));
  p.encode(bytes.data(), 0, static_cast<int>(bytes.size()));
  return bytes;
}

class ProgramMessages : public ::testing::Test {
 protected:
  ProgramMessages() : arm_(/*lockstep=*/true) {
    arm_.startController();
    EXPECT_TRUE(arm_.tickUntil([&] { return arm_.seen().has_status && arm_.status().states_received > 0; }));
  }
  InProcessArm arm_;
};

TEST_F(ProgramMessages, AProgramRunsToItsEndWithItsProgressInTheStatus) {
  const int64_t id = arm_.sendProgram(fiveMoves());
  ASSERT_TRUE(arm_.tickUntil([&] { return arm_.status().target_utime == id; }));
  EXPECT_EQ(arm_.status().target_type, arm::controller_status_t::TARGET_PROGRAM);
  EXPECT_EQ(arm_.status().program_name, "five corners");
  EXPECT_EQ(arm_.status().program_moves, 5);
  EXPECT_EQ(arm_.status().message.rfind("program of 5 moves", 0), 0u) << arm_.status().message;
  std::vector<int> moves_seen;
  ASSERT_TRUE(arm_.tickUntil([&] {
    const int move = arm_.status().program_move;
    if (moves_seen.empty() || moves_seen.back() != move) moves_seen.push_back(move);
    return arm_.targetSettled(id);
  }, 40'000));
  EXPECT_EQ(moves_seen, (std::vector<int>{1, 2, 3, 4, 5}));
  EXPECT_EQ(arm_.status().mode, "holding");
  EXPECT_NEAR(arm_.status().tool_pose[0], 0.30, 1e-3);
  EXPECT_NEAR(arm_.status().tool_pose[1], 0.05, 1e-3);
  EXPECT_DOUBLE_EQ(arm_.status().trajectory_progress, 1.0);
}

TEST_F(ProgramMessages, AProgramWithOneBadMoveIsRefusedWholeAndTheTargetStays) {
  const int64_t target = arm_.sendJointTarget({0.3, 0.2, 0.1});
  ASSERT_TRUE(arm_.tickUntil([&] { return arm_.targetSettled(target); }, 20'000));
  arm::program_t bad = fiveMoves();
  bad.moves[2] = pose(0.0, 0.0, 0.0, 0.0);  // the wrist over the base: out of reach of the inner radius
  bad.moves[2].target[0] = 0.5;
  const int64_t id = arm_.sendProgram(bad);
  ASSERT_TRUE(arm_.tickUntil([&] { return arm_.status().last_rejected_utime == id; }));
  EXPECT_EQ(arm_.status().last_rejection.rfind("move 3: ", 0), 0u) << arm_.status().last_rejection;
  EXPECT_EQ(arm_.status().target_utime, target);
  EXPECT_EQ(arm_.status().target_type, arm::controller_status_t::TARGET_JOINT);
}

TEST_F(ProgramMessages, HostileProgramsAreDroppedOrRefusedWithTheirReason) {
  const DropCounters before = arm_.controller()->drops();
  // More moves than a program may hold: the bytes are well formed, the count is refused before decoding.
  arm::program_t long_one = fiveMoves();
  long_one.utime = 50;
  while (long_one.moves.size() < 33) long_one.moves.push_back(long_one.moves.back());
  long_one.num_moves = 33;
  arm_.publishAsIntruder(arm_.channels().program, encode(long_one));
  arm_.ticks(2);  // the newest program of a wake-up is taken in: one at a time
  // A count that promises more moves than the bytes hold.
  arm::program_t short_one = fiveMoves();
  short_one.utime = 51;
  std::vector<uint8_t> bytes = encode(short_one);
  bytes.resize(bytes.size() - 10);
  arm_.publishAsIntruder(arm_.channels().program, bytes);
  arm_.ticks(20);
  EXPECT_EQ(arm_.controller()->drops().undecodable, before.undecodable + 2);

  // An unknown kind, and a NaN: refused, naming the move.
  arm::program_t unknown = fiveMoves();
  unknown.moves[1].kind = 9;
  const int64_t id = arm_.sendProgram(unknown);
  ASSERT_TRUE(arm_.tickUntil([&] { return arm_.status().last_rejected_utime == id; }));
  EXPECT_EQ(arm_.status().last_rejection, "move 2: kind 9 is not one of POSE (1), JOINT (2), ARC (3)");
  arm::program_t nan = fiveMoves();
  nan.moves[4].target[1] = std::numeric_limits<double>::quiet_NaN();
  const int64_t nan_id = arm_.sendProgram(nan);
  ASSERT_TRUE(arm_.tickUntil([&] { return arm_.status().last_rejected_utime == nan_id; }));
  EXPECT_EQ(arm_.status().last_rejection, "move 5: a value is not finite (NaN or Inf)");
  EXPECT_EQ(arm_.controller()->drops().out_of_range, before.out_of_range + 1);
  EXPECT_EQ(arm_.controller()->drops().non_finite, before.non_finite + 1);
  EXPECT_EQ(arm_.status().target_type, arm::controller_status_t::TARGET_NONE) << "nothing was taken";
}

}  // namespace
}  // namespace arm::test
