// The MotionController's excitation: taking it in and playing it (motion_controller.hpp says what it does).
#include <cstdio>

#include "motion_controller.hpp"

namespace arm {

TargetDecision MotionController::setExcitation(const FourierTrajectory& trajectory, int64_t id) {
  if (!hasState()) return {false, "no ARM_STATE received yet: the controller does not know where the arm is"};
  TargetDecision decision;
  if (!checkExcitation(trajectory, config_, decision.message) ||
      !atExcitationStart(trajectory, q_, w_, decision.message)) {
    return decision;
  }
  excitation_.load(trajectory);
  excitation_end_ = {};
  excitation_end_.pose = false;
  excitation_end_.q_end = trajectory.q_start;
  excitation_end_.pose_target = forwardKinematics(config_.geometry, trajectory.q_start);
  excitation_end_.elbow = elbowOf(trajectory.q_start);
  excitation_end_.space = PathSpace::Joint;
  startTarget(TargetKind::Excitation, id);
  char text[160];
  std::snprintf(text, sizeof text, "excitation of %d harmonics at %.4g Hz, %d periods, %.1f s at full speed",
                trajectory.harmonics, trajectory.base_frequency_hz, trajectory.periods, trajectory.duration_s());
  return {true, text};
}

void MotionController::playExcitation(double dt_s) {
  trajectory_t_s_ += excitation_.advance(scaling_, dt_s, trajectory_t_s_, config_.motion.joint_trajectory);
  excitation_.reference(trajectory_t_s_, scaling_, law_.usesFeedForward(), reference_);
  progress_ = excitation_.progress(trajectory_t_s_);
  if (motion_ == Motion::Stopping && scaling_.atRest()) {
    finishStop();
  } else if (trajectory_t_s_ >= excitation_.duration_s() && excitationReached()) {
    motion_ = Motion::Reached;
    scaling_.release();
  }
}

bool MotionController::excitationReached() const {
  const ReachedTolerance& tol = config_.motion.reached;
  return w_.cwiseAbs().maxCoeff() <= tol.velocity_rad_s &&
         (excitation_.trajectory().q_start - q_).cwiseAbs().maxCoeff() <= tol.angle_rad;
}

}  // namespace arm
