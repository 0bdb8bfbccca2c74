#include "arm_identify/reported_torque.hpp"

#include <algorithm>
#include <cmath>
#include <cstdio>

namespace arm {
namespace {

// The reports in time order, each later than the one before it, placed where their torque acts.
std::vector<TorqueReport> increasing(const std::vector<TorqueReport>& reports, double lag_s, int& skipped) {
  std::vector<TorqueReport> kept;
  kept.reserve(reports.size());
  for (const TorqueReport& r : reports) {
    if (!kept.empty() && !(r.t_s + lag_s > kept.back().t_s)) {
      ++skipped;
      continue;
    }
    kept.push_back({r.t_s + lag_s, r.torque_Nm});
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

std::string silence(int joint, double silent_s, const char* where, double interval_s) {
  char text[240];
  std::snprintf(text, sizeof text,
                "joint %d's drive reported no torque for %.3f s %s (it reports every %.1f ms): reports were lost; "
                "record the run again",
                joint + 1, silent_s, where, interval_s * 1e3);
  return text;
}

}  // namespace

ReportedTorqueUse useReportedTorque(Recording& ticks, const TorqueReports& reports, double lag_s, double max_gap_s,
                                    int max_lost_reports) {
  ReportedTorqueUse use;
  if (ticks.empty()) return use;
  const double start_s = ticks.front().t_s, end_s = ticks.back().t_s;
  std::array<std::vector<TorqueReport>, kNumJoints> placed;
  std::array<double, kNumJoints> limit_s{};
  double first_s = -1e300, last_s = 1e300;
  for (int j = 0; j < kNumJoints; ++j) {
    const auto i = static_cast<size_t>(j);
    std::vector<TorqueReport>& r = placed[i] = increasing(reports[i], lag_s, use.reports_out_of_order);
    const bool inside = std::any_of(r.begin(), r.end(), [&](const TorqueReport& x) {
      return x.t_s >= start_s && x.t_s <= end_s;
    });
    if (!inside) continue;  // this drive reports nothing during the run: the states' torque
    if (r.size() < 2) {
      use.problem = "joint " + std::to_string(j + 1) + "'s drive reported its torque only once: too few to record";
      return use;
    }
    use.reported[i] = true;
    const double interval_s = medianInterval(r);
    use.rate_hz[i] = 1.0 / interval_s;
    // max_lost_reports missing in a row span max_lost_reports + 1 intervals; half of one more for the stamps' jitter.
    limit_s[i] = std::max((max_lost_reports + 1.5) * interval_s, max_gap_s);
    if (r.front().t_s > start_s + limit_s[i]) {
      use.problem = silence(j, r.front().t_s - start_s, "at the run's start", interval_s);
      return use;
    }
    if (r.back().t_s < end_s - limit_s[i]) {
      use.problem = silence(j, end_s - r.back().t_s, "at the run's end", interval_s);
      return use;
    }
    first_s = std::max(first_s, r.front().t_s);
    last_s = std::min(last_s, r.back().t_s);
  }
  if (!use.any()) return use;
  const size_t before = ticks.size();
  std::erase_if(ticks, [&](const RecordedTick& t) { return t.t_s < first_s || t.t_s > last_s; });
  use.cut_ticks = static_cast<int>(before - ticks.size());
  for (int j = 0; j < kNumJoints; ++j) {
    const auto i = static_cast<size_t>(j);
    if (!use.reported[i]) continue;
    const std::vector<TorqueReport>& r = placed[i];
    size_t next = 1;  // the first report later than the tick, or at it
    for (RecordedTick& tick : ticks) {
      while (next + 1 < r.size() && r[next].t_s < tick.t_s) ++next;
      const TorqueReport& a = r[next - 1];
      const TorqueReport& b = r[next];
      if (b.t_s - a.t_s > limit_s[i]) {
        char where[64];
        std::snprintf(where, sizeof where, "before t = %.3f s", b.t_s);
        use.problem = silence(j, b.t_s - a.t_s, where, 1.0 / use.rate_hz[i]);
        return use;
      }
      use.longest_silence_s[i] = std::max(use.longest_silence_s[i], b.t_s - a.t_s);
      const double w = (tick.t_s - a.t_s) / (b.t_s - a.t_s);
      tick.torque_Nm[j] = a.torque_Nm + w * (b.torque_Nm - a.torque_Nm);
    }
  }
  return use;
}

}  // namespace arm
