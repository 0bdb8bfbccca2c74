#pragma once
// A CAN bus behind a small interface: SocketCAN in the processes, an in-process fake in tests.
#include <cstdint>

#include "arm_can/can_frame.hpp"

namespace arm::can {

// A frame whose transport tells nothing of when it arrived.
inline constexpr int64_t kNoReceiveTime = INT64_MIN;

class CanBus {
 public:
  virtual ~CanBus() = default;
  // Queues a frame; false when the interface refused it (full queue, bus down). Never blocks.
  virtual bool send(const CanFrame& frame) = 0;
  // Takes one received frame; false when none is waiting. Never blocks.
  virtual bool receive(CanFrame& frame) = 0;
  // The same, with when the frame arrived, in CLOCK_MONOTONIC nanoseconds (SocketCAN: the kernel's receive
  // stamp; a fake bus: the test's time), or kNoReceiveTime when the transport does not know.
  virtual bool receive(CanFrame& frame, int64_t& received_ns) {
    received_ns = kNoReceiveTime;
    return receive(frame);
  }
  // A descriptor that poll() reports readable when a frame is waiting, or -1.
  virtual int fd() const = 0;
  // The errno of the newest send() or receive() that failed since the last call (ENETDOWN: the interface is
  // down; ENOBUFS or EAGAIN: its transmit queue is full), and forgets it; 0 if none. "No frame waiting" is not
  // an error.
  virtual int takeError() = 0;
  // Whether the interface is up now (up and running, as `ip link` shows it).
  virtual bool linkUp() const = 0;
};

}  // namespace arm::can
