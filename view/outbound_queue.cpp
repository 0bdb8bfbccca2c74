#include "outbound_queue.hpp"

#include <algorithm>
#include <utility>

namespace arm::view {

void OutboundQueue::pushFrame(OutboundMessage frame) {
  const auto waiting = std::find_if(waiting_.begin(), waiting_.end(), [](const Entry& e) { return e.frame; });
  if (waiting != waiting_.end()) {
    waiting->message = std::move(frame);  // in the older one's place: replies before it stay before it
    ++frames_dropped_;
    return;
  }
  makeRoom();
  waiting_.push_back({std::move(frame), true});
}

void OutboundQueue::pushReply(OutboundMessage reply) {
  makeRoom();
  waiting_.push_back({std::move(reply), false});
}

OutboundMessage OutboundQueue::pop() {
  if (waiting_.empty()) return nullptr;
  OutboundMessage next = std::move(waiting_.front().message);
  waiting_.pop_front();
  return next;
}

void OutboundQueue::makeRoom() {
  if (waiting_.size() < capacity_) return;
  (waiting_.front().frame ? frames_dropped_ : replies_dropped_) += 1;
  waiting_.pop_front();
}

}  // namespace arm::view
