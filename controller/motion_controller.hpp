#pragma once
// The controller's logic without I/O: target acceptance, trajectory, IK and the joint cascade.
// update() runs once per measured state; it does not allocate and does not throw.
#include <cstdint>
#include <string>

#include "arm_math/joint_limits.hpp"
#include "arm_math/kinematics.hpp"
#include "arm_math/line_trajectory.hpp"
#include "arm_math/motion_settings.hpp"
#include "arm_math/time_scaling.hpp"
#include "joint_law.hpp"

namespace arm {

enum class ControllerMode { Idle, Moving, Holding, Rejected, Fault };
const char* toString(ControllerMode mode);

enum class TargetKind { None, Pose, Joint };
// The space the active trajectory's straight line lies in: a pose target changing elbow moves in joints.
enum class PathSpace { Pose, Joint };

// How the active move is played: at the speed override, braking for a stop or a pause, or paused at rest.
enum class MotionState { Running, Stopping, Pausing, Paused };
const char* toString(MotionState state);

struct TargetDecision {
  bool accepted = false;
  std::string message;  // the reason for a rejection, or how the target will be reached
};

class MotionController {
 public:
  explicit MotionController(const MotionControllerConfig& config);

  // One tick for a measured state at time t_s (seconds, the state's own clock). Returns the torques.
  // `applied` is the torque the arm gets now (the state's torque field); `followed` says whether the plant
  // or bridge applies our commands (state command_seq >= 0). On the first state, and while not followed,
  // the controller holds the measured position and sets its integrators so that its torque equals
  // `applied`: it starts, restarts and resumes without a jump, and cannot wind up meanwhile.
  JointVector update(const JointVector& q, const JointVector& w, const JointVector& applied, bool followed, double t_s);

  // ARM_STATE went stale: mode Fault until the next state, which starts afresh (bumpless); an active
  // target is then approached again along a new trajectory from the measured pose.
  void enterFault();

  // A new target replaces the active one when accepted; when rejected, the active one stays in force.
  TargetDecision setPoseTarget(const Pose2d& pose, ElbowChoice elbow, int64_t id);
  TargetDecision setJointTarget(const JointVector& q_target, int64_t id);

  // The operator's layer. None of these is ever refused, except an override outside 1..100 %; each says what it did.
  // stop(): brake along the path at the trajectory's deceleration, then hold there with the target dropped (mode
  // Holding). pause(): brake the same way and keep the target; resume() plays on along the same path. A new target
  // runs at once, unpaused. The override scales the speed of the active move and every later one.
  std::string stop();
  std::string pause();
  std::string resume();
  TargetDecision setSpeedOverride(double fraction);
  MotionState motionState() const;
  double speedOverride() const { return scaling_.speedOverride(); }
  double speedRate() const { return scaling_.rate(); }  // the path's present rate: the override, or less while braking

  // Running mode: Idle (no target yet: holding the first measured position), Moving or Holding.
  ControllerMode mode() const { return mode_; }
  bool hasState() const { return has_state_; }
  TargetKind targetKind() const { return target_kind_; }
  int64_t targetId() const { return target_id_; }
  const Pose2d& targetPose() const { return target_pose_; }
  Elbow targetElbow() const { return target_elbow_; }
  const JointVector& targetJoints() const { return target_q_; }
  const JointVector& qRef() const { return reference_.position_rad; }
  const JointReference& reference() const { return reference_; }
  ControlLaw law() const { return law_.law(); }
  const JointVector& q() const { return q_; }
  const JointVector& torque() const { return command_.torque_Nm; }  // feed-forward, with drive-side impedance
  // The whole command of the last update: the torque and the drives' impedance, if the law delegates it.
  const ActuatorCommand& command() const { return command_; }
  Pose2d toolPose() const { return forwardKinematics(config_.geometry, q_); }
  double trajectoryProgress() const { return progress_; }
  PathSpace pathSpace() const { return path_space_; }
  const LineTrajectory& trajectory() const { return trajectory_; }
  const ArmGeometry& geometry() const { return config_.geometry; }

 private:
  // IK of a pose on one branch, the angles unwrapped next to `near`. False if out of reach.
  bool solveNear(const Pose2d& pose, Elbow elbow, const JointVector& near, JointVector& q) const;
  // Checks the straight (x, y, alpha) line from the current pose; fills the final joint angles.
  bool checkPoseLine(const Pose2d& goal, Elbow elbow, JointVector& q_goal, std::string& reason) const;
  std::string describeLimitViolation(const JointVector& q, int joint) const;
  void startTrajectory(PathSpace space, const Eigen::Vector3d& start, const Eigen::Vector3d& goal);
  // The path's joint angles at time t of the trajectory, solved next to `near` on a pose path; false (and
  // `near`) if that point does not solve.
  bool pathPoint(double t_s, const JointVector& near, JointVector& q) const;
  // The reference while moving: position, and for a law with feed-forward its rates by central differences.
  void followPath();
  bool targetReached() const;
  const ProfileLimits& limitsOf(PathSpace space) const;
  void finishStop();  // braked to rest: the target is dropped and the arm holds where it is
  JointVector track(const JointVector& applied);  // holds q, integrators set to give `applied`

  MotionControllerConfig config_;
  JointLaw law_;

  bool has_state_ = false;
  double last_t_s_ = 0.0;
  JointVector q_ = JointVector::Zero();
  JointVector w_ = JointVector::Zero();
  JointReference reference_;  // position q_ref, and the trajectory's velocity and acceleration
  ActuatorCommand command_;

  ControllerMode mode_ = ControllerMode::Idle;
  TargetKind target_kind_ = TargetKind::None;
  int64_t target_id_ = 0;
  Pose2d target_pose_;
  Elbow target_elbow_ = Elbow::Up;
  JointVector target_q_ = JointVector::Zero();

  PathSpace path_space_ = PathSpace::Joint;
  LineTrajectory trajectory_;
  double trajectory_t_s_ = 0.0;  // the path's own time: it runs at scaling_'s rate
  TimeScaling scaling_;
  bool stopping_ = false;
  double progress_ = 1.0;
};

}  // namespace arm
