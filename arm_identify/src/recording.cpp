#include "arm_identify/recording.hpp"

#include <cmath>
#include <cstdio>

namespace arm {

namespace {
bool finite(const JointVector& v) { return v.allFinite(); }
std::string seconds(double t) {
  char text[32];
  std::snprintf(text, sizeof text, "%.3f s", t);
  return text;
}
}  // namespace

std::string recordingProblem(const Recording& recording, double period_s, int min_ticks, double max_gap_periods) {
  const auto count = static_cast<int>(recording.size());
  if (count < min_ticks) {
    return "only " + std::to_string(count) + " ticks recorded: identification needs at least " +
           std::to_string(min_ticks);
  }
  for (int k = 0; k < count; ++k) {
    const RecordedTick& tick = recording[static_cast<size_t>(k)];
    if (!std::isfinite(tick.t_s) || !finite(tick.position_rad) || !finite(tick.velocity_rad_s) ||
        !finite(tick.torque_Nm)) {
      return "tick " + std::to_string(k) + " (t = " + seconds(tick.t_s) + ") holds a value that is not finite";
    }
    if (k == 0) continue;
    const double step = tick.t_s - recording[static_cast<size_t>(k - 1)].t_s;
    if (!(step > 0.0)) return "the time does not increase at tick " + std::to_string(k) + " (t = " + seconds(tick.t_s) + ")";
    if (step > max_gap_periods * period_s) {
      return "a gap of " + seconds(step) + " (" + std::to_string(static_cast<long>(std::lround(step / period_s))) +
             " periods) before t = " + seconds(tick.t_s) + ": states were lost; record the run again";
    }
  }
  return "";
}

}  // namespace arm
