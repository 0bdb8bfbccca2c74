#pragma once
// A trapezoidal velocity profile over a distance: accelerate, cruise, decelerate.
// A move too short to reach cruise becomes a triangle with a lower peak velocity.
// A profile may start and end moving (one piece of a path that flows through its corners). It ends on the
// distance, never past it: from a speed that cannot slow to the end velocity within the distance at the
// deceleration, it brakes harder, just enough; an end velocity it cannot reach it lowers.

namespace arm {

struct ProfileLimits {
  double max_velocity = 1.0;  // units per second (m/s in pose space, rad/s in joint space)
  double acceleration = 0.5;  // units per second^2
  double deceleration = 0.5;
};

struct ProfileSample {
  double position = 0.0;  // distance covered, 0..distance
  double velocity = 0.0;
  double acceleration = 0.0;
};

class TrapezoidalProfile {
 public:
  TrapezoidalProfile() = default;
  // Limits must be positive; a distance <= 0 gives an empty profile of zero duration.
  TrapezoidalProfile(double distance, const ProfileLimits& limits);
  // From start_velocity (>= 0) along the distance: first to the cruise velocity (up at the acceleration, or down
  // at the deceleration from above it), then as above, down to end_velocity (>= 0) at the end.
  TrapezoidalProfile(double distance, const ProfileLimits& limits, double start_velocity, double end_velocity = 0.0);
  // The distance that brings `velocity` to rest at the deceleration.
  static double brakingDistance(double velocity, const ProfileLimits& limits) {
    return velocity * velocity / (2.0 * limits.deceleration);
  }

  ProfileSample sample(double t_s) const;
  double duration_s() const { return t_acc_ + t_cruise_ + t_dec_; }
  double distance() const { return distance_; }
  double peakVelocity() const { return v_peak_; }
  double startVelocity() const { return v0_; }
  double endVelocity() const { return v1_; }
  double deceleration() const { return dec_; }  // above the limit's only when braking had to be harder
  bool reachesCruise() const { return t_cruise_ > 0.0; }

 private:
  double distance_ = 0.0;
  double acc_ = 1.0;
  double dec_ = 1.0;
  double v0_ = 0.0;  // at t = 0
  double v1_ = 0.0;  // at the end
  double a1_ = 1.0;  // in the first phase: +acc up to the peak, or -dec down to it
  double v_peak_ = 0.0;
  double t_acc_ = 0.0;
  double t_cruise_ = 0.0;
  double t_dec_ = 0.0;
};

}  // namespace arm
