#pragma once
// The last line before the motors, shared by the plant and the bridge: may this ARM_COMMAND reach them, and
// what do the actuators do this tick. Pure: the caller passes the time in.
//
// The link to the controller is one state machine with one silence clock:
//   Waiting  no session yet: the arm is braked.
//   Active   following a session: a session starts with the first command after silence; within it the seq
//            rises by one per state, and gaps are lost commands.
//   Timeout  the session fell silent for `silence_ns`: zero torque, until a command starts a fresh session.
//   Conflict two controllers (seq going back, or more answers to one state than it was published, twice within
//            `conflict_window_ns`): braked, every command refused, until all of them are silent for
//            `silence_ns`. One such sign alone is a controller restarted within the timeout (seq from 0).
//   Guarded  (with `guard_foreign_sessions`) a session whose first command answers a state this node never
//            published began before the node: refused until it falls silent, so a restarted bridge never
//            follows a controller that was driving something else.
// Conflicts and guards end on update() only, the tick's check: commands queued while the node was
// descheduled are not taken for silence.
#include <cstdint>

#include "arm_loop/deadline.hpp"
#include "arm_math/torque_guard.hpp"

namespace arm {

enum class LinkState { Waiting, Active, Timeout, Conflict, Guarded };
const char* toString(LinkState state);

enum class GateAction {
  Apply,   // the command's guarded torque goes to the motors
  Zero,    // zero torque: the controller fell silent
  Brake,   // hold the arm still: no controller, or two (a bridge, which has no brakes, sends zero torque)
  Refuse,  // this command is ignored; the actuators keep what they had
};
const char* toString(GateAction action);

enum class GateReason {
  Fresh,        // a new command of the session
  Repeat,       // the answer to a state published again (lockstep): applied again, not new
  Late,         // answers an older state than the newest one the gate may act on
  Unpublished,  // answers a state never published
  Conflict,     // this command showed a second controller
  InConflict,   // refused while two controllers conflict
  Foreign,      // refused: its session started before this node
};
const char* toString(GateReason reason);

struct GateDecision {
  GateAction action = GateAction::Refuse;
  GateReason reason = GateReason::Fresh;
  ActuatorCommand command;  // with Apply: the command after the limits (torque_guard.hpp, guardCommand)
  bool link_changed = false;                    // the link's state changed: worth a status at once
};

// What the gate saw, for the status channels.
struct CommandCounters {
  int64_t received = 0;  // every command that passed the message checks
  int64_t stale = 0;     // Late and Unpublished
  int64_t lost = 0;      // gaps in a session's seq
  int64_t conflicts = 0;
  int64_t timeouts = 0;
  int64_t clamped = 0;   // beyond the torque limit, cut to it
  int64_t limited = 0;   // pushed past an angle or velocity limit, cut
  int64_t refused = 0;   // broke a limit under the Refuse policy: zero torque
  int64_t regressions = 0;
  int64_t sessions = 0;
};

struct CommandGateConfig {
  int64_t silence_ns = 50'000'000;
  int64_t conflict_window_ns = 100'000'000;
  int conflict_events = 2;
  // Which answers may act: every answer at least as new as the newest answered so far (the plant, whose
  // answers may arrive a tick late), or only the answer to the newest state published (the bridge: an older
  // one would put a second round of torques on the bus for one state).
  bool newest_state_only = false;
  // With newest_state_only, in a session: an answer to an older state is still taken when it is newer than every
  // answer taken and none has been taken since the newest state was published (the controller answers a tick late,
  // as on a slow host): the drives get the freshest torques there are. One late answer a state at most, so a period
  // holds two rounds at most (a late answer, then the newest state's own). Without it they would keep an ever older
  // torque. A session still starts only on the answer to the newest state.
  bool late_answer_once_per_state = false;
  bool guard_foreign_sessions = false;
  JointVector torque_limit_Nm = JointVector::Constant(20.0);
  JointLimits joint_limits;
  LimitPolicy on_limit = LimitPolicy::Clamp;
};

class CommandGate {
 public:
  explicit CommandGate(const CommandGateConfig& config) : config_(config), silence_(config.silence_ns) {}

  // The node published a state (also the same seq again, in lockstep).
  void statePublished(int64_t state_seq);
  // A command that passed the message checks, with the joint state the limits are checked against.
  GateDecision onCommand(int64_t seq, int64_t state_seq, const ActuatorCommand& command, const JointVector& q,
                         const JointVector& w, int64_t now_ns);
  // Every tick: ends a session, a conflict or a guard after silence. Returns true when the state changed now.
  bool update(int64_t now_ns);
  // What the actuators do this tick, from the link's state.
  GateAction tickAction() const;
  // A command already let through, checked again against the limits at a newer state (nothing counted).
  ActuatorCommand guard(const ActuatorCommand& command, const JointVector& q, const JointVector& w) const {
    return guardCommand(command, config_.torque_limit_Nm, config_.joint_limits, q, w, config_.on_limit).command;
  }
  // The node's own command (the bridge's hold), always clamped to the limits whatever on_limit says: refused, it
  // would be zero torque, and the arm would drop just when it is to be held.
  ActuatorCommand clamp(const ActuatorCommand& command, const JointVector& q, const JointVector& w) const {
    return guardCommand(command, config_.torque_limit_Nm, config_.joint_limits, q, w, LimitPolicy::Clamp).command;
  }

  LinkState state() const { return state_; }
  LinkState previousState() const { return previous_; }  // before the last change
  const CommandCounters& counters() const { return counters_; }
  // When the newest command was heard; -1 before the first.
  int64_t lastHeardNs() const { return silence_.armedAtNs(); }
  // -1 before the first command of a session.
  int64_t ageNs(int64_t now_ns) const { return state_ == LinkState::Waiting ? -1 : now_ns - silence_.armedAtNs(); }

  // Fills a status message's command counters.
  template <class Status>
  void report(Status& s) const {
    s.commands_received = counters_.received;
    s.commands_stale = counters_.stale;
    s.commands_lost = counters_.lost;
    s.command_conflicts = counters_.conflicts;
    s.commands_clamped = counters_.clamped;
    s.commands_limited = counters_.limited;
    s.commands_refused = counters_.refused;
  }

 private:
  struct Answers {
    int64_t state_seq = -1;
    int64_t publishes = 0;
    int64_t answers = 0;
  };
  void setState(LinkState state);
  GateDecision refuse(GateReason reason);
  bool startSession(int64_t seq, int64_t state_seq, int64_t now_ns);  // false when guarded
  // A sign of a second controller, if any; true when the signs make a conflict.
  bool conflictSigns(int64_t seq, int64_t state_seq, bool over_answered, int64_t now_ns);
  // A late answer is refused; `in_session` allows late_answer_once_per_state's.
  bool isLate(int64_t state_seq, bool in_session) const;
  GateDecision late();
  GateDecision apply(GateReason reason, int64_t state_seq, const ActuatorCommand& command, const JointVector& q,
                     const JointVector& w);

  CommandGateConfig config_;
  LinkState state_ = LinkState::Waiting;
  LinkState previous_ = LinkState::Waiting;
  bool changed_ = false;
  Deadline silence_;  // armed at the newest command heard
  int64_t last_seq_ = -1;
  int64_t last_state_seq_ = -1;
  int64_t newest_published_ = -1;
  int64_t newest_answered_ = -1;
  bool answered_since_publish_ = false;  // an answer was taken since the newest state was published
  Answers current_;   // the newest state published
  Answers previous_answers_;  // the one before: answers to it may still come in
  int64_t first_sign_ns_ = 0;
  int signs_ = 0;
  CommandCounters counters_;
};

}  // namespace arm
