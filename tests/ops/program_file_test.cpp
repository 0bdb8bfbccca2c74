// armctl run's program files: every key read with its unit, and every mistake named with the file, the move and the
// key, before anything is sent.
#include "program_file.hpp"

#include <arm/pose_target_t.hpp>
#include <arm/program_move_t.hpp>
#include <gtest/gtest.h>

#include <cmath>
#include <numbers>
#include <string>

namespace arm::armctl {
namespace {

constexpr double kDeg = std::numbers::pi / 180.0;

std::string errorOf(const std::string& text) {
  try {
    parseProgram(text, "p.toml", false);
  } catch (const ProgramFileError& e) {
    return e.what();
  }
  return "no error";
}

TEST(ProgramFile, TheShippedDemoProgramReadsAsFiveMoves) {
  const arm::program_t p = readProgramFile(ARM_DEMO_PROGRAM, false);
  EXPECT_EQ(p.name, "five moves");
  ASSERT_EQ(p.num_moves, 5);
  EXPECT_EQ(p.moves[0].kind, arm::program_move_t::POSE);
  EXPECT_NEAR(p.moves[0].target[2], 30.0 * kDeg, 1e-15);
  EXPECT_EQ(p.moves[0].blend_radius, 0.02);
  EXPECT_EQ(p.moves[1].speed, 0.5);
  EXPECT_EQ(p.moves[2].kind, arm::program_move_t::ARC);
  EXPECT_EQ(p.moves[2].via[0], 0.16);
  EXPECT_EQ(p.moves[3].dwell_s, 0.5);
  EXPECT_EQ(p.moves[4].kind, arm::program_move_t::JOINT);
  EXPECT_NEAR(p.moves[4].target[1], -60.0 * kDeg, 1e-15);
  EXPECT_EQ(p.moves[4].blend_radius, 0.0) << "the last move ends at rest";
}

TEST(ProgramFile, RadiansFromTheFileOrTheCommandLine) {
  const std::string text = "angles = \"rad\"\n[[move]]\njoints = [0.5, -1.0, 0.25]\nelbow = \"nearest\"\n";
  const arm::program_t p = parseProgram(text, "p.toml", false);
  EXPECT_EQ(p.moves[0].target[0], 0.5);
  EXPECT_EQ(p.moves[0].elbow, arm::pose_target_t::ELBOW_NEAREST);
  const arm::program_t q = parseProgram("[[move]]\npose = [0.3, 0.1, 1.0]\n", "p.toml", true);
  EXPECT_EQ(q.moves[0].target[2], 1.0);
  EXPECT_EQ(q.moves[0].speed, 1.0);
  try {
    parseProgram("angles = \"deg\"\n[[move]]\npose = [0.3, 0.1, 90]\n", "p.toml", true);
    ADD_FAILURE() << "--rad over a file in degrees was taken";
  } catch (const ProgramFileError& e) {
    EXPECT_STREQ(e.what(), "p.toml: angles: the file says \"deg\", and --rad says radians: drop one");
  }
}

TEST(ProgramFile, EveryMistakeNamesTheMoveAndTheKey) {
  EXPECT_EQ(errorOf("[[move]]\npose = [0.3, 0.1]\n"), "p.toml: move 1.pose: must be an array of 3 numbers");
  EXPECT_EQ(errorOf("[[move]]\npose = [0.3, 0.1, 0]\n[[move]]\npose = [0.3, 0.1, 0]\nspeeed = 1\n"),
            "p.toml: move 2.speeed: unknown key");
  EXPECT_EQ(errorOf("[[move]]\npose = [0.3, 0.1, 0]\njoints = [0, 0, 0]\n"),
            "p.toml: move 1: needs exactly one of pose, joints or arc");
  EXPECT_EQ(errorOf("[[move]]\narc = [0.3, 0.1, 0]\n"), "p.toml: move 1.via: an arc needs a via point [x, y] it passes through");
  EXPECT_EQ(errorOf("[[move]]\njoints = [0, 0, 0]\nvia = [0, 0]\n"), "p.toml: move 1.via: only an arc has a via point");
  EXPECT_EQ(errorOf("[[move]]\npose = [0.3, 0.1, 0]\nspeed = 1.5\n"),
            "p.toml: move 1.speed: must be in (0, 1], a share of the top speed");
  EXPECT_EQ(errorOf("[[move]]\npose = [0.3, 0.1, 0]\nelbow = \"sideways\"\n"),
            "p.toml: move 1.elbow: must be \"default\", \"up\", \"down\" or \"nearest\"");
  EXPECT_EQ(errorOf("[[move]]\npose = [0.3, nan, 0]\n"), "p.toml: move 1.pose[1]: must be a finite number");
  EXPECT_EQ(errorOf("name = \"x\"\n"), "p.toml: move: a program needs at least one [[move]]");
  EXPECT_EQ(errorOf("colour = 3\n[[move]]\npose = [0.3, 0.1, 0]\n"), "p.toml: colour: unknown key");
  EXPECT_NE(errorOf("[[move]\n").find("p.toml: line 1: "), std::string::npos);
  std::string many;
  for (int i = 0; i < 33; ++i) many += "[[move]]\npose = [0.3, 0.1, 0]\n";
  EXPECT_EQ(errorOf(many), "p.toml: move: at most 32 moves, not 33");
}

}  // namespace
}  // namespace arm::armctl
