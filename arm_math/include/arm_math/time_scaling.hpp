#pragma once
// How fast a timed path is played: the operator's speed override, and braking to rest for a stop or a pause.
// A path is a function of its own time tau; the reference is p(tau(t)) with d tau/dt = rate, 0 <= rate <= 1.
// At a rate r the path's velocities scale by r and its accelerations by r^2, so a whole move at r takes 1/r as
// long and follows the same points. The rate changes only in ramps, so the reference's velocity never jumps, and
// a ramp together with the path's own acceleration keeps within the limits' acceleration and deceleration: while
// the path itself slows down at the full deceleration (the end of a move at full rate), a lower override waits.

#include "arm_math/trapezoidal_profile.hpp"

namespace arm {

class TimeScaling {
 public:
  static constexpr double kMinOverride = 0.01;  // 1 %
  static constexpr double kMaxOverride = 1.0;   // 100 %

  explicit TimeScaling(double speed_override = 1.0);

  // A fraction in [kMinOverride, kMaxOverride]; false (and no change) for anything else. The rate ramps to it:
  // up at the limits' acceleration, down at their deceleration, as a share of the path's top speed.
  bool setOverride(double fraction);
  double speedOverride() const { return override_; }
  static bool validOverride(double fraction) { return fraction >= kMinOverride && fraction <= kMaxOverride; }

  // A path (re)started from rest may start at the override's rate at once; while braking it starts at rest.
  void restart();
  // Bring the path speed to rest at the limits' deceleration (stop, pause), or ramp back to the override.
  void brake() { braking_ = true; }
  void release() { braking_ = false; }
  bool braking() const { return braking_; }
  bool atRest() const { return braking_ && rate_ == 0.0; }

  // One tick of dt seconds. `path_speed` is |dp/dtau| at the present tau (the path's speed at rate 1) and
  // `path_acceleration` its rate of change along the path (d|p'|/dtau, negative while the path slows down), in the
  // units of `limits`. Returns how far tau advances in this tick.
  double advance(double dt_s, double path_speed, double path_acceleration, const ProfileLimits& limits);

  double rate() const { return rate_; }
  double rateChange() const { return rate_change_; }  // d rate/dt over the last tick, per second

 private:
  double override_;
  double rate_;
  double rate_change_ = 0.0;
  double speed_ = 0.0;  // path_speed * rate after the last tick: where braking starts from
  bool braking_ = false;
};

}  // namespace arm
