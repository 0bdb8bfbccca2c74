#include "lcm_echo.hpp"

#include <poll.h>

#include <cerrno>

#include "arm_runtime/lcm_bus.hpp"
#include "arm_runtime/realtime.hpp"
#include "arm_runtime/signals.hpp"
#include "bench_processes.hpp"

namespace arm::armctl::bench {

// From the same kind of poll() loop as the nodes, so that the baseline costs what the loop's transport does.
int lcmEcho(const Options& options) {
  StopSignals signals;  // before LCM starts its thread
  applyRealtime(resolveConfig(options.common).realtime);
  LcmBus bus(benchUrl(options));
  bus.subscribe(kPingChannel, [&bus](const uint8_t* data, size_t size, int64_t) { bus.publish(kPongChannel, data, size); });
  pollfd fds[2] = {{signals.fd(), POLLIN, 0}, {bus.fileno(), POLLIN, 0}};
  while (true) {
    if (poll(fds, 2, -1) < 0) {
      if (errno == EINTR) continue;
      return 1;
    }
    if (fds[0].revents != 0) return 0;
    if (fds[1].revents != 0) bus.handleReady();
  }
}

}  // namespace arm::armctl::bench
