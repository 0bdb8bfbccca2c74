#pragma once
// `armctl lcm-echo`, hidden: armctl bench's floor. A bare LCM echo on the C API, lcm_handle() in a loop and a
// handler that publishes what it got: no event loop, no decoding, nothing of ours between LCM's two calls.
// With --event-loop, the same echo through the nodes' EventLoop and LcmBus: what they add, without a node.
#include <string>

#include "armctl.hpp"

namespace arm::armctl::bench {

inline constexpr const char* kPingChannel = "ARM_BENCH_PING";
inline constexpr const char* kPongChannel = "ARM_BENCH_PONG";

inline constexpr const char* kLoopPongChannel = "ARM_BENCH_LOOP_PONG";

struct EchoChannels {
  std::string listen = kPingChannel;  // what it hears
  std::string answer = kPongChannel;  // where it sends the same bytes back
  bool event_loop = false;            // through the nodes' EventLoop and LcmBus instead: their cost, without a node's work
};

// Republishes every message on `listen` to `answer`, until a signal ends the process.
int lcmEcho(const Options& options, const EchoChannels& channels);

}  // namespace arm::armctl::bench
