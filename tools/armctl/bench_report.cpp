#include "bench_report.hpp"

#include <fmt/format.h>
#include <sys/utsname.h>

#include <fstream>
#include <iostream>
#include <nlohmann/json.hpp>
#include <thread>

namespace arm::armctl::bench {
namespace {

using nlohmann::json;

std::string cpuModel() {
  std::ifstream in("/proc/cpuinfo");
  std::string line;
  while (std::getline(in, line)) {
    if (line.rfind("model name", 0) == 0) return line.substr(line.find(':') + 2);
  }
  return "unknown";
}

json machine() {
  utsname u{};
  uname(&u);
  return {{"cpu", cpuModel()}, {"cpus", std::thread::hardware_concurrency()},
          {"kernel", std::string(u.sysname) + " " + u.release}};
}

// One stage's round trip over another's, when both ran; null otherwise.
json ratioOf(const std::vector<StageResult>& results, const std::string& over, const std::string& under) {
  const StageResult* num = nullptr;
  const StageResult* den = nullptr;
  for (const auto& r : results) {
    if (!r.skipped.empty()) continue;
    if (r.name == over) num = &r;
    if (r.name == under) den = &r;
  }
  if (num == nullptr || den == nullptr || den->round_trip_p50_us <= 0 || den->round_trip_p99_us <= 0) return nullptr;
  return {{"p50", num->round_trip_p50_us / den->round_trip_p50_us}, {"p99", num->round_trip_p99_us / den->round_trip_p99_us}};
}

void printRatio(const json& ratio, const char* what, double p50_target, double p99_target) {
  if (ratio.is_null()) return;
  std::cout << fmt::format("{}: p50 {:.2f}x (target <= {}), p99 {:.2f}x (target <= {})\n", what,
                           ratio["p50"].get<double>(), p50_target, ratio["p99"].get<double>(), p99_target);
}

void printTable(const std::vector<StageResult>& results, const json& m, const BenchOptions& b, double rate_hz) {
  std::cout << fmt::format("armctl bench: {} s per stage at {:.0f} Hz on {} ({} CPUs, {}){}\n", b.duration_s, rate_hz,
                           m["cpu"].get<std::string>(), m["cpus"].get<unsigned>(), m["kernel"].get<std::string>(),
                           b.load > 0 ? fmt::format("; {} busy processes beside loop and bridge", b.load) : "");
  std::cout << fmt::format("{:<10} {:>13} {:>9} {:>9} {:>8} {:>6} {:>7} {:>8} {:>21} {:>14}\n", "stage",
                           "round trip p50", "p99", "max", "n", "late", "missed", "overruns", "jitter p50/p99/max",
                           "ctl p50/p99");
  for (const auto& r : results) {
    if (r.skipped.empty() && (r.turnaround || r.name == "lockstep" || r.name == "batch")) continue;
    if (!r.skipped.empty()) {
      std::cout << fmt::format("{:<10} skipped: {}\n", r.name, r.skipped);
      continue;
    }
    std::cout << fmt::format("{:<10} {:>10.1f} us {:>6.1f} us {:>6.0f} us {:>8} {:>6} {:>7} {:>8} {:>6.1f}/{:.1f}/{:.0f} us "
                             "{:>5.1f}/{:.1f} us\n",
                             r.name, r.round_trip_p50_us, r.round_trip_p99_us, r.round_trip_max_us, r.round_trips,
                             r.ticks_late, r.ticks_missed, r.overruns, r.wakeup_jitter_p50_us, r.wakeup_jitter_p99_us,
                             r.wakeup_jitter_max_us, r.handler_p50_us, r.handler_p99_us);
  }
  printRatio(ratioOf(results, "loop", "baseline"), "loop / baseline", 1.3, 2);
  bool header = false;
  for (const auto& r : results) {
    if (!r.turnaround) continue;
    if (!header) std::cout << "turnaround, state seen -> its answer seen, from a third process:\n";
    header = true;
    std::cout << fmt::format("{:<10} {:>10.1f} us {:>6.1f} us {:>6.0f} us {:>8}\n", r.name, r.round_trip_p50_us,
                             r.round_trip_p99_us, r.round_trip_max_us, r.round_trips);
  }
  printRatio(ratioOf(results, "controller", "echo"), "controller / bare LCM echo", 1.1, 1.5);
  for (const auto& r : results) {
    if (r.name != "lockstep" || r.floor_round_trips_per_s <= 0) continue;
    std::cout << fmt::format("lockstep: {:.0f} ticks/s, {:.1f}x real time (target >= 20); LCM's floor, a bare echo back "
                             "to back: {:.0f}/s, {:.1f}x; lockstep at {:.0f} % of the floor\n",
                             r.ticks_per_s, r.ticks_per_s / rate_hz, r.floor_round_trips_per_s,
                             r.floor_round_trips_per_s / rate_hz, 100.0 * r.ticks_per_s / r.floor_round_trips_per_s);
  }
  for (const auto& r : results) {
    if (r.name != "batch" || r.memq_floor_ticks_per_s <= 0) continue;
    std::cout << fmt::format("batch: arm-sim {:.0f} ticks/s, {:.0f}x real time (target >= 500); memq://'s floor, a state "
                             "and a command ping-ponged in one process: {:.0f}/s, {:.0f}x; arm-sim at {:.0f} % of the "
                             "floor\n",
                             r.sim_ticks_per_s, r.sim_ticks_per_s / rate_hz, r.memq_floor_ticks_per_s,
                             r.memq_floor_ticks_per_s / rate_hz, 100.0 * r.sim_ticks_per_s / r.memq_floor_ticks_per_s);
  }
}

}  // namespace

void printReport(const std::vector<StageResult>& results, const BenchOptions& bench, double rate_hz,
                 const std::string& logs_dir) {
  const json m = machine();
  if (!bench.json) {
    printTable(results, m, bench, rate_hz);
    return;
  }
  json stages = json::object();
  for (const auto& r : results) stages[r.name] = toJson(r);
  json out = {{"machine", m}, {"duration_s", bench.duration_s}, {"rate_hz", rate_hz}, {"load", bench.load},
              {"stages", stages}, {"logs", logs_dir}};
  if (const json ratio = ratioOf(results, "loop", "baseline"); !ratio.is_null()) out["loop_over_baseline"] = ratio;
  if (const json ratio = ratioOf(results, "controller", "echo"); !ratio.is_null()) out["controller_over_echo"] = ratio;
  for (const auto& r : results) {
    if (r.name == "batch" && r.memq_floor_ticks_per_s > 0) out["batch_over_memq_floor"] = r.sim_ticks_per_s / r.memq_floor_ticks_per_s;
  }
  std::cout << out.dump(2) << "\n";
}

}  // namespace arm::armctl::bench
