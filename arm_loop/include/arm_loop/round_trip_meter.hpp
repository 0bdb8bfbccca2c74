#pragma once
// The loop's round trip, as the process that publishes ARM_STATE sees it: from publishing the state with
// seq N to receiving the ARM_COMMAND whose state_seq is N. Each state is classified when the next one goes
// out: on time (answered within late_fraction of the period), late (answered after that) or missed (not
// answered at all). Counting starts with the first answer, so a loop waiting for its controller counts
// nothing. Pure logic on the caller's monotonic clock; no allocation.
#include <cstdint>

#include "arm_loop/latency_histogram.hpp"

namespace arm {

class RoundTripMeter {
 public:
  explicit RoundTripMeter(int64_t period_ns, double late_fraction = 0.2)
      : late_ns_(static_cast<int64_t>(static_cast<double>(period_ns) * late_fraction)) {}

  // A state goes out. A repeat of the newest seq (a lockstep resend) keeps the first publish time.
  void statePublished(int64_t seq, int64_t now_ns) {
    if (seq == seq_) return;
    classifyPending();
    seq_ = seq;
    published_ns_ = now_ns;
    answered_ = false;
  }

  // A command answering state_seq arrived. Only the first answer to the newest state is timed.
  void commandArrived(int64_t state_seq, int64_t now_ns) {
    if (state_seq != seq_ || answered_ || seq_ < 0) return;
    answered_ = true;
    counting_ = true;
    round_trip_ns_ = now_ns - published_ns_;
    histogram_.record(round_trip_ns_);
  }

  const LatencyHistogram& histogram() const { return histogram_; }
  int64_t onTime() const { return on_time_; }
  int64_t late() const { return late_; }
  int64_t missed() const { return missed_; }

 private:
  void classifyPending() {
    if (!counting_ || seq_ < 0) return;
    if (!answered_) {
      ++missed_;
    } else if (round_trip_ns_ > late_ns_) {
      ++late_;
    } else {
      ++on_time_;
    }
  }

  int64_t late_ns_;
  int64_t seq_ = -1;
  int64_t published_ns_ = 0;
  int64_t round_trip_ns_ = 0;
  bool answered_ = false;
  bool counting_ = false;
  int64_t on_time_ = 0;
  int64_t late_ = 0;
  int64_t missed_ = 0;
  LatencyHistogram histogram_;
};

}  // namespace arm
