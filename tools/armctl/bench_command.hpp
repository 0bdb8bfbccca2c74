#pragma once
// armctl bench: the loop's latency against the raw LCM floor, measured in one run on one machine; and the
// hidden `armctl lcm-echo`, the bare LCM echo that the floor is measured with.
#include <optional>
#include <string>

#include "armctl.hpp"
#include "lcm_echo.hpp"

namespace CLI {
class App;  // declared only: CLI11 costs seconds in every file that includes it, and the bench files need none
}  // namespace CLI

namespace arm::armctl {

struct BenchOptions {
  double duration_s = 10.0;   // per stage
  bool json = false;
  bool vm = false;            // stage 3 in the qemu VM (tools/vm/run-in-vm.sh)
  std::string can;            // stage 3 here, on this CAN interface (a machine with vcan0)
  std::string stages = "baseline,turnaround,lockstep,batch,loop,bridge";  // "arms" only when asked for
  int arms = 4;               // stage arms: how many
  int load = 0;               // busy processes beside the stages that run the loop (loop, bridge here)
  std::string bin_dir;        // where arm-plant, arm-controller, arm-bridge are; default: next to armctl
  CLI::App* bench = nullptr;
  CLI::App* echo = nullptr;
  bench::EchoChannels echo_channels;
};

void addBenchCommands(CLI::App& app, BenchOptions& options);
// The exit status when one of the bench commands was given.
std::optional<int> runBenchCommands(const Options& options, const BenchOptions& bench);

}  // namespace arm::armctl
