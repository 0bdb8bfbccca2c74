// armctl bench: runs the stages asked for (bench_stages.hpp) in one go, then reports them side by side.
#include "bench_command.hpp"

#include <CLI/CLI.hpp>

#include <stdlib.h>

#include <algorithm>
#include <filesystem>
#include <stdexcept>
#include <vector>

#include "arm_loop/realtime.hpp"
#include "bench_load.hpp"
#include "bench_report.hpp"
#include "bench_stages.hpp"
#include "lcm_echo.hpp"

namespace arm::armctl {
namespace {

using bench::StageResult;

StageResult runBridgeStage(const Options& options, const BenchOptions& b, const std::string& dir) {
  if (!b.can.empty()) return bench::runLoop(options, b, dir, true);
  if (b.vm) return bench::runBridgeInVm(options, b, dir);
  return bench::skippedStage("bridge", "needs a CAN interface: --can vcan0 on a machine with vcan, or --vm (qemu)");
}

int runBench(const Options& options, const BenchOptions& b) {
  const SystemConfig config = resolveConfig(options.common);
  char pattern[] = "/tmp/armctl-bench-XXXXXX";
  if (mkdtemp(pattern) == nullptr) throw std::runtime_error("armctl bench: cannot create a temporary directory");
  const std::string dir = pattern;
  auto wanted = [&](const std::string& stage) { return ("," + b.stages + ",").find("," + stage + ",") != std::string::npos; };
  std::vector<StageResult> results;
  if (wanted("baseline")) {
    // With --realtime the pinger runs under SCHED_FIFO like the plant (and the processes it starts inherit it).
    if (config.realtime.wanted()) applyRealtime(config.realtime);
    results.push_back(bench::runBaseline(options, b, config, dir));
  }
  if (wanted("turnaround")) {
    for (StageResult& r : bench::runTurnaround(options, b, dir)) results.push_back(std::move(r));
  }
  if (wanted("lockstep")) results.push_back(bench::runLockstep(options, b, dir));
  if (wanted("batch")) results.push_back(bench::runBatch(options, b, dir));
  {
    const bench::BusyLoad load(b.load);  // beside the loop's stages only; stopped before the next
    if (wanted("loop")) results.push_back(bench::runLoop(options, b, dir, false));
    if (wanted("bridge")) results.push_back(runBridgeStage(options, b, dir));
  }
  if (wanted("arms")) {
    for (StageResult& r : bench::runArms(options, b, dir)) results.push_back(std::move(r));
  }
  bench::printReport(results, b, config.loop.rate_hz, dir);
  // The processes' logs matter only when a stage fails, and then its reason names them.
  const bool logs_named = std::any_of(results.begin(), results.end(), [&](const StageResult& r) {
    return r.skipped.find(dir) != std::string::npos;
  });
  std::error_code ignored;
  if (!logs_named) std::filesystem::remove_all(dir, ignored);
  return 0;
}

}  // namespace

void addBenchCommands(CLI::App& app, BenchOptions& o) {
  o.bench = app.add_subcommand("bench", "Measure the loop against the LCM floor, in one run: raw ping-pong, the "
                                        "controller's turnaround against a bare LCM echo as a third process sees "
                                        "them, lockstep's speed against LCM's back-to-back floor, arm-sim's against memq://'s, plant + "
                                        "controller, and with the bridge (--can or --vm)");
  o.bench->add_option("--duration", o.duration_s, "Seconds per stage (default 10)")->check(CLI::PositiveNumber);
  o.bench->add_flag("--json", o.json, "JSON output with the same figures");
  o.bench->add_flag("--vm", o.vm, "Run stage 3 (plant on CAN + bridge) in the qemu VM (tools/vm/run-in-vm.sh)");
  o.bench->add_option("--can", o.can, "Run stage 3 here on this CAN interface (e.g. vcan0)");
  o.bench->add_option("--stages", o.stages, "Comma-separated subset of baseline,turnaround,lockstep,batch,loop,bridge; "
                      "also arms: several signed arms at once, free-running (not in the default set)");
  o.bench->add_option("--arms", o.arms, "Stage arms: how many arms (default 4)")->check(CLI::Range(1, 16));
  o.bench->add_option("--load", o.load, "N busy processes (spinning, normal scheduling) beside the loop and bridge "
                      "stages, as other work on the machine; stopped after them")->check(CLI::Range(0, 64));
  o.bench->add_option("--bin-dir", o.bin_dir, "Folder of arm-plant, arm-controller, arm-bridge and arm-sim");
  o.echo = app.add_subcommand("lcm-echo", "(bench's floor) a bare LCM echo: republish every message it hears");
  o.echo->group("");  // hidden: only armctl bench starts it
  o.echo->add_option("--listen", o.echo_channels.listen, "The channel it hears (default ARM_BENCH_PING)");
  o.echo->add_option("--answer", o.echo_channels.answer, "The channel it answers on (default ARM_BENCH_PONG)");
  o.echo->add_flag("--event-loop", o.echo_channels.event_loop, "Through the nodes' event loop and LcmBus, not bare");
}

std::optional<int> runBenchCommands(const Options& options, const BenchOptions& b) {
  if (b.bench != nullptr && *b.bench) return runBench(options, b);
  if (b.echo != nullptr && *b.echo) return bench::lcmEcho(options, b.echo_channels);
  return std::nullopt;
}

}  // namespace arm::armctl
