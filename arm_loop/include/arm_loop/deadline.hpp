#pragma once
// A staleness deadline: armed at the time a sign of life came (a command, a state), it expires once more than
// its timeout has passed since, and arming it again restarts it. Before it is first armed it never expires:
// what never having heard means is the caller's to decide. Times are the loop clock's ns; nothing here reads
// a clock, so a test drives it with its own.
#include <cstdint>

namespace arm {

class Deadline {
 public:
  explicit constexpr Deadline(int64_t timeout_ns) : timeout_ns_(timeout_ns) {}

  void arm(int64_t now_ns) { armed_at_ns_ = now_ns; }
  void disarm() { armed_at_ns_ = -1; }
  bool armed() const { return armed_at_ns_ >= 0; }
  int64_t armedAtNs() const { return armed_at_ns_; }  // -1 when not armed
  int64_t timeoutNs() const { return timeout_ns_; }

  // Armed, and more than the timeout has passed since (exactly the timeout is not yet stale).
  bool expired(int64_t now_ns) const { return armed() && now_ns - armed_at_ns_ > timeout_ns_; }
  // How long until it expires: 0 at the last instant it has not, negative once it has. Only of an armed one.
  int64_t remaining(int64_t now_ns) const { return timeout_ns_ - (now_ns - armed_at_ns_); }

 private:
  int64_t timeout_ns_;
  int64_t armed_at_ns_ = -1;
};

}  // namespace arm
