#pragma once
// Puts the real-time figures into a status message (no allocation) and into the exit summary line.
#include <string>

#include "arm_loop/latency_histogram.hpp"
#include "arm_loop/round_trip_meter.hpp"

namespace arm {

inline double toUs(int64_t ns) { return static_cast<double>(ns) * 1e-3; }

// Fills round_trip_* and ticks_* of plant_status_t or bridge_status_t.
template <class Status>
void reportRoundTrip(Status& status, const RoundTripMeter& meter) {
  const LatencyHistogram& h = meter.histogram();
  status.round_trip_p50_us = toUs(h.percentile_ns(0.50));
  status.round_trip_p99_us = toUs(h.percentile_ns(0.99));
  status.round_trip_max_us = toUs(h.max_ns());
  status.round_trips = h.count();
  status.ticks_on_time = meter.onTime();
  status.ticks_late = meter.late();
  status.ticks_missed = meter.missed();
}

template <class Status>
void reportWakeupJitter(Status& status, const LatencyHistogram& h) {
  status.wakeup_jitter_p50_us = toUs(h.percentile_ns(0.50));
  status.wakeup_jitter_p99_us = toUs(h.percentile_ns(0.99));
  status.wakeup_jitter_max_us = toUs(h.max_ns());
}

// "p50 85.0 us, p99 410.0 us, max 2100.0 us (n 60000)", for the summary line at exit.
std::string describeLatency(const LatencyHistogram& h);
// "round trip p50 ..., p99 ..., max ... (n ...); 59990 on time, 8 late, 2 missed"
std::string describeRoundTrip(const RoundTripMeter& meter);

}  // namespace arm
