#pragma once
// Two CAN endpoints joined back to back through fixed rings: what one sends, the other receives, and
// nothing allocates (tests/can/fake_can_bus.hpp records frames in growing containers, which a test that
// counts allocations cannot use). A full ring refuses the frame, as a full SocketCAN queue would.
#include <array>
#include <cerrno>
#include <cstddef>

#include "arm_can/can_bus.hpp"
#include "arm_can/can_frame.hpp"

namespace arm::can::testing {

class FrameRing {
 public:
  bool push(const CanFrame& frame) {
    if (size_ == kCapacity) return false;
    frames_[(head_ + size_) % kCapacity] = frame;
    ++size_;
    return true;
  }
  bool pop(CanFrame& frame) {
    if (size_ == 0) return false;
    frame = frames_[head_];
    head_ = (head_ + 1) % kCapacity;
    --size_;
    return true;
  }

 private:
  static constexpr std::size_t kCapacity = 512;
  std::array<CanFrame, kCapacity> frames_{};
  std::size_t head_ = 0;
  std::size_t size_ = 0;
};

class RingCanEndpoint final : public CanBus {
 public:
  RingCanEndpoint(FrameRing& rx, FrameRing& tx) : rx_(rx), tx_(tx) {}
  bool send(const CanFrame& frame) override {
    if (!link_down_ && tx_.push(frame)) return true;
    error_ = link_down_ ? ENETDOWN : ENOBUFS;
    return false;
  }
  bool receive(CanFrame& frame) override { return rx_.pop(frame); }
  int fd() const override { return -1; }
  int takeError() override {
    const int e = error_;
    error_ = 0;
    return e;
  }
  bool linkUp() const override { return !link_down_; }
  // The interface down (`ip link set vcan0 down`): every send fails with ENETDOWN until it is up again.
  void setLinkDown(bool down) { link_down_ = down; }

 private:
  int error_ = 0;
  bool link_down_ = false;
  FrameRing& rx_;
  FrameRing& tx_;
};

struct RingCanPair {
  FrameRing a_to_b;
  FrameRing b_to_a;
  RingCanEndpoint a{b_to_a, a_to_b};
  RingCanEndpoint b{a_to_b, b_to_a};
  RingCanEndpoint& bridge = a;  // the names tests/can/bridge_chain.hpp expects
  RingCanEndpoint& drives = b;
};

}  // namespace arm::can::testing
