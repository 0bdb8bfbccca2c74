#include "arm_identify/reported_torque.hpp"

#include <algorithm>
#include <cstdio>

namespace arm {
namespace {

// The reports in time order, each later than the one before it.
std::vector<TorqueReport> increasing(const std::vector<TorqueReport>& reports, int& skipped) {
  std::vector<TorqueReport> kept;
  kept.reserve(reports.size());
  for (const TorqueReport& r : reports) {
    if (!kept.empty() && !(r.t_s > kept.back().t_s)) {
      ++skipped;
      continue;
    }
    kept.push_back(r);
  }
  return kept;
}

double medianInterval(const std::vector<TorqueReport>& reports) {
  std::vector<double> steps;
  steps.reserve(reports.size());
  for (size_t i = 1; i < reports.size(); ++i) steps.push_back(reports[i].t_s - reports[i - 1].t_s);
  const auto middle = steps.begin() + static_cast<std::ptrdiff_t>(steps.size() / 2);
  std::nth_element(steps.begin(), middle, steps.end());
  return *middle;
}

std::string gapProblem(int joint, double gap_s, double at_s, double interval_s) {
  char text[200];
  std::snprintf(text, sizeof text,
                "joint %d's drive reported no torque for %.3f s before t = %.3f s (it reports every %.1f ms): reports "
                "were lost; record the run again",
                joint + 1, gap_s, at_s, interval_s * 1e3);
  return text;
}

}  // namespace

ReportedTorqueUse useReportedTorque(Recording& ticks, const TorqueReports& reports, double max_gap_intervals) {
  ReportedTorqueUse use;
  std::array<std::vector<TorqueReport>, kNumJoints> sorted;
  double first_s = -1e300, last_s = 1e300;
  for (int j = 0; j < kNumJoints; ++j) {
    if (reports[static_cast<size_t>(j)].empty()) continue;
    std::vector<TorqueReport>& r = sorted[static_cast<size_t>(j)] = increasing(reports[static_cast<size_t>(j)],
                                                                                use.reports_out_of_order);
    if (r.size() < 2) {
      use.problem = "joint " + std::to_string(j + 1) + "'s drive reported its torque only once: too few to record";
      return use;
    }
    use.reported[static_cast<size_t>(j)] = true;
    use.rate_hz[static_cast<size_t>(j)] = 1.0 / medianInterval(r);
    first_s = std::max(first_s, r.front().t_s);
    last_s = std::min(last_s, r.back().t_s);
  }
  if (!use.any()) return use;
  const size_t before = ticks.size();
  std::erase_if(ticks, [&](const RecordedTick& t) { return t.t_s < first_s || t.t_s > last_s; });
  use.cut_ticks = static_cast<int>(before - ticks.size());
  for (int j = 0; j < kNumJoints; ++j) {
    if (!use.reported[static_cast<size_t>(j)]) continue;
    const std::vector<TorqueReport>& r = sorted[static_cast<size_t>(j)];
    const double interval_s = 1.0 / use.rate_hz[static_cast<size_t>(j)];
    size_t next = 1;  // the first report later than the tick, or at it
    for (RecordedTick& tick : ticks) {
      while (next + 1 < r.size() && r[next].t_s < tick.t_s) ++next;
      const TorqueReport& a = r[next - 1];
      const TorqueReport& b = r[next];
      if (b.t_s - a.t_s > max_gap_intervals * interval_s) {
        use.problem = gapProblem(j, b.t_s - a.t_s, b.t_s, interval_s);
        return use;
      }
      const double w = (tick.t_s - a.t_s) / (b.t_s - a.t_s);
      tick.torque_Nm[j] = a.torque_Nm + w * (b.torque_Nm - a.torque_Nm);
    }
  }
  return use;
}

}  // namespace arm
