#pragma once
// An excitation trajectory as the ARM_EXCITATION message the controller plays (arm.excitation_t), and its sending:
// the bus signs it when it has a key, as every message that moves the arm. armctl identify builds on it.
#include <arm/excitation_t.hpp>

#include <cstdint>
#include <string>

#include "arm_lcm/channels.hpp"
#include "arm_lcm/lcm_bus.hpp"
#include "arm_math/fourier_trajectory.hpp"

namespace arm::armctl {

// The message for `trajectory`, named `name`, with `utime` as its id (newer than the newest target: the wall clock).
// Coefficients past the trajectory's harmonics are sent as 0.
arm::excitation_t toExcitationMessage(const FourierTrajectory& trajectory, const std::string& name, int64_t utime);

// Publishes it on channels.excitation; false if it could not be sent.
bool publishExcitation(LcmBus& bus, const Channels& channels, const arm::excitation_t& message);

}  // namespace arm::armctl
