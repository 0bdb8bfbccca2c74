#include "can_link.hpp"

#include <spdlog/spdlog.h>

#include <algorithm>
#include <cerrno>
#include <utility>

#include "arm_can/can_errors.hpp"
#include "arm_can/socketcan_bus.hpp"

namespace arm {
namespace {

constexpr int64_t kLoadWindow_ns = 1'000'000'000;

}  // namespace

CanLink::CanLink(can::CanBus& bus, can::CandumpLog* log, const LoopClock& clock, std::string interface,
                 double bitrate_bps)
    : bus_(bus), log_(log), clock_(clock), interface_(std::move(interface)), load_(bitrate_bps, kLoadWindow_ns) {}

bool CanLink::send(const can::CanFrame& frame, int64_t now_ns) {
  if (!bus_.send(frame)) {
    ++counters_.send_failures;
    return false;
  }
  ++counters_.frames_sent;
  load_.count(frame, now_ns);
  if (log_ != nullptr) log_->write(frame, clock_.utimeAt(now_ns));
  return true;
}

bool CanLink::receive(can::CanFrame& frame, int64_t& received_ns, int64_t now_ns) {
  if (!bus_.receive(frame, received_ns)) return false;
  // Unstamped (no kernel timestamp, or one the wall clock's step made unusable): the wake-up that found it.
  if (received_ns == can::kNoReceiveTime || received_ns > now_ns) received_ns = now_ns;
  // Never before the frame read before it: the socket hands frames over in the order they came, so a stamp that
  // would go back (a wall-clock step while they waited, a preemption between the clock readings, a frame older
  // than a stamp can be carried over, then younger ones) is wrong, and ARM_STATE's utime must not go back.
  received_ns = std::max(received_ns, last_received_ns_);
  last_received_ns_ = received_ns;
  ++counters_.frames_received;
  load_.count(frame, now_ns);
  if (log_ != nullptr) log_->write(frame, clock_.utimeAt(now_ns));
  return true;
}

LinkCheck CanLink::check(int64_t now_ns) {
  LinkCheck out;
  const int error = bus_.takeError();
  if (error == ENETDOWN || error == ENODEV) {
    out.down_error = true;
    down_error_ = error;
    if (!down_) {
      down_ = true;
      down_since_ns_ = now_ns;
      out.went_down = true;
    }
  } else if (error != 0) {
    int64_t suppressed = 0;
    if (queue_full_warnings_.allow(now_ns, suppressed)) {
      spdlog::warn("CAN interface {}: {} (a full transmit queue: is a node acknowledging?; {} more since the last "
                   "warning)", interface_, can::describeBusError(error), suppressed);
    }
  }
  if (down_ && bus_.linkUp()) {
    down_ = false;
    downtime_ns_ = now_ns - down_since_ns_;
    out.came_up = true;
  }
  return out;
}

void CanLink::errorFrame(const can::CanFrame& frame, int64_t now_ns) {
  ++counters_.error_frames;
  last_error_frame_ = frame;  // kept as it came: a flood of them builds no text
  error_frame_unworded_ = true;
  if (can::isBusOff(frame)) return;
  int64_t suppressed = 0;
  if (error_frame_warnings_.allow(now_ns, suppressed)) {
    spdlog::warn("CAN error frame: {} ({} more since the last warning)", can::describeErrorFrame(frame), suppressed);
  }
}

const std::string& CanLink::lastErrorFrame() {
  if (error_frame_unworded_) {
    last_error_words_ = can::describeErrorFrame(last_error_frame_);
    error_frame_unworded_ = false;
  }
  return last_error_words_;
}

void CanLink::malformedFrame(const can::CanFrame& frame, int node_id, int64_t now_ns) {
  ++counters_.malformed_frames;
  int64_t suppressed = 0;
  if (malformed_warnings_.allow(now_ns, suppressed)) {
    spdlog::warn("malformed frame 0x{:03X} (len {}) from node {} ({} more since the last warning)", frame.id,
                 frame.len, node_id, suppressed);
  }
}

}  // namespace arm
