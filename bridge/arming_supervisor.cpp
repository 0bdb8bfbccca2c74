#include "arming_supervisor.hpp"

namespace arm {

const char* toString(BridgeState state) {
  switch (state) {
    case BridgeState::Arming: return "arming";
    case BridgeState::Armed: return "armed";
    case BridgeState::Idle: return "idle";
    case BridgeState::Fault: return "fault";
  }
  return "unknown";
}

bool ArmingSupervisor::set(BridgeState state, const std::string& note) {
  const bool changed = state != state_ || shows_fault_ || note != note_;
  if (state != BridgeState::Fault) fault_ = Fault{};
  state_ = state;
  shows_fault_ = false;
  if (note != note_) note_ = note;
  return changed;
}

bool ArmingSupervisor::latch(const Fault& fault) {
  if (faulted()) return false;
  return replace(fault);
}

bool ArmingSupervisor::replace(const Fault& fault) {
  const bool changed = !faulted() || !shows_fault_ || fault != fault_;
  state_ = BridgeState::Fault;
  fault_ = fault;
  shows_fault_ = true;
  return changed;
}

bool ArmingSupervisor::startArming(int64_t now_ns, const std::string& note) {
  arming_started_ns_ = now_ns;
  last_arm_request_ns_ = now_ns;
  return set(BridgeState::Arming, note);
}

bool ArmingSupervisor::rearmDue(int64_t now_ns) {
  if (now_ns - last_arm_request_ns_ <= config_.rearm_interval_ns) return false;
  last_arm_request_ns_ = now_ns;
  return true;
}

}  // namespace arm
