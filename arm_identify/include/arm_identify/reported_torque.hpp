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
  double t_s = 0.0;  // on the states' clock
  double torque_Nm = 0.0;
};
using TorqueReports = std::array<std::vector<TorqueReport>, kNumJoints>;  // per joint, in the order they came

// A report or four lost is interpolated over; a longer silence of a joint's drive refuses the run.
inline constexpr double kMaxReportGapIntervals = 5.0;

struct ReportedTorqueUse {
  std::array<bool, kNumJoints> reported{};   // joints whose torque is their drive's reports
  std::array<double, kNumJoints> rate_hz{};  // their median report rate
  int cut_ticks = 0;                         // ticks outside the reports' time span, dropped
  int reports_out_of_order = 0;              // stamped at or before the report before them: skipped
  std::string problem;                       // why the reports cannot be used, or ""
  bool any() const { return reported[0] || reported[1] || reported[2]; }
};

// Each joint that has reports gets, at every tick, their linear interpolation at the tick's time; the others keep
// the states' torque. The ticks before the first or after the last report of any reporting joint are cut.
ReportedTorqueUse useReportedTorque(Recording& ticks, const TorqueReports& reports,
                                    double max_gap_intervals = kMaxReportGapIntervals);

}  // namespace arm
