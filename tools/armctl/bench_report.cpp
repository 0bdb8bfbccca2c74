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

// The loop's round trip over the baseline's, when both ran; null otherwise.
json loopOverBaseline(const std::vector<StageResult>& results) {
  const StageResult* base = nullptr;
  const StageResult* loop = nullptr;
  for (const auto& r : results) {
    if (r.name == "baseline") base = &r;
    if (r.name == "loop") loop = &r;
  }
  if (base == nullptr || loop == nullptr || base->round_trip_p50_us <= 0 || base->round_trip_p99_us <= 0) return nullptr;
  return {{"p50", loop->round_trip_p50_us / base->round_trip_p50_us}, {"p99", loop->round_trip_p99_us / base->round_trip_p99_us}};
}

void printTable(const std::vector<StageResult>& results, const json& ratio, const json& m, const BenchOptions& b,
                double rate_hz) {
  std::cout << fmt::format("armctl bench: {} s per stage at {:.0f} Hz on {} ({} CPUs, {})\n", b.duration_s, rate_hz,
                           m["cpu"].get<std::string>(), m["cpus"].get<unsigned>(), m["kernel"].get<std::string>());
  std::cout << fmt::format("{:<10} {:>13} {:>9} {:>9} {:>8} {:>6} {:>7} {:>21} {:>14}\n", "stage", "round trip p50",
                           "p99", "max", "n", "late", "missed", "jitter p50/p99/max", "ctl p50/p99");
  for (const auto& r : results) {
    if (!r.skipped.empty()) {
      std::cout << fmt::format("{:<10} skipped: {}\n", r.name, r.skipped);
      continue;
    }
    std::cout << fmt::format("{:<10} {:>10.1f} us {:>6.1f} us {:>6.0f} us {:>8} {:>6} {:>7} {:>6.1f}/{:.1f}/{:.0f} us {:>5.1f}/{:.1f} us\n",
                             r.name, r.round_trip_p50_us, r.round_trip_p99_us, r.round_trip_max_us, r.round_trips, r.ticks_late, r.ticks_missed,
                             r.wakeup_jitter_p50_us, r.wakeup_jitter_p99_us, r.wakeup_jitter_max_us, r.handler_p50_us, r.handler_p99_us);
  }
  if (!ratio.is_null()) {
    std::cout << fmt::format("loop / baseline: p50 {:.2f}x (target <= 1.3), p99 {:.2f}x (target <= 2)\n",
                             ratio["p50"].get<double>(), ratio["p99"].get<double>());
  }
}

}  // namespace

void printReport(const std::vector<StageResult>& results, const BenchOptions& bench, double rate_hz,
                 const std::string& logs_dir) {
  const json ratio = loopOverBaseline(results);
  const json m = machine();
  if (!bench.json) {
    printTable(results, ratio, m, bench, rate_hz);
    return;
  }
  json stages = json::object();
  for (const auto& r : results) stages[r.name] = toJson(r);
  json out = {{"machine", m}, {"duration_s", bench.duration_s}, {"rate_hz", rate_hz}, {"stages", stages},
              {"logs", logs_dir}};
  if (!ratio.is_null()) out["loop_over_baseline"] = ratio;
  std::cout << out.dump(2) << "\n";
}

}  // namespace arm::armctl::bench
