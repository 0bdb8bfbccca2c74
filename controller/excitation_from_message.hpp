#pragma once
// An ARM_EXCITATION message (arm.excitation_t) into the trajectory the motion controller plays. What is not fit to
// play on its own (utime, name, a value not finite, harmonics, periods, frequency, duration) is refused here; the
// limits and where the arm is are the motion controller's to check.
#include <arm/excitation_t.hpp>

#include <optional>

#include "arm_math/fourier_trajectory.hpp"
#include "program_message.hpp"

namespace arm {

inline constexpr size_t kMaxExcitationName = kMaxProgramName;

// A refusal as a program's: the counter it goes to, and the reason in words.
std::optional<ProgramRefusal> toFourierTrajectory(const arm::excitation_t& message, FourierTrajectory& trajectory);

}  // namespace arm
