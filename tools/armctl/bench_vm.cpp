// armctl bench, stage 3 in the qemu VM, where vcan0 is real: the guest runs
// `armctl bench --stages bridge --can vcan0 --json` and the host reads the stage from its JSON.
#include <unistd.h>

#include <chrono>
#include <cstdlib>
#include <fstream>
#include <nlohmann/json.hpp>

#include "arm_subprocess/run_command.hpp"
#include "bench_processes.hpp"
#include "bench_stages.hpp"

namespace arm::armctl::bench {
namespace {

// Software emulation stalls processes for tens of milliseconds: the watchdogs get ten times their defaults,
// as in tests/vm/can_chain_guest.sh, so that a stall is measured instead of ending the run.
void writeGuestScript(const std::string& path, const Options& options, const BenchOptions& bench) {
  std::ofstream out(path);
  out << "#!/bin/sh\n# armctl bench's stage 3, inside the VM where vcan0 is real\n"
      << "armctl bench --stages bridge --can vcan0 --json --duration " << bench.duration_s
      << (options.common.realtime ? " --realtime" : "")
      << " --set plant.can.watchdog_timeout_ms=1000 --set bridge.encoder_timeout_ms=500"
         " --set bridge.heartbeat_timeout_ms=1500 --set bridge.command_timeout_ms=200"
         " --set bridge.idle_timeout_ms=1000 > /out/bench.json\n";
}

}  // namespace

StageResult runBridgeInVm(const Options& options, const BenchOptions& bench, const std::string& dir) {
  const char* script = std::getenv("ARM_RUN_IN_VM");
  const std::string run_in_vm = script != nullptr ? script : ARM_RUN_IN_VM_DEFAULT;
  if (access(run_in_vm.c_str(), X_OK) != 0) {
    return skippedStage("bridge", "no VM harness at " + run_in_vm + " (set ARM_RUN_IN_VM to tools/vm/run-in-vm.sh)");
  }
  const std::string guest = dir + "/bench_guest.sh";
  writeGuestScript(guest, options, bench);
  const int vm_timeout_s = static_cast<int>(bench.duration_s) + 240;
  std::vector<std::string> command{run_in_vm, "--quiet", "--timeout", std::to_string(vm_timeout_s), "--out", dir + "/vm"};
  for (const auto& [name, folder] : {std::pair{"arm-plant", "plant"}, {"arm-bridge", "bridge"},
                                     {"arm-controller", "controller"}}) {
    command.insert(command.end(), {"--bin", findBinary(name, folder, bench.bin_dir)});
  }
  command.insert(command.end(), {"--bin", selfPath(), guest});
  // The harness stops the VM at its own timeout; this one only guards against the harness hanging.
  const auto harness_timeout = std::chrono::seconds(vm_timeout_s + 60);
  if (runCommand(command, harness_timeout, dir + "/vm.log").exit_status != 0) {
    return skippedStage("bridge", "the VM run failed (see " + dir + "/vm.log and " + dir + "/vm/console.log)");
  }
  std::ifstream in(dir + "/vm/bench.json");
  const nlohmann::json result = nlohmann::json::parse(in);
  return stageFromJson("bridge", result.at("stages").at("bridge"));
}

}  // namespace arm::armctl::bench
