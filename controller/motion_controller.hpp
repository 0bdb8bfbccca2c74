#pragma once
// The controller's logic without I/O: targets, programs and excitations, their path, IK and the joint cascade, and the
// operator's stop, pause, resume and speed override. update() runs once per measured state; it does not plan, does
// not allocate and does not throw. A move that must start again from where the arm is (after a fault, or while the
// arm was not followed) is planned again by prepare(), which the node calls before update().
#include <array>
#include <cstdint>
#include <string>

#include "arm_math/composite_path.hpp"
#include "arm_math/joint_limits.hpp"
#include "arm_math/kinematics.hpp"
#include "arm_math/motion_settings.hpp"
#include "arm_math/time_scaling.hpp"
#include "excitation_player.hpp"
#include "joint_law.hpp"
#include "program_planner.hpp"

namespace arm {

// The logic's mode. The status shows one more, "rejected", for a while after a refused target (controller_status).
enum class ControllerMode { Idle, Moving, Holding, Fault };
const char* toString(ControllerMode mode);

enum class TargetKind { None, Pose, Joint, Program, Excitation };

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
  // Before update() with the same state: if that tick is to play a move that starts again from where the arm is,
  // plans it now from q; a move that cannot go on from there is dropped (targetsDropped(), dropReason()). Planning
  // allocates only for a failure's reason.
  void prepare(const JointVector& q, bool followed);

  // ARM_STATE went stale: mode Fault until the next state, which starts afresh (bumpless); an active
  // target or program is then approached again from the measured pose, from the move it was in.
  void enterFault();

  // A new target or program replaces the active one when accepted; when rejected, the active one stays in force.
  TargetDecision setPoseTarget(const Pose2d& pose, ElbowChoice elbow, int64_t id);
  TargetDecision setJointTarget(const JointVector& q_target, int64_t id);
  TargetDecision setProgram(const ProgramMove* moves, int count, int64_t id);
  // An excitation (identification): checked whole against the limits, and refused unless the arm is at rest at its
  // start. It plays at the override, brakes for a stop or a pause, and then holds q_start. Interrupted by a fault
  // or by not being followed, it is dropped: it is not played again from the middle.
  TargetDecision setExcitation(const FourierTrajectory& trajectory, int64_t id);
  const ExcitationPlayer& excitation() const { return excitation_; }

  // The operator's layer. None of these is ever refused, except an override outside 1..100 %; each says what it did.
  // stop(): brake along the path at the trajectory's deceleration, then hold there with the target dropped (mode
  // Holding). pause(): brake the same way and keep the target; resume() plays on along the same path. A new target
  // runs at once, unpaused. The override scales the speed of the active move and every later one.
  std::string stop();
  // A reflex took the arm over: the target is dropped at once, without braking along the path, and the arm is held
  // where it is (mode Holding) when the main law takes over again.
  void abandon();
  std::string pause();
  std::string resume();
  TargetDecision setSpeedOverride(double fraction);
  MotionState motionState() const;
  double speedOverride() const { return scaling_.speedOverride(); }
  double speedRate() const { return scaling_.rate(); }  // the path's present rate: the override, or less while braking

  // Running mode: Idle (no target yet: holding the first measured position), Moving or Holding.
  ControllerMode mode() const;
  bool hasState() const { return feed_ == Feed::Live; }
  TargetKind targetKind() const { return target_kind_; }
  int64_t targetId() const { return target_id_; }
  // The active move's target: the target itself, or the program's move now running.
  const Pose2d& targetPose() const { return current().pose_target; }
  Elbow targetElbow() const { return current().elbow; }
  const JointVector& targetJoints() const { return current().q_end; }
  const JointVector& qRef() const { return reference_.position_rad; }
  const JointReference& reference() const { return reference_; }
  ControlLaw law() const { return law_.law(); }
  const JointVector& q() const { return q_; }
  const JointVector& torque() const { return command_.torque_Nm; }  // feed-forward, with drive-side impedance
  // The whole command of the last update: the torque and the drives' impedance, if the law delegates it.
  const ActuatorCommand& command() const { return command_; }
  Pose2d toolPose() const { return forwardKinematics(config_.geometry, q_); }
  double trajectoryProgress() const { return progress_; }  // 0..1 of the whole path's length
  double trajectoryTime() const { return trajectory_t_s_; }  // the path's (or excitation's) own time tau [s]
  // The program's moves: the one running (0-based) and how many; a single target is a program of one move.
  int moveIndex() const { return first_move_ + move_; }
  int moveCount() const { return move_count_; }
  // The piece of the path now running, and its space: a pose target changing elbow moves in joints.
  PathSpace pathSpace() const { return spaceOfTag(path().run(piece_).tag); }
  const PathPiece& currentPiece() const { return path().piece(piece_); }
  const CompositePath& trajectory() const { return path(); }
  const ArmGeometry& geometry() const { return config_.geometry; }
  // How many targets or programs were dropped without a stop (they could not go on from where the arm was after a
  // fault, or after it was not followed), and why the last one was.
  int64_t targetsDropped() const { return targets_dropped_; }
  const std::string& dropReason() const { return drop_reason_; }

 private:
  const ProgramPlan& plan() const { return plans_[active_]; }
  const CompositePath& path() const { return plans_[active_].path; }
  const PlannedMove& current() const {
    return target_kind_ == TargetKind::Excitation ? excitation_end_ : plan().moves[static_cast<size_t>(move_)];
  }
  const PlannedMove& last() const { return plan().moves[static_cast<size_t>(std::max(plan().count - 1, 0))]; }
  // Plans moves into the spare plan and, if it holds, makes it the active one from its first move.
  TargetDecision accept(TargetKind kind, const ProgramMove* moves, int count, int64_t id);
  // The accepted target runs from its start, at the override, unpaused.
  void startTarget(TargetKind kind, int64_t id);
  // Plans the moves from `from` (of the whole program) again from where the arm is now (after a fault, or while not
  // followed); false when they cannot go on from there, with drop_reason_ saying why.
  bool replanFrom(int from);
  // The path's joint angles at time t of the path, solved next to `near` on a pose piece; false (and `near`)
  // if that point does not solve.
  bool pathPoint(double t_s, const JointVector& near, JointVector& q) const;
  // The reference while moving: position, and for a law with feed-forward its rates by central differences.
  void followPath();
  bool targetReached() const;
  // The excitation's tick (motion_controller_excitation.cpp): tau advanced, the reference, a stop's end, the hold.
  void playExcitation(double dt_s);
  bool excitationReached() const;
  bool moving() const { return motion_ == Motion::Running || motion_ == Motion::Stopping || motion_ == Motion::Pausing; }
  void finishStop();  // braked to rest: the target is dropped and the arm holds where it is
  void dropTarget();
  JointVector track(const JointVector& applied);  // holds q, integrators set to give `applied`

  MotionControllerConfig config_;
  JointLaw law_;

  // The states: none yet, coming (the controller knows where the arm is), or stale (a fault, until the next one).
  enum class Feed { Waiting, Live, Stale };
  Feed feed_ = Feed::Waiting;
  double last_t_s_ = 0.0;
  JointVector q_ = JointVector::Zero();
  JointVector w_ = JointVector::Zero();
  JointReference reference_;  // position q_ref, and the trajectory's velocity and acceleration
  ActuatorCommand command_;

  // The one motion state. Idle: no target yet (or after a fault, one that was dropped). Running, Stopping, Pausing:
  // the move plays on, brakes for a stop, or brakes for a pause and stays at rest (the scaling brakes in the two).
  // Reached: holding the target. Stopped, Dropped: holding where a stop ended, or where a dropped move was.
  // It outlasts a fault: the move is taken up again, or the arm holds, from the next state.
  enum class Motion { Idle, Running, Stopping, Pausing, Reached, Stopped, Dropped };
  Motion motion_ = Motion::Idle;
  TargetKind target_kind_ = TargetKind::None;
  int64_t target_id_ = 0;

  // The moves of the active target or program, and its plan; the other plan is where a new one is tried.
  std::array<ProgramMove, kMaxProgramMoves> moves_{};
  int move_count_ = 0;
  std::array<ProgramPlan, 2> plans_{};
  int active_ = 0;
  int first_move_ = 0;  // the active plan starts at this move (it was planned again from there)
  int move_ = 0;        // the move running, in the active plan
  int piece_ = 0;  // the piece of the path running
  bool replan_ = false;  // a request to prepare(): the path is to start again from where the arm is, once it follows
  std::string drop_reason_;
  std::string replan_reason_;  // the joint-space attempt's reason, kept apart for drop_reason_
  int64_t targets_dropped_ = 0;

  ExcitationPlayer excitation_;
  PlannedMove excitation_end_;  // the excitation as a target: q_start, and its tool pose

  double trajectory_t_s_ = 0.0;  // the path's own time: it runs at scaling_'s rate
  double progress_ = 1.0;
  TimeScaling scaling_;
};

}  // namespace arm
