#pragma once
// The bridge's state (arming, armed, idle, fault) and its latched fault. A fault is a code (bridge_fault.hpp),
// latched by the first cause: a later one is the consequence, not the thing to fix. Only the CAN link's news
// (down, up again) replaces it, since the interface's state is then what the operator must know. Besides a fault,
// the state carries a note: why it is idle, or the outcome of an operator's request. Each change returns true,
// and the node then words it, logs it and publishes the status; the tick compares codes, never text.
#include <cstdint>
#include <string>

#include "bridge_fault.hpp"

namespace arm {

enum class BridgeState { Arming, Armed, Idle, Fault };
const char* toString(BridgeState state);

class ArmingSupervisor {
 public:
  struct Config {
    int64_t startup_timeout_ns = 0;          // arming fails when not complete by then
    int64_t rearm_interval_ns = 200'000'000;  // arming requests are repeated until answered
  };
  explicit ArmingSupervisor(const Config& config) : config_(config) {}

  BridgeState state() const { return state_; }
  bool faulted() const { return state_ == BridgeState::Fault; }
  bool active() const { return state_ == BridgeState::Armed || state_ == BridgeState::Arming; }
  const Fault& fault() const { return fault_; }   // FaultCode::None unless faulted
  bool showsFault() const { return shows_fault_; }  // the message is the fault's, not a note
  const std::string& note() const { return note_; }

  // To a state with a note (into Fault: the latched fault stays, the note is shown over it).
  bool set(BridgeState state, const std::string& note);
  // To Fault for this cause, unless faulted already.
  bool latch(const Fault& fault);
  // To Fault for this cause whatever was latched: the CAN link's news.
  bool replace(const Fault& fault);

  // Arming starts (again) now.
  bool startArming(int64_t now_ns, const std::string& note);
  int64_t armingStartedNs() const { return arming_started_ns_; }
  bool armingTimedOut(int64_t now_ns) const { return now_ns - arming_started_ns_ > config_.startup_timeout_ns; }
  // True once per rearm interval while arming: time to ask the axes again.
  bool rearmDue(int64_t now_ns);

  // An arm request that waits for ARM_COMMAND to fall silent.
  void deferArming() { arm_deferred_ = true; }
  bool armingDeferred() const { return arm_deferred_; }
  void clearDeferredArming() { arm_deferred_ = false; }

 private:
  Config config_;
  BridgeState state_ = BridgeState::Arming;
  Fault fault_;
  bool shows_fault_ = false;
  std::string note_;
  int64_t arming_started_ns_ = 0;
  int64_t last_arm_request_ns_ = 0;
  bool arm_deferred_ = false;
};

}  // namespace arm
