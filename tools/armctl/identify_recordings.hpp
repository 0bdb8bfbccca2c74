#pragma once
// armctl identify reads what it needs from an LCM log of the run, its own or one lcm-logger wrote: each
// excitation sent (ARM_EXCITATION), and the states while the controller played it, that is while its status named
// the excitation and said "moving". A live run and --from-log on its log therefore see the same data. Where the
// drives report their torque apart from the states (ARM_DRIVE_TORQUE), the recorded torque is theirs.
#include <cstdint>
#include <string>
#include <vector>

#include "arm_identify/recording.hpp"
#include "arm_identify/reported_torque.hpp"
#include "arm_lcm/channels.hpp"
#include "arm_math/fourier_trajectory.hpp"

namespace arm::armctl {

struct ExcitationRecording {
  std::string name;  // "identify" or "validate", as armctl identify names them
  int64_t id = 0;    // the excitation's utime
  FourierTrajectory trajectory;
  Recording ticks;
  bool completed = false;  // the controller held after it: it ran to its end
  std::string ended;       // how it ended otherwise, in words ("" while unknown)
  ReportedTorqueUse torque;  // which joints' torque is their drive's reports (ARM_DRIVE_TORQUE), else the states'
};

struct IdentifyLog {
  std::vector<ExcitationRecording> excitations;  // in the order they were sent
  int64_t events = 0;
  int64_t malformed = 0;       // undecodable states, statuses or excitations: counted and skipped
  int64_t repeated_states = 0;  // a lockstep resend (the same seq) is kept once
  int64_t same_time_states = 0;  // two states stamped alike: the later one is kept
  int64_t out_of_order_states = 0;  // stamped before the state before them: skipped
  int64_t torque_reports = 0;       // the drives' torque reports (ARM_DRIVE_TORQUE) read
  std::string bridge_protocol;      // the drives' protocol, when a bridge's status is in the log ("odrive", "mit")
};

// report_lag_s: where a drive's torque report acts, after its stamp; max_gap_s: the longest silence of a drive's
// reports interpolated over, if longer than a few reports (useReportedTorque). Throws std::runtime_error when the
// file cannot be opened.
IdentifyLog readIdentifyLog(const std::string& path, const Channels& channels, double report_lag_s = 0.0,
                            double max_gap_s = 0.0);

// The last recording of that name, or null.
const ExcitationRecording* findExcitation(const IdentifyLog& log, const std::string& name);

}  // namespace arm::armctl
