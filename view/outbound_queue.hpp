#pragma once
// What waits to be written to one browser. Frames are snapshots, so a newer one replaces one still waiting: a
// slow browser skips frames and never holds more than one. Replies answer that browser's own requests and are
// kept in order, up to the capacity; past it the oldest waiting message goes. Nothing here grows without bound.
#include <cstddef>
#include <cstdint>
#include <deque>
#include <memory>
#include <string>

namespace arm::view {

using OutboundMessage = std::shared_ptr<const std::string>;  // one frame, shared by every browser

class OutboundQueue {
 public:
  explicit OutboundQueue(size_t capacity = 8) : capacity_(capacity < 2 ? 2 : capacity) {}

  void pushFrame(OutboundMessage frame);
  void pushReply(OutboundMessage reply);
  // The next message to write, or null when none waits.
  OutboundMessage pop();

  size_t size() const { return waiting_.size(); }
  size_t capacity() const { return capacity_; }
  int64_t framesDropped() const { return frames_dropped_; }
  int64_t repliesDropped() const { return replies_dropped_; }

 private:
  struct Entry {
    OutboundMessage message;
    bool frame;
  };
  void makeRoom();

  size_t capacity_;
  std::deque<Entry> waiting_;
  int64_t frames_dropped_ = 0;
  int64_t replies_dropped_ = 0;
};

}  // namespace arm::view
