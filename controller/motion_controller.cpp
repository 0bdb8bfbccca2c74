#include "motion_controller.hpp"

#include <algorithm>
#include <cmath>
#include <cstdio>

#include "arm_math/angles.hpp"

namespace arm {
namespace {

// Within this |q2| of the stretched arm both elbow branches start from the current configuration.
constexpr double kBranchTolerance_rad = 0.05;
// A sampled straight line whose joint angles jump more than this between samples passes through a
// singularity (the wrist over the base) and is refused.
constexpr double kMaxJointStepPerSample_rad = 0.5;
// A state time step beyond this many nominal periods is clamped: it means a pause, not motion.
constexpr double kMaxPeriodsPerTick = 10.0;

std::string format(const char* fmt, double a, double b = 0.0, double c = 0.0, double d = 0.0) {
  char text[256];
  std::snprintf(text, sizeof text, fmt, a, b, c, d);
  return text;
}

}  // namespace

const char* toString(ControllerMode mode) {
  switch (mode) {
    case ControllerMode::Idle: return "idle";
    case ControllerMode::Moving: return "moving";
    case ControllerMode::Holding: return "holding";
    case ControllerMode::Rejected: return "rejected";
    case ControllerMode::Fault: return "fault";
  }
  return "unknown";
}

const char* toString(MotionState state) {
  switch (state) {
    case MotionState::Running: return "running";
    case MotionState::Stopping: return "stopping";
    case MotionState::Pausing: return "pausing";
    case MotionState::Paused: return "paused";
  }
  return "unknown";
}

MotionController::MotionController(const MotionControllerConfig& config)
    : config_(config), law_(config) {}

JointVector MotionController::update(const JointVector& q, const JointVector& w, const JointVector& applied,
                                     bool followed, double t_s) {
  const double nominal_dt = config_.period_s;
  double dt = nominal_dt;
  const bool first = !has_state_;
  if (!first) dt = std::clamp(t_s - last_t_s_, 0.0, kMaxPeriodsPerTick * nominal_dt);
  has_state_ = true;
  last_t_s_ = t_s;
  q_ = q;
  w_ = w;
  if (first && mode_ == ControllerMode::Fault) {
    // Fresh states after a fault: an unfinished or held target is approached again from where the arm is now.
    mode_ = target_kind_ == TargetKind::None ? ControllerMode::Idle : ControllerMode::Moving;
  }
  if (first || !followed) return track(applied);

  if (target_kind_ != TargetKind::None && mode_ == ControllerMode::Moving) {
    const double path_speed = trajectory_.sample(trajectory_t_s_).velocity.norm();
    trajectory_t_s_ += scaling_.advance(dt, path_speed, limitsOf(path_space_));
    followPath();
    if (stopping_ && scaling_.atRest()) {
      finishStop();
    } else if (trajectory_t_s_ >= trajectory_.duration_s() && targetReached()) {
      mode_ = ControllerMode::Holding;
      stopping_ = false;
      scaling_.release();
    }
  }

  command_ = law_.update(reference_, q_, w_, dt);
  return command_.torque_Nm;
}

bool MotionController::pathPoint(double t_s, const JointVector& near, JointVector& q) const {
  const LineSample sample = trajectory_.sample(t_s);
  if (path_space_ == PathSpace::Joint) {
    q = sample.point;
    return true;
  }
  // The line was checked on acceptance; if rounding ever makes a point unsolvable, hold the last one.
  if (solveNear(Pose2d::fromVector(sample.point), target_elbow_, near, q)) return true;
  q = near;
  return false;
}

void MotionController::followPath() {
  progress_ = trajectory_.sample(trajectory_t_s_).progress;
  JointReference& ref = reference_;
  if (trajectory_t_s_ >= trajectory_.duration_s()) {
    ref = {target_q_, JointVector::Zero(), JointVector::Zero()};
    return;
  }
  const JointVector previous = ref.position_rad;
  const bool solved = pathPoint(trajectory_t_s_, previous, ref.position_rad);
  if (!law_.usesFeedForward()) return;
  // Central differences over one nominal tick of the path's time: second-order accurate, and the same for both
  // path spaces. Played at rate r(t), dq/dt = q' r and d2q/dt2 = q'' r^2 + q' dr/dt.
  // A point that did not solve would read as a jump: no feed-forward from it.
  const double h = config_.period_s;
  JointVector before;
  JointVector after;
  if (solved && pathPoint(trajectory_t_s_ - h, ref.position_rad, before) &&
      pathPoint(trajectory_t_s_ + h, ref.position_rad, after)) {
    const JointVector rate_1 = (after - before) / (2.0 * h);
    const double r = scaling_.rate();
    ref.velocity_rad_s = rate_1 * r;
    ref.acceleration_rad_s2 = (after - 2.0 * ref.position_rad + before) / (h * h) * (r * r) + rate_1 * scaling_.rateChange();
  } else {
    ref.velocity_rad_s.setZero();
    ref.acceleration_rad_s2.setZero();
  }
}

JointVector MotionController::track(const JointVector& applied) {
  // The hold point that keeps the velocity reference at the measured velocity: the position loop then
  // brings the arm to rest over its time constant (1/kp) instead of asking for w = 0 at once.
  const JointVector& kp = law_.positionGain();
  JointVector& q_ref = reference_.position_rad;
  for (int i = 0; i < kNumJoints; ++i) q_ref[i] = kp[i] > 0.0 ? q_[i] + w_[i] / kp[i] : q_[i];
  reference_.velocity_rad_s.setZero();
  reference_.acceleration_rad_s2.setZero();
  // A move not yet followed starts again from where the arm is when it is.
  if (mode_ == ControllerMode::Moving) {
    if (path_space_ == PathSpace::Pose) {
      startTrajectory(PathSpace::Pose, toolPose().asVector(), target_pose_.asVector());
    } else {
      startTrajectory(PathSpace::Joint, q_, target_q_);
    }
  }
  const JointVector& limit = config_.motion.joint_control.velocity.torque_max_Nm;
  command_ = ActuatorCommand::pureTorque(applied.cwiseMax(-limit).cwiseMin(limit));
  law_.initialize(command_.torque_Nm, reference_, q_, w_);
  return command_.torque_Nm;
}

std::string MotionController::stop() {
  if (target_kind_ == TargetKind::None) return std::string("stop: nothing is moving (mode ") + toString(mode_) + ")";
  if (mode_ != ControllerMode::Moving || !has_state_) {
    // Holding its target, or in a fault: nothing to brake, but the target must not be taken up again.
    const ControllerMode was = mode_;
    finishStop();
    if (was == ControllerMode::Fault) mode_ = ControllerMode::Fault;
    return "stopped: the target is dropped";
  }
  stopping_ = true;
  scaling_.brake();
  if (scaling_.atRest()) {
    finishStop();
    return "stopped: the arm was paused; the target is dropped";
  }
  return "stopping: braking along the path";
}

std::string MotionController::pause() {
  if (target_kind_ == TargetKind::None || mode_ == ControllerMode::Holding) {
    return std::string("pause: nothing is moving (mode ") + toString(mode_) + ")";
  }
  if (stopping_) return "pause: the arm is already stopping";
  if (scaling_.braking()) return scaling_.atRest() ? "pause: already paused" : "pause: already pausing";
  scaling_.brake();
  return "pausing: braking along the path; resume plays on from where it stops";
}

std::string MotionController::resume() {
  if (target_kind_ == TargetKind::None || !scaling_.braking() || stopping_) return "resume: nothing is paused";
  scaling_.release();
  return "resuming along the same path";
}

TargetDecision MotionController::setSpeedOverride(double fraction) {
  if (!scaling_.setOverride(fraction)) {
    return {false, format("speed override %.4g %% is outside 1 to 100 %%", fraction * 100.0)};
  }
  return {true, format("speed override %.4g %%", fraction * 100.0)};
}

MotionState MotionController::motionState() const {
  if (target_kind_ == TargetKind::None || !scaling_.braking()) return MotionState::Running;
  if (stopping_) return MotionState::Stopping;
  return scaling_.atRest() ? MotionState::Paused : MotionState::Pausing;
}

void MotionController::finishStop() {
  target_kind_ = TargetKind::None;
  mode_ = ControllerMode::Holding;
  stopping_ = false;
  scaling_.release();
  // Held where the braking ended, at rest.
  reference_.velocity_rad_s.setZero();
  reference_.acceleration_rad_s2.setZero();
}

void MotionController::enterFault() {
  mode_ = ControllerMode::Fault;
  has_state_ = false;
}

bool MotionController::solveNear(const Pose2d& pose, Elbow elbow, const JointVector& near, JointVector& q) const {
  const IkResult ik = inverseKinematics(config_.geometry, pose, near[0]);
  if (!ik.ok()) return false;
  const JointVector& solution = ik.solution(elbow).q;
  for (int i = 0; i < kNumJoints; ++i) q[i] = unwrapNear(solution[i], near[i]);
  return true;
}

std::string MotionController::describeLimitViolation(const JointVector& q, int joint) const {
  return format("joint %.0f at %.4f rad is outside its limits [%.4f, %.4f] rad", joint + 1, q[joint],
                config_.limits.min_rad[joint], config_.limits.max_rad[joint]);
}

bool MotionController::checkPoseLine(const Pose2d& goal, Elbow elbow, JointVector& q_goal, std::string& reason) const {
  const Eigen::Vector3d start = toolPose().asVector();
  const Eigen::Vector3d end = goal.asVector();
  const int samples = config_.motion.path_check_samples;
  JointVector previous = q_;
  for (int i = 1; i <= samples; ++i) {
    const double fraction = static_cast<double>(i) / samples;
    const Pose2d point = Pose2d::fromVector(start + (end - start) * fraction);
    JointVector q;
    if (!solveNear(point, elbow, previous, q)) {
      const IkResult ik = inverseKinematics(config_.geometry, point, previous[0]);
      reason = format("the straight line to the target leaves the workspace at %.0f%% of the way (x %.4f, y %.4f): ",
                      100.0 * fraction, point.x, point.y) + describe(config_.geometry, ik);
      return false;
    }
    if (const auto joint = config_.limits.firstViolation(q)) {
      reason = format("the straight line to the target crosses a joint limit at %.0f%% of the way: ", 100.0 * fraction) +
               describeLimitViolation(q, *joint);
      return false;
    }
    if (i > 1 && (q - previous).cwiseAbs().maxCoeff() > kMaxJointStepPerSample_rad) {
      reason = format("the straight line to the target passes through a singularity at %.0f%% of the way "
                      "(x %.4f, y %.4f): the joint angles would jump", 100.0 * fraction, point.x, point.y);
      return false;
    }
    previous = q;
  }
  q_goal = previous;
  return true;
}

TargetDecision MotionController::setPoseTarget(const Pose2d& pose_in, ElbowChoice choice, int64_t id) {
  if (!has_state_) return {false, "no ARM_STATE received yet: the controller does not know where the arm is"};
  const IkResult ik = inverseKinematics(config_.geometry, pose_in, q_[0]);
  if (!ik.ok()) return {false, describe(config_.geometry, ik)};
  // The same orientation, taken the short way round from where the tool points now.
  const Pose2d pose{pose_in.x, pose_in.y, unwrapNear(pose_in.alpha, toolPose().alpha)};

  if (choice == ElbowChoice::Default) choice = config_.motion.default_elbow;
  Elbow elbow = choice == ElbowChoice::Down ? Elbow::Down : Elbow::Up;
  // Each branch's end configuration, fitted into the joint limits as close to the arm as possible.
  std::optional<JointVector> fitted[2];
  for (const Elbow e : {Elbow::Up, Elbow::Down}) {
    fitted[e == Elbow::Up ? 0 : 1] = config_.limits.fitIntoLimits(ik.solution(e).q, q_);
  }
  if (choice == ElbowChoice::Nearest) {
    const double up = fitted[0] ? (*fitted[0] - q_).norm() : INFINITY;
    const double down = fitted[1] ? (*fitted[1] - q_).norm() : INFINITY;
    if (!fitted[0] && !fitted[1]) {
      return {false, "both IK solutions are outside the joint limits: elbow up needs " +
                         describeLimitViolation(ik.solution(Elbow::Up).q, *config_.limits.firstViolation(ik.solution(Elbow::Up).q))};
    }
    elbow = up <= down ? Elbow::Up : Elbow::Down;
  }
  const int index = elbow == Elbow::Up ? 0 : 1;
  if (!fitted[index]) {
    const JointVector& q = ik.solution(elbow).q;
    return {false, std::string("the elbow-") + toString(elbow) + " IK solution is outside the joint limits: " +
                       describeLimitViolation(q, config_.limits.firstViolation(q).value_or(0))};
  }

  const bool same_branch = std::abs(q_[1]) < kBranchTolerance_rad || elbowOf(q_) == elbow;
  std::string message;
  JointVector q_goal = *fitted[index];
  PathSpace space = PathSpace::Pose;
  if (same_branch) {
    std::string reason;
    if (!checkPoseLine(pose, elbow, q_goal, reason)) return {false, reason};
    message = std::string("straight line in (x, y, alpha), elbow ") + toString(elbow);
  } else {
    // A line in the task space cannot change the elbow without passing the stretched singularity.
    space = PathSpace::Joint;
    message = std::string("elbow change to ") + toString(elbow) + ": moving in joint space";
  }

  target_kind_ = TargetKind::Pose;
  target_id_ = id;
  stopping_ = false;
  scaling_.release();
  target_pose_ = pose;
  target_elbow_ = elbow;
  target_q_ = q_goal;
  if (space == PathSpace::Pose) {
    startTrajectory(space, toolPose().asVector(), pose.asVector());
  } else {
    startTrajectory(space, q_, q_goal);
  }
  return {true, message};
}

TargetDecision MotionController::setJointTarget(const JointVector& q_target, int64_t id) {
  if (!has_state_) return {false, "no ARM_STATE received yet: the controller does not know where the arm is"};
  if (!q_target.allFinite()) return {false, "joint target is not finite (NaN or Inf)"};
  if (const auto joint = config_.limits.firstViolation(q_target)) {
    return {false, "joint target outside the limits: " + describeLimitViolation(q_target, *joint)};
  }
  target_kind_ = TargetKind::Joint;
  target_id_ = id;
  stopping_ = false;
  scaling_.release();
  target_q_ = q_target;
  target_pose_ = forwardKinematics(config_.geometry, q_target);
  target_elbow_ = elbowOf(q_target);
  startTrajectory(PathSpace::Joint, q_, q_target);
  return {true, "straight line in joint space"};
}

const ProfileLimits& MotionController::limitsOf(PathSpace space) const {
  return space == PathSpace::Pose ? config_.motion.pose_trajectory : config_.motion.joint_trajectory;
}

void MotionController::startTrajectory(PathSpace space, const Eigen::Vector3d& start, const Eigen::Vector3d& goal) {
  path_space_ = space;
  trajectory_ = LineTrajectory(start, goal, limitsOf(space));
  scaling_.restart();
  trajectory_t_s_ = 0.0;
  progress_ = 0.0;
  mode_ = ControllerMode::Moving;
}

bool MotionController::targetReached() const {
  const ReachedTolerance& tol = config_.motion.reached;
  if (w_.cwiseAbs().maxCoeff() > tol.velocity_rad_s) return false;
  if (target_kind_ == TargetKind::Joint) return (target_q_ - q_).cwiseAbs().maxCoeff() <= tol.angle_rad;
  const Pose2d tool = toolPose();
  return std::hypot(target_pose_.x - tool.x, target_pose_.y - tool.y) <= tol.position_m &&
         std::abs(wrapToPi(target_pose_.alpha - tool.alpha)) <= tol.angle_rad;
}

}  // namespace arm
