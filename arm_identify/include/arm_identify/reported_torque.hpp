#pragma once
// Drives that report the torque they give less often than the states come (ODrive's Get_Torques, every 10 ms or
// so): their reports put onto a recording's ticks, so that the fit uses the torque the drives gave rather than the
// one the bridge commanded.
#include <array>
#include <string>
#include <vector>

#include "arm_identify/recording.hpp"

namespace arm {

struct TorqueReport {
  double t_s = 0.0;  // its stamp, on the states' clock
  double torque_Nm = 0.0;
};
using TorqueReports = std::array<std::vector<TorqueReport>, kNumJoints>;  // per joint, in the order they came

// Up to this many reports lost in a row are interpolated over; a longer silence of a drive refuses the run, unless
// it is within the gap the user lets the states have (max_gap_s below, armctl identify --max-gap).
inline constexpr int kMaxLostReports = 4;

struct ReportedTorqueUse {
  std::array<bool, kNumJoints> reported{};   // joints whose torque in this run is their drive's reports
  std::array<double, kNumJoints> rate_hz{};  // their median report rate
  std::array<double, kNumJoints> longest_silence_s{};  // the longest time between two reports interpolated over
  int cut_ticks = 0;                         // ticks at the run's ends outside the reports, dropped
  int reports_out_of_order = 0;              // stamped at or before the report before them: skipped
  std::string problem;                       // why the reports cannot be used, or ""
  bool any() const { return reported[0] || reported[1] || reported[2]; }
};

// Each joint with reports inside the run gets, at every tick, their linear interpolation at the tick's time, each
// report placed at its stamp plus `lag_s` (where the torque it carries acts: 0 for a drive's estimate sampled as it
// is sent); the others keep the states' torque. Every reporting drive must cover the run to within a silence of
// max_lost_reports reports, or of max_gap_s if that is longer: the same tolerance for lost torques as for lost
// states. The ticks at its ends outside the reports (up to that silence) are cut, and counted.
ReportedTorqueUse useReportedTorque(Recording& ticks, const TorqueReports& reports, double lag_s = 0.0,
                                    double max_gap_s = 0.0, int max_lost_reports = kMaxLostReports);

}  // namespace arm
