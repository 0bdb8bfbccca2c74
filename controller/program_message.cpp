#include "program_message.hpp"

#include <arm/pose_target_t.hpp>
#include <arm/program_move_t.hpp>

#include <cmath>

namespace arm {
namespace {

std::optional<ProgramMove::Kind> kindOf(int8_t code) {
  switch (code) {
    case arm::program_move_t::POSE: return ProgramMove::Kind::Pose;
    case arm::program_move_t::JOINT: return ProgramMove::Kind::Joint;
    case arm::program_move_t::ARC: return ProgramMove::Kind::Arc;
    default: return std::nullopt;
  }
}

}  // namespace

std::optional<ElbowChoice> elbowChoiceOfCode(int8_t code) {
  switch (code) {
    case arm::pose_target_t::ELBOW_DEFAULT: return ElbowChoice::Default;
    case arm::pose_target_t::ELBOW_UP: return ElbowChoice::Up;
    case arm::pose_target_t::ELBOW_DOWN: return ElbowChoice::Down;
    case arm::pose_target_t::ELBOW_NEAREST: return ElbowChoice::Nearest;
    default: return std::nullopt;
  }
}

std::optional<ProgramRefusal> toProgramMoves(const arm::program_t& program,
                                             std::array<ProgramMove, kMaxProgramMoves>& moves, int& count) {
  if (program.utime <= 0) {
    return ProgramRefusal{DropReason::OutOfRange, "program utime " + std::to_string(program.utime) +
                                                      ": it must be > 0 (the sender's clock, us)"};
  }
  if (program.num_moves < 1 || program.num_moves > kMaxProgramMoves) {
    return ProgramRefusal{DropReason::WrongSize, "a program has 1 to " + std::to_string(kMaxProgramMoves) +
                                                     " moves, not " + std::to_string(program.num_moves)};
  }
  if (program.name.size() > kMaxProgramName) {
    return ProgramRefusal{DropReason::OutOfRange, "the program's name has " + std::to_string(program.name.size()) +
                                                      " bytes, more than " + std::to_string(kMaxProgramName)};
  }
  for (int i = 0; i < program.num_moves; ++i) {
    const arm::program_move_t& in = program.moves[static_cast<size_t>(i)];
    const std::string which = "move " + std::to_string(i + 1) + ": ";
    const auto kind = kindOf(in.kind);
    if (!kind) {
      return ProgramRefusal{DropReason::OutOfRange, which + "kind " + std::to_string(in.kind) +
                                                        " is not one of POSE (1), JOINT (2), ARC (3)"};
    }
    const auto elbow = elbowChoiceOfCode(in.elbow);
    if (!elbow) {
      return ProgramRefusal{DropReason::OutOfRange,
                            which + "elbow " + std::to_string(in.elbow) +
                                " is not one of ELBOW_DEFAULT (0), ELBOW_UP (1), ELBOW_DOWN (2), ELBOW_NEAREST (3)"};
    }
    ProgramMove& m = moves[static_cast<size_t>(i)];
    m.kind = *kind;
    m.target = {in.target[0], in.target[1], in.target[2]};
    m.via = {in.via[0], in.via[1]};
    m.elbow = *elbow;
    m.speed = in.speed;
    m.blend_radius = in.blend_radius;
    m.dwell_s = in.dwell_s;
    if (!m.target.allFinite() || !m.via.allFinite() || !std::isfinite(m.speed) || !std::isfinite(m.blend_radius) ||
        !std::isfinite(m.dwell_s)) {
      return ProgramRefusal{DropReason::NonFinite, which + "a value is not finite (NaN or Inf)"};
    }
  }
  count = program.num_moves;
  return std::nullopt;
}

}  // namespace arm
