#pragma once
// armctl identify's estimation, on the recordings of its two runs: the base parameters from the first, a
// physically consistent arm from them and the prior (the config the user started from), and the torque that arm
// predicts on the second run, against what was measured. Each step that fails says why, and nothing else is used.
#include <string>

#include "arm_identify/base_fit.hpp"
#include "arm_identify/consistent_fit.hpp"
#include "arm_identify/filtered_motion.hpp"
#include "arm_identify/torque_validation.hpp"
#include "identify_recordings.hpp"

namespace arm::armctl {

struct Identification {
  std::string error;  // "" when every step held
  BaseFit base;
  ConsistentFit consistent;
  TorqueValidation validation;
  double duration_s = 0.0;  // of the identification run
  int ticks = 0;            // recorded in it
  ReportedTorqueUse torque;      // which joints' torque came from their drive's reports (both runs alike)
  std::array<bool, kNumJoints> torque_commanded{};  // the bridge's command: an ODrive drive that reports none
  bool ok() const { return error.empty(); }
};

// The arm moved as the excitation asked, on every joint: less than a fifth of the planned swing means it did not
// follow (brakes, a disarmed drive, a reflex): "" or the reason.
std::string followedProblem(const ExcitationRecording& run);

// A gap of states up to max_gap_periods is interpolated over; a longer one refuses the run.
Identification identifyArm(const ExcitationRecording& identify, const ExcitationRecording& validate,
                           const RigidBodyParams& prior, const FilterOptions& filter,
                           double max_gap_periods = kMaxRecordingGapPeriods);

}  // namespace arm::armctl
