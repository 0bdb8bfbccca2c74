#include "arm_math/time_scaling.hpp"

#include <algorithm>
#include <cmath>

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

double TimeScaling::advance(double dt_s, double path_speed, double path_acceleration, const ProfileLimits& limits) {
  const double before = rate_;
  if (dt_s <= 0.0) return 0.0;
  if (braking_) {
    // The speed along the path falls at the deceleration, whatever the path itself does meanwhile; the rate never
    // rises while braking.
    const double wanted = std::max(0.0, speed_ - limits.deceleration * dt_s);
    rate_ = path_speed > 0.0 ? std::min(rate_, wanted / path_speed) : 0.0;
  } else {
    // The speed along the path is v r, so its rate of change is a r^2 + v dr/dt: a ramp takes what the path's own
    // acceleration a leaves of the limit, and at most a / v_max per second.
    const double own = path_acceleration * rate_ * rate_;
    const double up_room = std::max(0.0, limits.acceleration - std::max(own, 0.0));
    const double down_room = std::max(0.0, limits.deceleration - std::max(-own, 0.0));
    const double per_speed = path_speed > 0.0 ? 1.0 / path_speed : INFINITY;
    const double up = std::min(limits.acceleration / limits.max_velocity, up_room * per_speed) * dt_s;
    const double down = std::min(limits.deceleration / limits.max_velocity, down_room * per_speed) * dt_s;
    rate_ = std::clamp(override_, rate_ - down, rate_ + up);
  }
  rate_change_ = (rate_ - before) / dt_s;
  speed_ = path_speed * rate_;
  return 0.5 * (before + rate_) * dt_s;  // the mean rate over the tick
}

}  // namespace arm
