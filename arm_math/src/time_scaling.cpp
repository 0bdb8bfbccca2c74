#include "arm_math/time_scaling.hpp"

#include <algorithm>

namespace arm {

TimeScaling::TimeScaling(double speed_override)
    : override_(validOverride(speed_override) ? speed_override : kMaxOverride), rate_(override_) {}

bool TimeScaling::setOverride(double fraction) {
  if (!validOverride(fraction)) return false;
  override_ = fraction;
  return true;
}

void TimeScaling::restart() {
  rate_ = braking_ ? 0.0 : override_;
  rate_change_ = 0.0;
  speed_ = 0.0;
}

double TimeScaling::advance(double dt_s, double path_speed, const ProfileLimits& limits) {
  const double before = rate_;
  if (dt_s <= 0.0) return 0.0;
  if (braking_) {
    // The speed along the path falls at the deceleration, whatever the path itself does meanwhile; the rate never
    // rises while braking.
    const double wanted = std::max(0.0, speed_ - limits.deceleration * dt_s);
    rate_ = path_speed > 0.0 ? std::min(rate_, wanted / path_speed) : 0.0;
  } else {
    // A ramp of d rate/dt = a / v_max adds at most the limit's acceleration along a path no faster than v_max.
    const double up = limits.acceleration / limits.max_velocity * dt_s;
    const double down = limits.deceleration / limits.max_velocity * dt_s;
    rate_ = std::clamp(override_, rate_ - down, rate_ + up);
  }
  rate_change_ = (rate_ - before) / dt_s;
  speed_ = path_speed * rate_;
  return 0.5 * (before + rate_) * dt_s;  // the mean rate over the tick
}

}  // namespace arm
