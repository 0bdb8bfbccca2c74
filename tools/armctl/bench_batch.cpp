// armctl bench, stage "batch": arm-sim's speed against the floor that LCM's in-process provider sets for it.
// The floor is a state and a command ping-ponged in this process on memq:// through LCM's C API alone, each sent
// from the handler of the other: what a batch tick is with nodes that cost nothing. memq:// writes its notify
// pipe for every message and reads it back, so that floor is four system calls a tick.
#include <arm/joint_command_t.hpp>
#include <arm/joint_state_t.hpp>
#include <lcm/lcm.h>

#include <chrono>
#include <cmath>
#include <fstream>
#include <memory>
#include <nlohmann/json.hpp>
#include <stdexcept>
#include <string>
#include <vector>

#include "arm_loop/clock.hpp"
#include "arm_subprocess/run_command.hpp"
#include "bench_processes.hpp"
#include "bench_stages.hpp"

namespace arm::armctl::bench {
namespace {

constexpr size_t kScenarioMoves = 8;
constexpr double kDwell_s = 0.25;
constexpr auto kArmSimTimeout = std::chrono::minutes(5);

template <class Message>
std::vector<uint8_t> encoded(const Message& message) {
  std::vector<uint8_t> bytes(static_cast<size_t>(message.getEncodedSize()));
  if (message.encode(bytes.data(), 0, static_cast<int>(bytes.size())) != static_cast<int>(bytes.size())) {
    throw std::logic_error("armctl bench: a message of the floor did not encode");
  }
  return bytes;
}

struct MemqPingPong {
  lcm_t* lcm = nullptr;
  std::vector<uint8_t> state, command;
  int64_t ticks = 0;
};

void stateArrived(const lcm_recv_buf_t* /*rbuf*/, const char* /*channel*/, void* user) {
  auto* p = static_cast<MemqPingPong*>(user);
  lcm_publish(p->lcm, "BENCH_COMMAND", p->command.data(), static_cast<unsigned int>(p->command.size()));
}

void commandArrived(const lcm_recv_buf_t* /*rbuf*/, const char* /*channel*/, void* user) {
  auto* p = static_cast<MemqPingPong*>(user);
  ++p->ticks;
  lcm_publish(p->lcm, "BENCH_STATE", p->state.data(), static_cast<unsigned int>(p->state.size()));
}

struct Rate {
  int64_t ticks = 0;
  double wall_s = 0;
};

// `ticks` exchanges of a state and a command the size of the arm's, one lcm_handle() per message.
Rate memqFloor(int64_t ticks) {
  std::unique_ptr<lcm_t, void (*)(lcm_t*)> lcm(lcm_create("memq://"), lcm_destroy);
  if (!lcm) throw std::runtime_error("armctl bench: LCM could not start on memq://");
  arm::joint_command_t command{};
  command.num_joints = kNumJoints;
  for (auto* field : {&command.torque, &command.position_ref, &command.velocity_ref, &command.stiffness, &command.damping}) {
    field->assign(kNumJoints, 0.4);
  }
  MemqPingPong p{lcm.get(), encoded(benchState()), encoded(command)};
  if (lcm_subscribe(lcm.get(), "BENCH_STATE", &stateArrived, &p) == nullptr ||
      lcm_subscribe(lcm.get(), "BENCH_COMMAND", &commandArrived, &p) == nullptr) {
    throw std::runtime_error("armctl bench: LCM could not subscribe on memq://");
  }
  const int64_t start = monotonicNs();
  lcm_publish(lcm.get(), "BENCH_STATE", p.state.data(), static_cast<unsigned int>(p.state.size()));
  // memq's pipe holds a byte whenever a message waits, and one always does: lcm_handle() never blocks here.
  while (p.ticks < ticks) {
    if (lcm_handle(lcm.get()) != 0) throw std::runtime_error("armctl bench: lcm_handle() failed on memq://");
  }
  return {p.ticks, static_cast<double>(monotonicNs() - start) * 1e-9};
}

// The bench's poses, each held a moment: the same moves the loop stage makes, in simulated time.
std::string writeScenario(const std::string& dir) {
  const std::string path = dir + "/batch-scenario.toml";
  std::ofstream out(path);
  for (size_t i = 0; i < kScenarioMoves; ++i) {
    const arm::pose_target_t t = benchTarget(i);
    out << "[[move]]\npose = [" << t.x << ", " << t.y << ", " << t.alpha * 180.0 / M_PI << "]\ndwell_s = " << kDwell_s
        << "\n";
  }
  if (!out) throw std::runtime_error("armctl bench: cannot write " + path);
  return path;
}

// arm-sim's --json report: the last line that opens an object at its first column, to the last closing brace
// (its log lines share the output). A discarded value when there is none.
nlohmann::json reportIn(const std::string& output) {
  const size_t line = output.rfind("\n{");
  const size_t begin = line != std::string::npos ? line + 1 : output.rfind('{', 0) == 0 ? 0 : std::string::npos;
  const size_t end = output.rfind('}');
  if (begin == std::string::npos || end == std::string::npos || end < begin) return nlohmann::json::value_t::discarded;
  return nlohmann::json::parse(output.substr(begin, end - begin + 1), nullptr, false);
}

// One arm-sim run: its ticks and its own wall time (without the process's start), from its --json report.
Rate runArmSim(const std::vector<std::string>& argv, const std::string& log_path) {
  const RunResult run = runCommand(argv, kArmSimTimeout, log_path);
  const nlohmann::json report = reportIn(run.output);
  auto fail = [&](const std::string& why) {
    return std::runtime_error("arm-sim " + why + " (exit status " + std::to_string(run.exit_status) + "); see " +
                              log_path);
  };
  if (run.exit_status == -1) throw fail("did not finish within 5 minutes");
  if (!report.is_object() || !report.contains("ticks") || !report.contains("wall_s")) throw fail("gave no JSON report");
  if (report.value("as_expected", size_t{0}) != kScenarioMoves) throw fail("did not run the bench's moves as expected");
  if (run.exit_status != 0) throw fail("failed");
  return {report.at("ticks").get<int64_t>(), report.at("wall_s").get<double>()};
}

}  // namespace

StageResult runBatch(const Options& options, const BenchOptions& bench, const std::string& dir) try {
  StageResult r;
  r.name = "batch";
  std::vector<std::string> argv{findBinary("arm-sim", "sim", bench.bin_dir), writeScenario(dir), "--json", "--log",
                                dir + "/batch.lcmlog"};
  for (const std::string& arg : nodeArgs(options, "memq://")) argv.push_back(arg);
  // Turn about, arm-sim then the floor for as many ticks, so that both see the machine's same moments.
  Rate sim, floor;
  const int64_t end = monotonicNs() + static_cast<int64_t>(bench.duration_s * 1e9);
  do {
    const Rate run = runArmSim(argv, dir + "/batch-arm-sim.log");
    const Rate base = memqFloor(run.ticks);
    sim.ticks += run.ticks;
    sim.wall_s += run.wall_s;
    floor.ticks += base.ticks;
    floor.wall_s += base.wall_s;
  } while (monotonicNs() < end);
  r.sim_ticks_per_s = static_cast<double>(sim.ticks) / sim.wall_s;
  r.memq_floor_ticks_per_s = static_cast<double>(floor.ticks) / floor.wall_s;
  return r;
} catch (const std::exception& e) {
  return skippedStage("batch", e.what());  // the other stages still report
}

}  // namespace arm::armctl::bench
