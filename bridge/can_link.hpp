#pragma once
// The bridge's side of the CAN bus: every frame sent and received goes through here, to be counted, measured
// for the bus load and logged (--can-log); and the interface's health: down (ENETDOWN, ENODEV), up again, or its
// transmit queue full. Nothing here builds text on the tick: the caller words an event when it shows it.
#include <cstdint>
#include <string>

#include "arm_can/bus_load.hpp"
#include "arm_can/can_bus.hpp"
#include "arm_can/candump_log.hpp"
#include "arm_loop/loop_clock.hpp"
#include "warning_limiter.hpp"

namespace arm {

// What went over the bus, for the status.
struct CanCounters {
  int64_t frames_sent = 0;
  int64_t frames_received = 0;
  int64_t send_failures = 0;
  int64_t error_frames = 0;
  int64_t malformed_frames = 0;
  int64_t commands_unexpressible = 0;  // refused whole: a field the protocol cannot carry
  int64_t commands_fitted = 0;         // a torque or gain beyond the drive's own range, cut to it
};

// What check() found since its last call. Both went_down and came_up can be set: an interface that went away
// and is back by the time the bridge looks.
struct LinkCheck {
  bool down_error = false;  // a send or receive failed because the interface is down (again, or still)
  bool went_down = false;   // the first such failure since it was last up
  bool came_up = false;     // it is up again; downtime_ns() says for how long it was not
};

class CanLink {
 public:
  CanLink(can::CanBus& bus, can::CandumpLog* log, const LoopClock& clock, std::string interface, double bitrate_bps);

  bool send(const can::CanFrame& frame, int64_t now_ns);  // false when the interface refused it
  // Takes one waiting frame, counted and logged. received_ns: when it arrived (the kernel's stamp), or now_ns when
  // the bus did not stamp it: a frame is never taken as received later than the wake-up that found it.
  bool receive(can::CanFrame& frame, int64_t& received_ns, int64_t now_ns);
  LinkCheck check(int64_t now_ns);

  // An error frame from the controller: counted and kept for the status; logged unless it is a bus-off (the
  // caller faults on that).
  void errorFrame(const can::CanFrame& frame, int64_t now_ns);
  void malformedFrame(const can::CanFrame& frame, int node_id, int64_t now_ns);
  void countUnexpressible() { ++counters_.commands_unexpressible; }
  void countFitted() { ++counters_.commands_fitted; }

  bool down() const { return down_; }
  int downError() const { return down_error_; }           // the errno that took it down
  int64_t downtimeNs() const { return downtime_ns_; }     // of the last outage, once it came up
  const std::string& interface() const { return interface_; }
  const CanCounters& counters() const { return counters_; }
  // The last error frame in words, made when the status asks for it, once a new one came: not for every frame of
  // a flood on the tick. "" before any.
  const std::string& lastErrorFrame();
  double load(int64_t now_ns) { return load_.load(now_ns); }
  int fd() const { return bus_.fd(); }
  can::CandumpLog* log() const { return log_; }

 private:
  can::CanBus& bus_;
  can::CandumpLog* log_;
  const LoopClock& clock_;
  std::string interface_;
  can::BusLoadMeter load_;
  CanCounters counters_;
  can::CanFrame last_error_frame_{};
  bool error_frame_unworded_ = false;  // a new one came since last_error_words_ were made
  std::string last_error_words_;
  int64_t last_received_ns_ = 0;  // frames come in order: no frame is taken as received before the one before it
  bool down_ = false;
  int down_error_ = 0;
  int64_t down_since_ns_ = 0;
  int64_t downtime_ns_ = 0;
  // One limit per kind of warning, each with its own count: a flood of one does not hide the others.
  WarningLimiter queue_full_warnings_;
  WarningLimiter error_frame_warnings_;
  WarningLimiter malformed_warnings_;
};

}  // namespace arm
