#include "motion_controller.hpp"

#include <algorithm>
#include <cmath>
#include <cstdio>

#include "arm_math/angles.hpp"

namespace arm {
namespace {

// A state time step beyond this many nominal periods is clamped: it means a pause, not motion.
constexpr double kMaxPeriodsPerTick = 10.0;

std::string percent(const char* fmt, double fraction) {
  char text[128];
  std::snprintf(text, sizeof text, fmt, fraction * 100.0);
  return text;
}

}  // namespace

const char* toString(ControllerMode mode) {
  switch (mode) {
    case ControllerMode::Idle: return "idle";
    case ControllerMode::Moving: return "moving";
    case ControllerMode::Holding: return "holding";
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
    : config_(config), law_(config) {
  drop_reason_.reserve(256);  // a dropped excitation's reason is set on the tick after a fault: no allocation there
}

JointVector MotionController::update(const JointVector& q, const JointVector& w, const JointVector& applied,
                                     bool followed, double t_s) {
  const double nominal_dt = config_.period_s;
  double dt = nominal_dt;
  const bool first = feed_ != Feed::Live;
  if (!first) dt = std::clamp(t_s - last_t_s_, 0.0, kMaxPeriodsPerTick * nominal_dt);
  if (feed_ == Feed::Stale) {
    // Fresh states after a fault: an unfinished or held target is approached again from where the arm is now.
    if (target_kind_ != TargetKind::None && motion_ == Motion::Reached) motion_ = Motion::Running;
    if (motion_ == Motion::Dropped) motion_ = Motion::Idle;
    if (moving()) replan_ = true;
  }
  feed_ = Feed::Live;
  last_t_s_ = t_s;
  q_ = q;
  w_ = w;
  // A move to start again from here waits for prepare(): it is not played from where it was planned.
  if (first || !followed || replan_) return track(applied);

  if (target_kind_ == TargetKind::Excitation && moving()) {
    playExcitation(dt);
  } else if (target_kind_ != TargetKind::None && moving()) {
    const PathSample now = path().sample(trajectory_t_s_);
    trajectory_t_s_ += scaling_.advance(dt, now.velocity.norm(), now.acceleration, path().run(now.piece).limits);
    followPath();
    if (motion_ == Motion::Stopping && scaling_.atRest()) {
      finishStop();
    } else if (trajectory_t_s_ >= path().duration_s() && targetReached()) {
      motion_ = Motion::Reached;
      scaling_.release();
    }
  }

  command_ = law_.update(reference_, q_, w_, dt);
  return command_.torque_Nm;
}

void MotionController::prepare(const JointVector& q, bool followed) {
  // update() with this state plays the path (it is not the first state, and the arm follows): start it from q.
  if (!replan_ || feed_ != Feed::Live || !followed) return;
  replan_ = false;
  q_ = q;
  if (target_kind_ == TargetKind::Excitation) {
    drop_reason_ = "the excitation was interrupted (a fault, or the arm not followed): it is not played again from "
                   "the middle; move to its start and send it again";
    ++targets_dropped_;
    dropTarget();
    return;
  }
  if (!replanFrom(moveIndex())) {
    ++targets_dropped_;
    dropTarget();
  }
}

ControllerMode MotionController::mode() const {
  if (feed_ == Feed::Stale) return ControllerMode::Fault;
  switch (motion_) {
    case Motion::Idle: return ControllerMode::Idle;
    case Motion::Running:
    case Motion::Stopping:
    case Motion::Pausing: return ControllerMode::Moving;
    case Motion::Reached:
    case Motion::Stopped:
    case Motion::Dropped: return ControllerMode::Holding;
  }
  return ControllerMode::Idle;
}

bool MotionController::pathPoint(double t_s, const JointVector& near, JointVector& q) const {
  const PathSample sample = path().sample(t_s);
  const int tag = path().run(sample.piece).tag;
  if (tag == kTagJoint) {
    q = sample.point;
    return true;
  }
  // The path was checked on acceptance; if rounding ever makes a point unsolvable, hold the last one.
  if (solveNear(config_.geometry, Pose2d::fromVector(sample.point), elbowOfTag(tag), near, q)) return true;
  q = near;
  return false;
}

void MotionController::followPath() {
  const PathSample sample = path().sample(trajectory_t_s_);
  progress_ = sample.progress;
  piece_ = sample.piece;
  move_ = path().run(piece_).move;
  JointReference& ref = reference_;
  if (trajectory_t_s_ >= path().duration_s()) {
    ref = {last().q_end, JointVector::Zero(), JointVector::Zero()};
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
  // A move not yet followed starts again from where the arm is when it is (planned once, when it is).
  if (moving()) {
    replan_ = true;
    trajectory_t_s_ = 0.0;
    scaling_.restart();
  }
  const JointVector& limit = config_.motion.joint_control.velocity.torque_max_Nm;
  command_ = ActuatorCommand::pureTorque(applied.cwiseMax(-limit).cwiseMin(limit));
  law_.initialize(command_.torque_Nm, reference_, q_, w_);
  return command_.torque_Nm;
}

void MotionController::enterFault() { feed_ = Feed::Stale; }

std::string MotionController::stop() {
  if (target_kind_ == TargetKind::None) return std::string("stop: nothing is moving (mode ") + toString(mode()) + ")";
  if (mode() != ControllerMode::Moving) {
    // Holding its target, or in a fault: nothing to brake, but the target must not be taken up again.
    finishStop();
    return "stopped: the target is dropped";
  }
  motion_ = Motion::Stopping;
  scaling_.brake();
  if (scaling_.atRest() || replan_) {
    finishStop();
    return "stopped: the arm was at rest; the target is dropped";
  }
  return "stopping: braking along the path";
}

void MotionController::abandon() {
  if (target_kind_ != TargetKind::None) finishStop();
}

std::string MotionController::pause() {
  if (target_kind_ == TargetKind::None || mode() == ControllerMode::Holding) {
    return std::string("pause: nothing is moving (mode ") + toString(mode()) + ")";
  }
  if (motion_ == Motion::Stopping) return "pause: the arm is already stopping";
  if (motion_ == Motion::Pausing) return scaling_.atRest() ? "pause: already paused" : "pause: already pausing";
  motion_ = Motion::Pausing;
  scaling_.brake();
  return "pausing: braking along the path; resume plays on from where it stops";
}

std::string MotionController::resume() {
  if (target_kind_ == TargetKind::None || motion_ != Motion::Pausing) return "resume: nothing is paused";
  motion_ = Motion::Running;
  scaling_.release();
  return "resuming along the same path";
}

TargetDecision MotionController::setSpeedOverride(double fraction) {
  if (!scaling_.setOverride(fraction)) return {false, percent("speed override %.4g %% is outside 1 to 100 %%", fraction)};
  return {true, percent("speed override %.4g %%", fraction)};
}

MotionState MotionController::motionState() const {
  if (target_kind_ == TargetKind::None) return MotionState::Running;
  if (motion_ == Motion::Stopping) return MotionState::Stopping;
  if (motion_ != Motion::Pausing) return MotionState::Running;
  return scaling_.atRest() ? MotionState::Paused : MotionState::Pausing;
}

void MotionController::finishStop() {
  dropTarget();
  motion_ = Motion::Stopped;
  // Held where the braking ended, at rest.
  reference_.velocity_rad_s.setZero();
  reference_.acceleration_rad_s2.setZero();
}

void MotionController::dropTarget() {
  target_kind_ = TargetKind::None;
  motion_ = Motion::Dropped;
  replan_ = false;
  scaling_.release();
}

TargetDecision MotionController::setPoseTarget(const Pose2d& pose, ElbowChoice elbow, int64_t id) {
  ProgramMove move;
  move.kind = ProgramMove::Kind::Pose;
  move.target = pose.asVector();
  move.elbow = elbow;
  return accept(TargetKind::Pose, &move, 1, id);
}

TargetDecision MotionController::setJointTarget(const JointVector& q_target, int64_t id) {
  ProgramMove move;
  move.kind = ProgramMove::Kind::Joint;
  move.target = q_target;
  return accept(TargetKind::Joint, &move, 1, id);
}

TargetDecision MotionController::setProgram(const ProgramMove* moves, int count, int64_t id) {
  return accept(TargetKind::Program, moves, count, id);
}

TargetDecision MotionController::accept(TargetKind kind, const ProgramMove* moves, int count, int64_t id) {
  if (!hasState()) return {false, "no ARM_STATE received yet: the controller does not know where the arm is"};
  const int spare = 1 - active_;
  std::string reason;
  if (!planProgram(config_, moves, count, q_, plans_[static_cast<size_t>(spare)], reason)) return {false, reason};
  active_ = spare;
  std::copy(moves, moves + count, moves_.begin());
  move_count_ = count;
  startTarget(kind, id);
  if (kind != TargetKind::Program) return {true, describeMove(moves[0], plan().moves[0])};
  int blends = 0;
  for (int i = 0; i < path().pieceCount(); ++i) blends += path().piece(i).kind() == PathPiece::Kind::Blend ? 1 : 0;
  char text[160];
  std::snprintf(text, sizeof text, "program of %d moves, %.1f s at full speed, %d corners blended", count,
                path().duration_s(), blends / CompositePath::kBlendParts);
  return {true, text};
}

void MotionController::startTarget(TargetKind kind, int64_t id) {
  first_move_ = 0;
  target_kind_ = kind;
  target_id_ = id;
  motion_ = Motion::Running;
  replan_ = false;
  scaling_.release();
  scaling_.restart();
  trajectory_t_s_ = 0.0;
  progress_ = 0.0;
  move_ = 0;
  piece_ = 0;
}

bool MotionController::replanFrom(int from) {
  const int spare = 1 - active_;
  const int count = move_count_ - from;
  if (count <= 0) {
    drop_reason_ = "nothing left to move to";
    return false;
  }
  ProgramPlan& next = plans_[static_cast<size_t>(spare)];
  if (!planProgram(config_, moves_.data() + from, count, q_, next, drop_reason_)) {
    // The arm is no longer where the move was planned from (it fell, or was pushed): a straight line from here may
    // not work. The move's end, as planned, is reached in joint space instead, whose lines keep to the limits.
    ProgramMove& first = moves_[static_cast<size_t>(from)];
    first.kind = ProgramMove::Kind::Joint;
    first.target = plan().moves[static_cast<size_t>(from - first_move_)].q_end;
    first.blend_radius = 0.0;  // it was in metres; this is a line in joint space
    if (!planProgram(config_, moves_.data() + from, count, q_, next, replan_reason_)) {
      drop_reason_ += "; in joint space: ";
      drop_reason_ += replan_reason_;
      return false;
    }
  }
  first_move_ = from;
  active_ = spare;
  trajectory_t_s_ = 0.0;
  progress_ = 0.0;
  move_ = 0;
  piece_ = 0;
  scaling_.restart();
  return true;
}

bool MotionController::targetReached() const {
  const ReachedTolerance& tol = config_.motion.reached;
  if (w_.cwiseAbs().maxCoeff() > tol.velocity_rad_s) return false;
  const PlannedMove& end = last();
  if (!end.pose) return (end.q_end - q_).cwiseAbs().maxCoeff() <= tol.angle_rad;
  const Pose2d tool = toolPose();
  return std::hypot(end.pose_target.x - tool.x, end.pose_target.y - tool.y) <= tol.position_m &&
         std::abs(wrapToPi(end.pose_target.alpha - tool.alpha)) <= tol.angle_rad;
}

}  // namespace arm
