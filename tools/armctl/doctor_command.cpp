// armctl doctor: checks this machine before a run and prints, for whatever is wrong, the command that
// fixes it. Exit 0 when nothing fails (warnings allowed), 1 otherwise.
#include <fmt/format.h>

#include <filesystem>
#include <iostream>
#include <nlohmann/json.hpp>

#include "armctl.hpp"
#include "doctor_checks.hpp"
#include "doctor_threads.hpp"
#include "doctor_readings.hpp"
#include "arm_signing/message_auth.hpp"

namespace arm::armctl {
namespace {

std::string upper(const char* s) {
  std::string out(s);
  for (auto& c : out) c = static_cast<char>(std::toupper(static_cast<unsigned char>(c)));
  return out;
}

void printText(const doctor::Readings& readings, const std::vector<doctor::Check>& checks) {
  std::cout << "armctl doctor: LCM URL " << readings.lcm.url << "\n";
  int warnings = 0;
  int failures = 0;
  for (const auto& c : checks) {
    std::cout << fmt::format("{:<5} {:<16} {}\n", upper(doctor::levelName(c.level)), c.name, c.detail);
    for (const auto& fix : c.fix) std::cout << fmt::format("{:<23}fix: {}\n", "", fix);
    warnings += c.level == doctor::Level::Warn;
    failures += c.level == doctor::Level::Fail;
  }
  std::cout << fmt::format("{} failure{}, {} warning{}\n", failures, failures == 1 ? "" : "s", warnings,
                           warnings == 1 ? "" : "s");
}

void printJson(const doctor::Readings& readings, const std::vector<doctor::Check>& checks) {
  nlohmann::json out;
  out["lcm_url"] = readings.lcm.url;
  out["checks"] = nlohmann::json::array();
  for (const auto& c : checks) {
    out["checks"].push_back({{"name", c.name}, {"status", doctor::levelName(c.level)}, {"detail", c.detail},
                             {"fix", c.fix}});
  }
  out["ok"] = !doctor::anyFailure(checks);
  std::cout << out.dump(2) << "\n";
}

}  // namespace

int doctor(const Options& options) {
  const SystemConfig config = resolveConfig(options.common);
  doctor::ReadOptions read;
  read.lcm_url = config.lcm.url;
  read.check_can = options.can;
  read.can_interface = config.can.interface;
  read.can_bitrate_bps = static_cast<long>(config.can.bitrate_bps);
  doctor::Readings readings = doctor::readMachine(read);
  readings.key_file = config.security.key_file;
  if (!readings.key_file.empty()) {
    AuthKey key{};
    if (readKeyFile(readings.key_file, key, readings.key_problem)) readings.key_id = keyId(key);
    // The second key, when its file holds one: a broken one stops the processes as the first would.
    const std::string& accept = config.security.accept_key_file;
    std::error_code absent;
    if (readings.key_problem.empty() && !accept.empty() && std::filesystem::file_size(accept, absent) > 0 && !absent) {
      readKeyFile(accept, key, readings.key_problem);
    }
  }
  std::vector<doctor::Check> checks = doctor::evaluate(readings);
  // Real time as it is in force now: the kernel's throttle, and the threads of the arm's processes running here.
  checks.push_back(doctor::checkRtThrottle(doctor::readRtThrottle()));
  for (auto& c : doctor::checkArmThreads(doctor::readArmProcesses())) checks.push_back(std::move(c));
  if (options.json) {
    printJson(readings, checks);
  } else {
    printText(readings, checks);
  }
  return doctor::anyFailure(checks) ? 1 : 0;
}

}  // namespace arm::armctl
