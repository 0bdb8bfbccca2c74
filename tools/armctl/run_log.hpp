#pragma once
// A recorded run: one sample per joint state in an LCM log, with the controller status that was current
// when the state arrived. armctl log2csv writes it as CSV, armctl plot draws it.
#include <cstdint>
#include <iosfwd>
#include <optional>
#include <string>
#include <vector>

#include "arm_config/config.hpp"
#include "arm_lcm/channels.hpp"
#include "arm_math/kinematics.hpp"

namespace arm::armctl {

struct StatusSample {
  JointVector q_ref = JointVector::Zero();
  std::optional<Pose2d> target;  // the active target's pose, if any
  std::string mode;
  int program_move = 0;   // the program's running move, from 1; 0 without a program
  std::string motion_state;  // "running", "stopping", "pausing" or "paused"
};

struct RunSample {
  int64_t utime = 0;  // the state's own time stamp [us]
  int64_t seq = 0;
  JointVector q = JointVector::Zero();
  JointVector torque = JointVector::Zero();  // applied in the step that produced this state
  Pose2d tool;                               // direct kinematics of q
  std::optional<StatusSample> status;        // nothing before the first controller status
};

struct RunLog {
  std::vector<RunSample> samples;
  int64_t events = 0;             // every event of the log, on any channel
  int64_t statuses = 0;           // controller statuses used
  int64_t repeated_states = 0;    // a state resent with the same seq (lockstep resend) is kept once
  int64_t malformed_states = 0;   // undecodable, wrong size or non-finite: counted and skipped
  int64_t malformed_statuses = 0;
};

// Reads the state and controller status channels of `channels` from an LCM log file. Throws
// std::runtime_error when the file cannot be opened.
RunLog readRunLog(const std::string& path, const Channels& channels, const ArmGeometry& geometry);

// readRunLog on the config's channels (its channel prefix), telling stderr what was read, or why nothing was.
RunLog readRunLogReporting(const std::string& path, const SystemConfig& config);

// One line for people: what was read and what was skipped.
std::string describe(const RunLog& run);

// The CSV columns, in order (docs/recording.md, "armctl log2csv", explains each).
const std::vector<std::string>& csvColumns();
// A program's moves as they started: when, which, and where the tool was.
struct MoveStart {
  double t_s = 0.0;  // from the first sample
  int move = 0;
  Pose2d tool;
};
std::vector<MoveStart> moveStarts(const RunLog& run);

// A header line, then one row per sample. Radians, metres, N m, seconds; empty cells where a sample
// has no controller status or no target.
void writeCsv(std::ostream& out, const RunLog& run);

}  // namespace arm::armctl
