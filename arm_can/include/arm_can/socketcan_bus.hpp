#pragma once
// A raw SocketCAN socket: non-blocking, with receive filters and error frames enabled, and the kernel's receive
// stamp on every frame (SO_TIMESTAMPNS), handed out on CLOCK_MONOTONIC (receive_time.hpp).
#include <cstdint>
#include <string>
#include <vector>

#include "arm_can/can_bus.hpp"

namespace arm::can {

struct CanFilter {
  uint32_t id = 0;
  uint32_t mask = 0;
};

class SocketCanBus final : public CanBus {
 public:
  // Throws std::runtime_error naming the interface and what to do when it cannot be opened.
  SocketCanBus(const std::string& interface, const std::vector<CanFilter>& filters);
  ~SocketCanBus() override;
  SocketCanBus(const SocketCanBus&) = delete;
  SocketCanBus& operator=(const SocketCanBus&) = delete;

  bool send(const CanFrame& frame) override;
  bool receive(CanFrame& frame) override;
  bool receive(CanFrame& frame, int64_t& received_ns) override;
  int fd() const override { return fd_; }
  int takeError() override;
  bool linkUp() const override;
  bool stamped() const { return stamped_; }  // the kernel agreed to stamp each frame (SO_TIMESTAMPNS)

 private:
  std::string interface_;
  int fd_ = -1;
  int pending_error_ = 0;
  bool stamped_ = false;  // the kernel stamps each frame
};

// An errno value of a CAN socket in words, e.g. "ENETDOWN: Network is down".
std::string describeBusError(int error);

}  // namespace arm::can
