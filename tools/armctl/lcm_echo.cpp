#include "lcm_echo.hpp"

#include <lcm/lcm.h>

#include <iostream>

#include "arm_lcm/lcm_bus.hpp"
#include "arm_loop/event_loop.hpp"
#include "arm_loop/realtime.hpp"
#include "arm_loop/signals.hpp"
#include "bench_processes.hpp"

namespace arm::armctl::bench {
namespace {

struct Echo {
  lcm_t* lcm;
  const char* answer;
};

void answer(const lcm_recv_buf_t* rbuf, const char* /*channel*/, void* user) {
  const auto* echo = static_cast<const Echo*>(user);
  lcm_publish(echo->lcm, echo->answer, rbuf->data, rbuf->data_size);
}

// What a node's loop does with a message, and nothing else: poll(), LcmBus, republish.
int loopEcho(const Options& options, const EchoChannels& channels) {
  const StopSignals signals;  // before LCM starts its thread
  const SystemConfig config = resolveConfig(options.common);
  applyRealtime(config.realtime);
  LcmBus bus(benchUrl(options));
  bus.subscribe(channels.listen, [&](const uint8_t* data, size_t size, int64_t) {
    bus.publish(channels.answer, data, size);
  }, LcmBus::Delivery::Each);
  bus.setCatchUpAge(config.loop.catchUpAgeUs());
  const LoopClock clock(systemClock());
  EventLoop loop(clock);
  loop.watch(bus, [&bus](int64_t) { bus.handleReady(); });
  return loop.run(signals.fd());
}

}  // namespace

int lcmEcho(const Options& options, const EchoChannels& channels) {
  if (channels.event_loop) return loopEcho(options, channels);
  applyRealtime(resolveConfig(options.common).realtime);
  const std::string url = benchUrl(options);
  lcm_t* lcm = lcm_create(url.c_str());
  if (lcm == nullptr) {
    std::cerr << "armctl lcm-echo: LCM could not start on " << url << "\n";
    return 1;
  }
  Echo echo{lcm, channels.answer.c_str()};
  lcm_subscribe(lcm, channels.listen.c_str(), &answer, &echo);
  // SIGTERM's default action ends it: the bench stops it that way, and a bare loop has nothing to clean up.
  while (lcm_handle(lcm) == 0) {
  }
  std::cerr << "armctl lcm-echo: lcm_handle failed on " << url << "\n";
  lcm_destroy(lcm);
  return 1;
}

}  // namespace arm::armctl::bench
