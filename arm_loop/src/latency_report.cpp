#include "arm_loop/latency_report.hpp"

#include <cstdio>

namespace arm {

std::string describeLatency(const LatencyHistogram& h) {
  char text[160];
  std::snprintf(text, sizeof text, "p50 %.1f us, p99 %.1f us, max %.1f us (n %lld)", toUs(h.percentile_ns(0.50)),
                toUs(h.percentile_ns(0.99)), toUs(h.max_ns()), static_cast<long long>(h.count()));
  return text;
}

std::string describeRoundTrip(const RoundTripMeter& meter) {
  char text[120];
  std::snprintf(text, sizeof text, "; %lld on time, %lld late, %lld missed", static_cast<long long>(meter.onTime()),
                static_cast<long long>(meter.late()), static_cast<long long>(meter.missed()));
  return "round trip " + describeLatency(meter.histogram()) + text;
}

}  // namespace arm
