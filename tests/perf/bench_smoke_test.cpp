// armctl bench --duration 2 --json runs all its stages it can here and reports every figure. Only the shape and
// the consistency of the figures are checked (counts, p50 <= p99 <= max), never their size: timing depends on
// the machine.
#include <gtest/gtest.h>

#include <chrono>
#include <nlohmann/json.hpp>
#include <string>
#include <vector>

#include "arm_system.hpp"
#include "arm_subprocess/run_command.hpp"
#include "test_directory.hpp"

namespace arm::test {
namespace {

void expectSaneStage(const nlohmann::json& stage, const std::string& name) {
  SCOPED_TRACE(name);
  for (const char* key : {"round_trip_p50_us", "round_trip_p99_us", "round_trip_max_us", "round_trips",
                          "ticks_on_time", "ticks_late", "ticks_missed", "wakeup_jitter_p50_us",
                          "wakeup_jitter_p99_us", "wakeup_jitter_max_us"}) {
    ASSERT_TRUE(stage.contains(key)) << key << " missing in " << stage.dump();
  }
  EXPECT_GT(stage["round_trips"].get<int64_t>(), 100);
  EXPECT_GT(stage["round_trip_p50_us"].get<double>(), 0.0);
  EXPECT_LE(stage["round_trip_p50_us"].get<double>(), stage["round_trip_p99_us"].get<double>());
  EXPECT_LE(stage["round_trip_p99_us"].get<double>(), stage["round_trip_max_us"].get<double>());
  EXPECT_LE(stage["wakeup_jitter_p50_us"].get<double>(), stage["wakeup_jitter_p99_us"].get<double>());
  EXPECT_LE(stage["wakeup_jitter_p99_us"].get<double>(), stage["wakeup_jitter_max_us"].get<double>());
  // Every timed state was classified, bar the last one still open when the figures were taken.
  const int64_t classified = stage["ticks_on_time"].get<int64_t>() + stage["ticks_late"].get<int64_t>();
  EXPECT_GE(classified, stage["round_trips"].get<int64_t>() - 2);
  EXPECT_LE(classified, stage["round_trips"].get<int64_t>());
}

// Runs `armctl bench ARGS --json` on its own port and returns its report; null (and a failure) when it failed.
nlohmann::json benchReport(const std::vector<std::string>& args, int port, const std::string& name) {
  std::vector<std::string> argv{ARM_ARMCTL_BIN, "bench"};
  argv.insert(argv.end(), args.begin(), args.end());
  argv.insert(argv.end(), {"--json", "--lcm-url", privateLcmUrl(port)});
  const RunResult r = runCommand(argv, std::chrono::seconds(120), testDirectory(name) + "/armctl.log");
  EXPECT_EQ(r.exit_status, 0) << r.output;
  const auto begin = r.output.find('{');
  if (r.exit_status != 0 || begin == std::string::npos) return nullptr;
  return nlohmann::json::parse(r.output.substr(begin, r.output.rfind('}') - begin + 1));
}

TEST(Bench, JsonHasEveryStageAndConsistentFigures) {
  const nlohmann::json j = benchReport({"--duration", "2"}, 7895, "bench_smoke");
  ASSERT_FALSE(j.is_null());
  ASSERT_TRUE(j.contains("machine"));
  EXPECT_FALSE(j["machine"]["cpu"].get<std::string>().empty());
  EXPECT_EQ(j["duration_s"].get<double>(), 2.0);
  EXPECT_EQ(j["rate_hz"].get<double>(), 1000.0);
  expectSaneStage(j["stages"]["baseline"], "baseline");
  expectSaneStage(j["stages"]["loop"], "loop");
  EXPECT_GE(j["stages"]["loop"]["targets_accepted"].get<int64_t>(), 1);
  EXPECT_GT(j["stages"]["loop"]["controller_handler_p50_us"].get<double>(), 0.0);
  // No CAN here and no --vm: stage 3 says why it did not run.
  EXPECT_NE(j["stages"]["bridge"]["skipped"].get<std::string>().find("--vm"), std::string::npos);
  // The turnaround, seen from armctl as the third process: the controller's, the bare echo's and the echo's
  // through the nodes' loop, each over hundreds of states, and the controller's over the bare echo's.
  for (const char* name : {"echo", "loop_echo", "controller"}) {
    SCOPED_TRACE(name);
    const auto& t = j["stages"][name];
    EXPECT_GT(t["round_trips"].get<int64_t>(), 100);
    EXPECT_GT(t["round_trip_p50_us"].get<double>(), 0.0);
    EXPECT_LE(t["round_trip_p50_us"].get<double>(), t["round_trip_p99_us"].get<double>());
    EXPECT_LE(t["round_trip_p99_us"].get<double>(), t["round_trip_max_us"].get<double>());
  }
  EXPECT_NEAR(j["controller_over_echo"]["p50"].get<double>(),
              j["stages"]["controller"]["round_trip_p50_us"].get<double>() /
                  j["stages"]["echo"]["round_trip_p50_us"].get<double>(), 1e-9);
  // Lockstep through LCM, and the floor LCM sets for it: both ran, at some rate.
  const auto& lockstep = j.at("stages").at("lockstep");
  ASSERT_FALSE(lockstep.contains("skipped")) << lockstep.dump();
  EXPECT_GT(lockstep.at("lockstep_ticks_per_s").get<double>(), 100.0);
  EXPECT_GT(lockstep.at("floor_round_trips_per_s").get<double>(), 100.0);
  // arm-sim, and the floor memq:// sets for it: both ran, at some rate, and the ratio is theirs.
  const auto& batch = j.at("stages").at("batch");
  ASSERT_FALSE(batch.contains("skipped")) << batch.dump();
  EXPECT_GT(batch.at("sim_ticks_per_s").get<double>(), 100.0);
  EXPECT_GT(batch.at("memq_floor_ticks_per_s").get<double>(), 100.0);
  EXPECT_NEAR(j.at("batch_over_memq_floor").get<double>(),
              batch.at("sim_ticks_per_s").get<double>() / batch.at("memq_floor_ticks_per_s").get<double>(), 1e-9);
  const auto& ratio = j["loop_over_baseline"];
  EXPECT_NEAR(ratio["p50"].get<double>(),
              j["stages"]["loop"]["round_trip_p50_us"].get<double>() /
                  j["stages"]["baseline"]["round_trip_p50_us"].get<double>(), 1e-9);
  EXPECT_GT(ratio["p99"].get<double>(), 0.0);
}

// Stage arms: two signed arms at once on one URL, each with its own prefix and key, each moved and measured.
TEST(Bench, TheArmsStageMeasuresEachSignedArm) {
  const nlohmann::json j = benchReport({"--stages", "arms", "--arms", "2", "--duration", "2"}, 7920, "bench_arms");
  ASSERT_FALSE(j.is_null());
  for (const char* name : {"arm1", "arm2"}) {
    expectSaneStage(j["stages"][name], name);
    EXPECT_GE(j["stages"][name]["targets_accepted"].get<int64_t>(), 1) << name << ": its signed target was refused";
  }
  EXPECT_FALSE(j["stages"].contains("arm3"));
}

// --load: the loop stage runs beside two busy processes and reports the same figures; the report says so.
TEST(Bench, TheLoopStageRunsBesideItsLoad) {
  const nlohmann::json j = benchReport({"--stages", "loop", "--load", "2", "--duration", "2"}, 7933, "bench_load");
  ASSERT_FALSE(j.is_null());
  EXPECT_EQ(j.at("load").get<int>(), 2);
  expectSaneStage(j["stages"]["loop"], "loop");
  EXPECT_TRUE(j["stages"]["loop"].contains("overruns"));
}

}  // namespace
}  // namespace arm::test
