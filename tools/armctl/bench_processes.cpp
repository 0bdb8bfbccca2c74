#include "bench_processes.hpp"

#include <unistd.h>

#include <filesystem>
#include <stdexcept>

namespace arm::armctl::bench {

namespace fs = std::filesystem;

std::string selfPath() { return fs::read_symlink("/proc/self/exe").string(); }

std::string findBinary(const std::string& name, const std::string& folder, const std::string& bin_dir) {
  const fs::path here = fs::path(selfPath()).parent_path();
  std::vector<fs::path> candidates;
  if (!bin_dir.empty()) candidates = {fs::path(bin_dir) / name, fs::path(bin_dir) / folder / name};
  else candidates = {here / name, here.parent_path() / folder / name};
  for (const auto& c : candidates) {
    if (access(c.c_str(), X_OK) == 0) return c.string();
  }
  throw std::invalid_argument("armctl bench: cannot find " + name + " (looked in " + candidates.front().string() +
                              " and " + candidates.back().string() + "): build it, or give --bin-dir");
}

std::vector<std::string> nodeArgs(const Options& options, const std::string& url) {
  std::vector<std::string> args{"--lcm-url", url, "--log-level", "warn"};
  if (!options.common.config_path.empty()) args.insert(args.end(), {"--config", options.common.config_path});
  for (const auto& o : options.common.overrides) args.insert(args.end(), {"--set", o});
  // Unsigned: the bench's echoes and its own targets carry no MAC. Stage arms gives each arm a key of its own.
  args.insert(args.end(), {"--set", "security.key_file = ''", "--set", "security.accept_key_file = ''"});
  if (options.common.realtime) args.emplace_back("--realtime");
  if (options.common.realtime_mode) args.insert(args.end(), {"--realtime-mode", *options.common.realtime_mode});
  if (options.common.rt_priority) args.insert(args.end(), {"--rt-priority", std::to_string(*options.common.rt_priority)});
  return args;
}

std::vector<std::string> echoArgs(const Options& options, const std::string& url) {
  std::vector<std::string> args{selfPath(), "lcm-echo", "--lcm-url", url};
  if (options.common.realtime) args.emplace_back("--realtime");
  if (options.common.realtime_mode) args.insert(args.end(), {"--realtime-mode", *options.common.realtime_mode});
  if (options.common.rt_priority) args.insert(args.end(), {"--rt-priority", std::to_string(*options.common.rt_priority)});
  return args;
}

std::string benchUrl(const Options& options) {
  return options.common.lcm_url ? *options.common.lcm_url : std::string("udpm://239.255.76.67:7681?ttl=0");
}

}  // namespace arm::armctl::bench
