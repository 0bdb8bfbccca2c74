// arm-sim: a scenario of targets run by arm-plant's and arm-controller's own nodes in one process, on an
// in-memory LCM and a simulated clock, far faster than real time. It writes the LCM log armctl plot reads.
#include <fmt/format.h>
#include <spdlog/spdlog.h>

#include <iostream>
#include <nlohmann/json.hpp>

#include "arm_config/process_cli.hpp"
#include "arm_loop/logging.hpp"
#include "batch_run.hpp"
#include "scenario.hpp"

namespace {

double speedUp(const arm::sim::BatchResult& r) { return r.wall_s > 0 ? r.simulated_s / r.wall_s : 0.0; }

void printSummary(const arm::sim::BatchResult& r, size_t as_expected, const std::string& log_path) {
  std::cout << fmt::format("arm-sim: {}/{} moves as expected; {:.3f} s simulated ({} ticks) in {:.3f} s: {:.0f}x real "
                           "time; {}\n",
                           as_expected, r.moves.size(), r.simulated_s, r.ticks, r.wall_s, speedUp(r),
                           log_path.empty() ? std::string("no log") : "log " + log_path);
}

// The same figures for scripts and armctl bench; wall_s is the run's own, without the process's start.
void printJson(const arm::sim::BatchResult& r, size_t as_expected, const std::string& log_path) {
  nlohmann::json moves = nlohmann::json::array();
  for (const auto& m : r.moves) {
    moves.push_back({{"move", m.move}, {"reached", m.reached}, {"rejected", m.rejected}, {"as_expected", m.as_expected},
                     {"settle_s", m.settle_s}, {"message", m.message}});
  }
  const nlohmann::json out = {{"moves", moves},          {"as_expected", as_expected}, {"ticks", r.ticks},
                              {"simulated_s", r.simulated_s}, {"wall_s", r.wall_s},  {"real_time_factor", speedUp(r)},
                              {"log", log_path},         {"log_failures", r.log_failures}};
  std::cout << out.dump(2, ' ', false, nlohmann::json::error_handler_t::replace) << "\n";
}

}  // namespace

int main(int argc, char** argv) {
  CLI::App app{"arm-sim: runs SCENARIO (a TOML list of [[move]] targets) with the plant and the controller in one "
               "process on LCM memq://, in lockstep on a simulated clock, and writes every message to an LCM log (--log). "
               "Exits 0 when every move ended as the scenario expects (reached, or rejected), 1 otherwise",
               "arm-sim"};
  arm::CommonOptions options;
  arm::addCommonOptions(app, options);
  std::string scenario_path;
  std::string log_path = "arm-sim.lcmlog";
  bool json = false;
  app.add_option("SCENARIO", scenario_path, "The scenario file, e.g. config/demo-scenario.toml")->required();
  app.add_option("--log", log_path, "Where the LCM log goes (default arm-sim.lcmlog; \"\" writes none); armctl plot "
                                    "reads it");
  app.add_flag("--json", json, "Print the outcome of every move and the run's figures as JSON");
  return arm::runProcess(app, argc, argv, [&] {
    arm::setupLogging("arm-sim", options.log_level);  // first: --log-level off keeps even config warnings out
    const arm::SystemConfig config = arm::resolveConfig(options);
    const auto moves = arm::sim::loadScenario(scenario_path);
    spdlog::info("arm-sim: {} moves from {}, model {}, law {}, {}", moves.size(), scenario_path,
                 arm::toString(config.dynamics.model), arm::toString(config.controller.law),
                 log_path.empty() ? std::string("no log") : "logging to " + log_path);
    const arm::sim::BatchResult result = arm::sim::runBatch(config, moves, log_path);
    arm::flushLogging();
    size_t as_expected = 0;
    for (const auto& m : result.moves) as_expected += m.as_expected ? 1 : 0;
    if (json) printJson(result, as_expected, log_path);
    else printSummary(result, as_expected, log_path);
    if (result.log_failures > 0) {
      std::cerr << "arm-sim: " << result.log_failures << " events could not be written to " << log_path
                << ": the log is incomplete\n";
      return 1;
    }
    return result.allAsExpected() ? 0 : 1;
  });
}
