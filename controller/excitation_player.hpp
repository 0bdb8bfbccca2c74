#pragma once
// An excitation trajectory (a Fourier series per joint, for identification) as the motion controller plays it:
// its check against the controller's limits and the arm, before anything moves, and the reference at the
// trajectory's own time tau played at the scaling's rate. Nothing here allocates but a refusal's reason.
#include <string>

#include "arm_math/computed_torque_control.hpp"
#include "arm_math/dynamics_config.hpp"
#include "arm_math/fourier_trajectory.hpp"
#include "arm_math/motion_settings.hpp"
#include "arm_math/time_scaling.hpp"

namespace arm {

// How close the arm must be to the excitation's start, and how still, for it to be taken.
inline constexpr double kExcitationStartTolerance_rad = 0.01;
// Not stiller than a hold on a quantised encoder is: at 4096 counts a turn it jitters by a count, 0.1 to 0.2 rad/s
// for a tick or two. The reference starts at rest, so the first ticks brake whatever is left.
inline constexpr double kExcitationStartSpeed_rad_s = 0.25;
// An excitation starts at rest: its speed and acceleration at t = 0 at most these.
inline constexpr double kExcitationRestSpeed_rad_s = 1e-6;
inline constexpr double kExcitationRestAcceleration_rad_s2 = 1e-6;
// Points per period at which the controller checks the limits, on the loop's thread when the excitation arrives:
// its top harmonic gets 64 a cycle (a sine's peak read 0.1 % low), and the check costs about a fifth of a 1 kHz tick.
// armctl's planner checks every trajectory at 5000 a period, well inside these limits, before it sends it.
inline constexpr int kControllerExcitationSamples = 512;

// The trajectory against the limits, per joint: the joint angles, the velocity limits (the controller's w_max and
// the arm's), and the torque the controller's model needs along it (T_max); and at rest at its start. False with
// the reason in words.
bool checkExcitation(const FourierTrajectory& trajectory, const MotionControllerConfig& config, std::string& reason);
// The arm (at q, moving at w) is at the trajectory's start. False with what to do.
// The largest |M(q) q'' + bias + friction| per joint over one period, on the model of `dynamics`.
JointVector peakModelTorque(const FourierTrajectory& trajectory, const DynamicsConfig& dynamics, int samples);
bool atExcitationStart(const FourierTrajectory& trajectory, const JointVector& q, const JointVector& w,
                       std::string& reason);

class ExcitationPlayer {
 public:
  void load(const FourierTrajectory& trajectory) { trajectory_ = trajectory; }
  const FourierTrajectory& trajectory() const { return trajectory_; }
  double duration_s() const { return trajectory_.duration_s(); }
  double progress(double tau_s) const;  // 0..1

  // One tick of dt from tau: how far tau advances at the scaling's rate. The speed along it, for the scaling, is
  // the fastest joint's (so braking at the joint trajectory's deceleration slows every joint at most that much).
  double advance(TimeScaling& scaling, double dt_s, double tau_s, const ProfileLimits& limits) const;
  // The reference at tau, played at the scaling's rate r: q(tau), dq/dt = q' r, d2q/dt2 = q'' r^2 + q' dr/dt
  // (the rates only with feed-forward). Past the end: q_start, at rest.
  void reference(double tau_s, const TimeScaling& scaling, bool feed_forward, JointReference& ref) const;

 private:
  FourierTrajectory trajectory_;
};

}  // namespace arm
