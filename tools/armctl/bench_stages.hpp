#pragma once
// armctl bench's three stages. 1. baseline: raw LCM ping-pong between this process and `armctl lcm-echo`, with
// a message the size of ARM_STATE at the loop rate: the floor the transport sets. 2. loop: the real arm-plant
// (free running) and arm-controller moving through targets, with the plant's own round-trip figures. 3. bridge:
// the same with arm-plant --can and arm-bridge on a CAN interface, here (--can IFACE) or in the qemu VM (--vm).
#include <string>

#include "armctl.hpp"
#include "bench_command.hpp"
#include "bench_stage_result.hpp"

namespace arm::armctl::bench {

// `dir` holds the processes' logs.
StageResult runBaseline(const Options& options, const BenchOptions& bench, const SystemConfig& config,
                        const std::string& dir);
StageResult runLoop(const Options& options, const BenchOptions& bench, const std::string& dir, bool with_bridge);
StageResult runBridgeInVm(const Options& options, const BenchOptions& bench, const std::string& dir);

}  // namespace arm::armctl::bench
