#pragma once
// armctl bench's stages. 1. baseline: raw LCM ping-pong between this process and `armctl lcm-echo`, with a
// message the size of ARM_STATE at the loop rate: the floor the transport sets. 2. turnaround: the free-running
// arm-plant's states answered by arm-controller, and by the bare echo, as this third process sees them. 3. loop:
// the real arm-plant (free running) and arm-controller moving through targets, with the plant's own round-trip
// figures. 4. bridge: the same with arm-plant --can and arm-bridge on a CAN interface, here (--can IFACE) or in
// the qemu VM (--vm). And lockstep: arm-plant --lockstep with arm-controller, against LCM's back-to-back floor.
// And arms: several signed arms on one host at once (--stages arms). And batch: arm-sim against memq://'s floor.
#include <arm/joint_state_t.hpp>
#include <arm/pose_target_t.hpp>

#include <string>
#include <vector>

#include "armctl.hpp"
#include "bench_command.hpp"
#include "bench_stage_result.hpp"

namespace arm::armctl::bench {

// `dir` holds the processes' logs.
StageResult runBaseline(const Options& options, const BenchOptions& bench, const SystemConfig& config,
                        const std::string& dir);
// Stages "echo", "loop_echo" and "controller": their turnaround in the round_trip figures.
std::vector<StageResult> runTurnaround(const Options& options, const BenchOptions& bench, const std::string& dir);
StageResult runLockstep(const Options& options, const BenchOptions& bench, const std::string& dir);
// arm-sim on the bench's moves, in turns with a bare ping-pong on memq:// for as many ticks, for bench.duration_s.
StageResult runBatch(const Options& options, const BenchOptions& bench, const std::string& dir);
StageResult runLoop(const Options& options, const BenchOptions& bench, const std::string& dir, bool with_bridge);
StageResult runBridgeInVm(const Options& options, const BenchOptions& bench, const std::string& dir);
// Stage "arms": bench.arms arms at once, each free-running with its own prefix and key; one result per arm.
std::vector<StageResult> runArms(const Options& options, const BenchOptions& bench, const std::string& dir);

// The message the floors exchange: a joint_state_t of the arm's joints, the size of ARM_STATE.
arm::joint_state_t benchState();
// The poses the stages move the arm through, in turn; utime is now.
arm::pose_target_t benchTarget(size_t index);

}  // namespace arm::armctl::bench
