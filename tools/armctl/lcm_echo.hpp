#pragma once
// `armctl lcm-echo`, hidden: the second process of armctl bench's baseline, which sends every ping
// straight back.
#include "armctl.hpp"

namespace arm::armctl::bench {

inline constexpr const char* kPingChannel = "ARM_BENCH_PING";
inline constexpr const char* kPongChannel = "ARM_BENCH_PONG";

// Republishes every ARM_BENCH_PING as ARM_BENCH_PONG until SIGINT or SIGTERM.
int lcmEcho(const Options& options);

}  // namespace arm::armctl::bench
