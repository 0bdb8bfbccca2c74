#include "lcm_echo.hpp"

#include "arm_runtime/event_loop.hpp"
#include "arm_runtime/lcm_bus.hpp"
#include "arm_runtime/realtime.hpp"
#include "arm_runtime/signals.hpp"
#include "bench_processes.hpp"

namespace arm::armctl::bench {

// The nodes' own event loop, so that the baseline costs what the loop's transport does.
int lcmEcho(const Options& options) {
  StopSignals signals;  // before LCM starts its thread
  applyRealtime(resolveConfig(options.common).realtime);
  LcmBus bus(benchUrl(options));
  bus.subscribe(kPingChannel, [&bus](const uint8_t* data, size_t size, int64_t) { bus.publish(kPongChannel, data, size); });
  const LoopClock clock(systemClock());
  EventLoop loop(clock);
  loop.watch(bus.fileno(), [&bus](int64_t) { bus.handleReady(); });
  return loop.run(signals.fd());
}

}  // namespace arm::armctl::bench
