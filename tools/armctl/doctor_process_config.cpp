#include "doctor_process_config.hpp"

#include <filesystem>

#include "arm_config/config.hpp"
#include "proc_files.hpp"

namespace arm::doctor {
namespace {

bool isFlag(const std::string& arg) { return arg.rfind("--", 0) == 0; }

}  // namespace

std::optional<RealtimeMode> askedRealtime(const std::vector<std::string>& argv, const std::string& cwd) {
  std::string config_path;
  std::vector<std::string> overrides;
  std::optional<std::string> mode_flag;
  bool required = false;
  for (size_t i = 1; i < argv.size(); ++i) {
    const std::string& arg = argv[i];
    const bool has_value = i + 1 < argv.size();
    if (arg == "--config" && has_value) {
      config_path = argv[++i];
    } else if (arg.rfind("--config=", 0) == 0) {
      config_path = arg.substr(9);
    } else if (arg == "--set") {
      while (i + 1 < argv.size() && !isFlag(argv[i + 1])) overrides.push_back(argv[++i]);  // it takes all
    } else if (arg == "--realtime-mode" && has_value) {
      mode_flag = argv[++i];
    } else if (arg == "--realtime") {
      required = true;
    }
  }
  RealtimeMode mode = RealtimeMode::Off;
  try {
    if (config_path.empty()) {
      mode = parseConfig("", "<defaults>", overrides).realtime.mode;
    } else {
      const std::filesystem::path path(config_path);
      mode = loadConfigFile(path.is_absolute() ? path.string() : (std::filesystem::path(cwd) / path).string(),
                            overrides).realtime.mode;
    }
  } catch (const std::exception&) {
    return std::nullopt;
  }
  if (mode_flag) mode = parseRealtimeMode(*mode_flag).value_or(mode);
  if (required) mode = RealtimeMode::On;
  return mode;
}

std::optional<RealtimeMode> readAskedRealtime(int pid) {
  const std::string proc = "/proc/" + std::to_string(pid);
  const std::optional<std::string> cmdline = readFile(proc + "/cmdline");
  if (!cmdline) return std::nullopt;
  std::vector<std::string> argv;
  std::string arg;
  for (const char c : *cmdline) {
    if (c == '\0') {
      argv.push_back(arg);
      arg.clear();
    } else {
      arg += c;
    }
  }
  std::error_code error;
  const std::filesystem::path cwd = std::filesystem::read_symlink(proc + "/cwd", error);
  return askedRealtime(argv, error ? std::string("/") : cwd.string());
}

}  // namespace arm::doctor
