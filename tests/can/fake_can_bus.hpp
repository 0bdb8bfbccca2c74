#pragma once
// An in-process CAN bus for tests. Endpoints are joined like nodes on one real bus: a frame sent by one
// endpoint is received by every OTHER endpoint, in the order it was sent (as SocketCAN does without
// CAN_RAW_RECV_OWN_MSGS). A test can also inject frames into one endpoint (an error frame its controller
// reports, a frame from a node the test plays by hand), make send() fail as with a full transmit queue
// (setDown: ENOBUFS), take one endpoint's interface down as `ip link set vcan0 down` does (setLinkDown:
// ENETDOWN, linkUp() false), and read back everything that went onto the wire. A frame is received with the
// network's time when it was delivered (setTime; kNoReceiveTime until a test sets one), as the kernel stamps it. fd() is -1: tests call receive()/receiveFrames()/onFrame() directly.
#include <cerrno>
#include <cstddef>
#include <deque>
#include <memory>
#include <string>
#include <utility>
#include <vector>

#include "arm_can/can_bus.hpp"
#include "arm_can/can_frame.hpp"

namespace arm::can::testing {

class FakeCanNetwork;

class FakeCanEndpoint final : public CanBus {
 public:
  FakeCanEndpoint(FakeCanNetwork& network, std::string name) : network_(network), name_(std::move(name)) {}

  // Puts the frame on the bus for every other endpoint; false (and nothing on the bus) when the bus or this
  // endpoint is down. Only accepted frames are recorded in sent().
  bool send(const CanFrame& frame) override;

  bool receive(CanFrame& frame) override {
    int64_t received_ns = 0;
    return receive(frame, received_ns);
  }
  bool receive(CanFrame& frame, int64_t& received_ns) override {
    if (rx_.empty()) return false;
    frame = rx_.front().frame;
    received_ns = rx_.front().received_ns;
    rx_.pop_front();
    return true;
  }

  int fd() const override { return -1; }
  int takeError() override {
    const int error = error_;
    error_ = 0;
    return error;
  }
  bool linkUp() const override { return !link_down_; }

  // A frame this endpoint receives as if it came from the bus (or, with frame.error, from its own controller).
  inline void inject(const CanFrame& frame);
  // While down, send() refuses every frame as with a full transmit queue (ENOBUFS).
  void setDown(bool down) { down_ = down; }
  // The interface down or up again: while down, send() fails with ENETDOWN, nothing is received and linkUp() is
  // false; going down also makes the next receive() report ENETDOWN, as the kernel does.
  void setLinkDown(bool down) {
    if (down && !link_down_) error_ = ENETDOWN;
    link_down_ = down;
  }

  const std::string& name() const { return name_; }
  const std::vector<CanFrame>& sent() const { return sent_; }
  // The frames sent since the last call (or since construction), and forgets them.
  std::vector<CanFrame> takeSent() {
    std::vector<CanFrame> out = std::move(sent_);
    sent_.clear();
    return out;
  }
  void clearSent() { sent_.clear(); }
  std::size_t refused() const { return refused_; }
  std::size_t pending() const { return rx_.size(); }
  void clearPending() { rx_.clear(); }

 private:
  friend class FakeCanNetwork;
  struct Received {
    CanFrame frame;
    int64_t received_ns;
  };
  inline void deliver(const CanFrame& frame);

  FakeCanNetwork& network_;
  std::string name_;
  std::deque<Received> rx_;
  std::vector<CanFrame> sent_;
  std::size_t refused_ = 0;
  int error_ = 0;
  bool down_ = false;
  bool link_down_ = false;
};

class FakeCanNetwork {
 public:
  FakeCanNetwork() = default;
  FakeCanNetwork(const FakeCanNetwork&) = delete;
  FakeCanNetwork& operator=(const FakeCanNetwork&) = delete;

  // The returned reference stays valid for the network's lifetime.
  FakeCanEndpoint& addEndpoint(const std::string& name = "") {
    endpoints_.push_back(std::make_unique<FakeCanEndpoint>(*this, name));
    return *endpoints_.back();
  }

  // The time every frame delivered from now on is received at (CLOCK_MONOTONIC ns, the nodes' clock).
  void setTime(int64_t now_ns) { now_ns_ = now_ns; }
  int64_t time() const { return now_ns_; }

  // The whole bus down (every send() fails) or up again.
  void setDown(bool down) { down_ = down; }
  bool down() const { return down_; }

  // A frame every endpoint receives, e.g. an error frame that all controllers on the bus report.
  void injectToAll(const CanFrame& frame) {
    for (auto& endpoint : endpoints_) endpoint->inject(frame);
  }

  // Every frame that went onto the wire, from any endpoint, in order.
  const std::vector<CanFrame>& wire() const { return wire_; }
  void clearWire() { wire_.clear(); }

 private:
  friend class FakeCanEndpoint;
  bool transmit(const FakeCanEndpoint& from, const CanFrame& frame) {
    if (down_) return false;
    wire_.push_back(frame);
    for (auto& endpoint : endpoints_) {
      if (endpoint.get() != &from) endpoint->deliver(frame);
    }
    return true;
  }

  std::vector<std::unique_ptr<FakeCanEndpoint>> endpoints_;
  std::vector<CanFrame> wire_;
  bool down_ = false;
  int64_t now_ns_ = kNoReceiveTime;
};

inline void FakeCanEndpoint::inject(const CanFrame& frame) { rx_.push_back({frame, network_.time()}); }

inline void FakeCanEndpoint::deliver(const CanFrame& frame) {
  if (!link_down_) rx_.push_back({frame, network_.time()});
}

inline bool FakeCanEndpoint::send(const CanFrame& frame) {
  if (link_down_ || down_ || !network_.transmit(*this, frame)) {
    error_ = link_down_ ? ENETDOWN : ENOBUFS;
    ++refused_;
    return false;
  }
  sent_.push_back(frame);
  return true;
}

}  // namespace arm::can::testing
