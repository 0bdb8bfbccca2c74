#include "arm_math/trapezoidal_profile.hpp"

#include <algorithm>
#include <cmath>

namespace arm {

TrapezoidalProfile::TrapezoidalProfile(double distance, const ProfileLimits& limits)
    : distance_(std::max(distance, 0.0)), acc_(limits.acceleration), dec_(limits.deceleration), a1_(acc_) {
  if (distance_ <= 0.0) return;
  const double v_max = limits.max_velocity;
  // Distance needed to reach v_max and stop again.
  const double ramps = v_max * v_max / (2.0 * acc_) + v_max * v_max / (2.0 * dec_);
  if (ramps <= distance_) {
    v_peak_ = v_max;
    t_cruise_ = (distance_ - ramps) / v_max;
  } else {
    v_peak_ = std::sqrt(2.0 * distance_ * acc_ * dec_ / (acc_ + dec_));
  }
  t_acc_ = v_peak_ / acc_;
  t_dec_ = v_peak_ / dec_;
}

TrapezoidalProfile::TrapezoidalProfile(double distance, const ProfileLimits& limits, double start_velocity,
                                       double end_velocity)
    : TrapezoidalProfile(distance, limits) {
  const double v0 = std::max(start_velocity, 0.0);
  const double v_max = limits.max_velocity;
  // An end velocity beyond the cruise velocity, or beyond what the acceleration reaches over the distance, is lowered.
  const double v1 = std::min({std::max(end_velocity, 0.0), v_max, std::sqrt(v0 * v0 + 2.0 * acc_ * distance_)});
  if ((v0 <= 0.0 && v1 <= 0.0) || distance_ <= 0.0) return;
  v0_ = v0;
  v1_ = v1;
  t_cruise_ = 0.0;
  if (v0 > v1 && (v0 * v0 - v1 * v1) / (2.0 * dec_) >= distance_) {
    // Braking only, over exactly the distance.
    dec_ = (v0 * v0 - v1 * v1) / (2.0 * distance_);
    a1_ = 0.0;
    v_peak_ = v0;
    t_acc_ = 0.0;
    t_dec_ = (v0 - v1) / dec_;
    return;
  }
  if (v0 >= v_max) {
    // Down to the cruise velocity first; braking from v0 fits the distance, so the cruise is not negative.
    a1_ = -dec_;
    v_peak_ = v_max;
    t_acc_ = (v0 - v_peak_) / dec_;
    const double ramps = (v0 * v0 - v_peak_ * v_peak_) / (2.0 * dec_) + (v_peak_ * v_peak_ - v1 * v1) / (2.0 * dec_);
    t_cruise_ = std::max(distance_ - ramps, 0.0) / v_peak_;
    t_dec_ = (v_peak_ - v1) / dec_;
    return;
  }
  a1_ = acc_;
  const double ramps = (v_max * v_max - v0 * v0) / (2.0 * acc_) + (v_max * v_max - v1 * v1) / (2.0 * dec_);
  if (ramps <= distance_) {
    v_peak_ = v_max;
    t_cruise_ = (distance_ - ramps) / v_max;
  } else {
    // (vp^2 - v0^2) / 2a + (vp^2 - v1^2) / 2d = distance
    v_peak_ = std::sqrt((2.0 * acc_ * dec_ * distance_ + dec_ * v0 * v0 + acc_ * v1 * v1) / (acc_ + dec_));
    v_peak_ = std::max({v_peak_, v0, v1});
  }
  t_acc_ = (v_peak_ - v0) / acc_;
  t_dec_ = (v_peak_ - v1) / dec_;
}

ProfileSample TrapezoidalProfile::sample(double t_s) const {
  if (distance_ <= 0.0) return {0.0, 0.0, 0.0};
  if (t_s <= 0.0) return {0.0, v0_, t_acc_ > 0.0 ? a1_ : (t_cruise_ > 0.0 ? 0.0 : -dec_)};
  if (t_s < t_acc_) return {v0_ * t_s + 0.5 * a1_ * t_s * t_s, v0_ + a1_ * t_s, a1_};
  const double d_acc = v0_ * t_acc_ + 0.5 * a1_ * t_acc_ * t_acc_;
  if (t_s < t_acc_ + t_cruise_) return {d_acc + v_peak_ * (t_s - t_acc_), v_peak_, 0.0};
  const double t_left = duration_s() - t_s;
  if (t_left <= 0.0) return {distance_, v1_, 0.0};
  // Measured back from the end, so the profile lands exactly on the distance.
  return {distance_ - v1_ * t_left - 0.5 * dec_ * t_left * t_left, v1_ + dec_ * t_left, -dec_};
}

}  // namespace arm
