#pragma once
// What identification records of every tick of a run on the arm: the state's time, the measured joint
// positions and velocities, and the torque the arm got (the state's `torque` field).
#include <string>
#include <vector>

#include "arm_math/types.hpp"

namespace arm {

struct RecordedTick {
  double t_s = 0.0;  // the state's own clock
  JointVector position_rad = JointVector::Zero();
  JointVector velocity_rad_s = JointVector::Zero();
  JointVector torque_Nm = JointVector::Zero();
};

using Recording = std::vector<RecordedTick>;

}  // namespace arm

namespace arm {

// Why a recording cannot be identified from, in words, or "" when it can: too few ticks, a value that is not
// finite, a time that does not increase, or a gap longer than max_gap_periods (states were lost: shorter gaps,
// a missed tick or two, are interpolated over).
inline constexpr double kMaxRecordingGapPeriods = 10.0;
std::string recordingProblem(const Recording& recording, double period_s, int min_ticks,
                             double max_gap_periods = kMaxRecordingGapPeriods);

}  // namespace arm
