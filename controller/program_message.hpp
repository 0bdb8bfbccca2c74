#pragma once
// An ARM_PROGRAM message (arm.program_t) into the motion controller's moves. What is not fit to plan (an unknown
// kind or elbow, a value not finite, no moves, a name too long) is refused here with the move named; the values'
// ranges and the path are the planner's to check.
#include <arm/program_t.hpp>

#include <array>
#include <optional>
#include <string>

#include "arm_lcm/message_checks.hpp"
#include "program_planner.hpp"

namespace arm {

inline constexpr size_t kMaxProgramName = 256;

// pose_target_t's ELBOW_* code as the controller's choice; nothing for an unknown code.
std::optional<ElbowChoice> elbowChoiceOfCode(int8_t code);

struct ProgramRefusal {
  DropReason reason;
  std::string message;
};

std::optional<ProgramRefusal> toProgramMoves(const arm::program_t& program,
                                             std::array<ProgramMove, kMaxProgramMoves>& moves, int& count);

}  // namespace arm
