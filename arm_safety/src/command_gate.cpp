#include "arm_safety/command_gate.hpp"

namespace arm {

const char* toString(LinkState state) {
  switch (state) {
    case LinkState::Waiting: return "waiting";
    case LinkState::Active: return "active";
    case LinkState::Timeout: return "timeout";
    case LinkState::Conflict: return "conflict";
    case LinkState::Guarded: return "guarded";
  }
  return "unknown";
}

const char* toString(GateAction action) {
  switch (action) {
    case GateAction::Apply: return "apply";
    case GateAction::Zero: return "zero";
    case GateAction::Brake: return "brake";
    case GateAction::Refuse: return "refuse";
  }
  return "unknown";
}

const char* toString(GateReason reason) {
  switch (reason) {
    case GateReason::Fresh: return "fresh";
    case GateReason::Repeat: return "repeat";
    case GateReason::Late: return "late";
    case GateReason::Unpublished: return "unpublished";
    case GateReason::Conflict: return "conflict";
    case GateReason::InConflict: return "in conflict";
    case GateReason::Foreign: return "foreign session";
  }
  return "unknown";
}

void CommandGate::statePublished(int64_t state_seq) {
  if (state_seq != newest_published_) answered_since_publish_ = false;
  newest_published_ = state_seq;
  if (state_seq == current_.state_seq) {
    ++current_.publishes;
    return;
  }
  previous_answers_ = current_;
  current_ = {state_seq, 1, 0};
}

void CommandGate::setState(LinkState state) {
  if (state == state_) return;
  previous_ = state_;
  state_ = state;
  changed_ = true;
}

GateDecision CommandGate::refuse(GateReason reason) {
  GateDecision d;
  d.action = GateAction::Refuse;
  d.reason = reason;
  d.link_changed = changed_;
  return d;
}

bool CommandGate::startSession(int64_t seq, int64_t state_seq, int64_t now_ns) {
  silence_.arm(now_ns);
  signs_ = 0;
  last_seq_ = seq;
  last_state_seq_ = state_seq;
  ++counters_.sessions;
  setState(LinkState::Active);
  return true;
}

bool CommandGate::conflictSigns(int64_t seq, int64_t state_seq, bool over_answered, int64_t now_ns) {
  bool sign = over_answered;
  if (seq < last_seq_) {
    ++counters_.regressions;
    sign = true;
  } else if (seq == last_seq_) {
    // The same command again answers a state published again; with another state it is a second source.
    if (state_seq != last_state_seq_) sign = true;
  } else if (last_seq_ >= 0) {
    counters_.lost += seq - last_seq_ - 1;
  }
  if (!sign) return false;
  if (signs_ == 0 || now_ns - first_sign_ns_ > config_.conflict_window_ns) {
    first_sign_ns_ = now_ns;
    signs_ = 0;
  }
  if (++signs_ < config_.conflict_events) return false;
  signs_ = 0;
  return true;
}

bool CommandGate::isLate(int64_t state_seq, bool in_session) const {
  if (!config_.newest_state_only) return state_seq < newest_answered_;
  if (state_seq == newest_published_) return false;
  const bool once = config_.late_answer_once_per_state && in_session;
  return !once || state_seq <= newest_answered_ || answered_since_publish_;
}

GateDecision CommandGate::late() {
  ++counters_.stale;
  return refuse(GateReason::Late);
}

GateDecision CommandGate::apply(GateReason reason, int64_t state_seq, const ActuatorCommand& command, const JointVector& q,
                                const JointVector& w) {
  if (isLate(state_seq, /*in_session=*/true)) return late();
  newest_answered_ = state_seq;
  answered_since_publish_ = true;
  const GuardedCommand g = guardCommand(command, config_.torque_limit_Nm, config_.joint_limits, q, w, config_.on_limit);
  if (g.clamped) ++counters_.clamped;
  if (g.limited) ++counters_.limited;
  if (g.refused) ++counters_.refused;
  GateDecision d;
  d.action = GateAction::Apply;
  d.reason = reason;
  d.command = g.command;
  d.link_changed = changed_;
  return d;
}

GateDecision CommandGate::onCommand(int64_t seq, int64_t state_seq, const ActuatorCommand& command, const JointVector& q,
                                    const JointVector& w, int64_t now_ns) {
  changed_ = false;
  ++counters_.received;
  // A session that fell silent ended before this command, which may start the next one.
  if (state_ == LinkState::Active && silence_.expired(now_ns)) update(now_ns);
  const bool no_session = state_ == LinkState::Waiting || state_ == LinkState::Timeout;
  if (state_seq > newest_published_) {
    if (state_ == LinkState::Guarded || (no_session && config_.guard_foreign_sessions)) {
      silence_.arm(now_ns);
      setState(LinkState::Guarded);
      return refuse(GateReason::Foreign);
    }
    ++counters_.stale;  // not a command of ours at all: it does not keep a session alive either
    return refuse(GateReason::Unpublished);
  }
  silence_.arm(now_ns);
  if (state_ == LinkState::Conflict) return refuse(GateReason::InConflict);
  if (state_ == LinkState::Guarded) return refuse(GateReason::Foreign);

  Answers* answered = state_seq == current_.state_seq            ? &current_
                      : state_seq == previous_answers_.state_seq ? &previous_answers_
                                                                 : nullptr;
  const bool over_answered = answered != nullptr && ++answered->answers > answered->publishes;
  if (no_session) {
    // A late answer (a replay, a command delayed in the network) opens no session: the brakes stay on.
    if (isLate(state_seq, /*in_session=*/false)) return late();
    startSession(seq, state_seq, now_ns);
    return apply(GateReason::Fresh, state_seq, command, q, w);
  }
  if (conflictSigns(seq, state_seq, over_answered, now_ns)) {
    ++counters_.conflicts;
    setState(LinkState::Conflict);
    GateDecision d;
    d.action = GateAction::Brake;
    d.reason = GateReason::Conflict;
    d.link_changed = true;
    return d;
  }
  const GateReason reason = seq == last_seq_ ? GateReason::Repeat : GateReason::Fresh;
  if (seq != last_seq_) {
    last_seq_ = seq;
    last_state_seq_ = state_seq;
  }
  return apply(reason, state_seq, command, q, w);
}

bool CommandGate::update(int64_t now_ns) {
  changed_ = false;
  if (!silence_.expired(now_ns)) return false;
  switch (state_) {
    case LinkState::Active:
      ++counters_.timeouts;
      setState(LinkState::Timeout);
      break;
    case LinkState::Conflict:
    case LinkState::Guarded: setState(LinkState::Waiting); break;
    case LinkState::Waiting:
    case LinkState::Timeout: return false;
  }
  last_seq_ = -1;
  last_state_seq_ = -1;
  signs_ = 0;
  return true;
}

GateAction CommandGate::tickAction() const {
  switch (state_) {
    case LinkState::Active: return GateAction::Apply;
    case LinkState::Timeout: return GateAction::Zero;
    case LinkState::Waiting:
    case LinkState::Conflict:
    case LinkState::Guarded: break;
  }
  return GateAction::Brake;
}

}  // namespace arm
