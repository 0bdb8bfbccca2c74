#pragma once
// armctl bench: where it finds the processes it measures, and the URL and flags it starts them with.
#include <cstdint>
#include <string>
#include <vector>

#include "armctl.hpp"

namespace arm::armctl::bench {

// How long a process the bench starts may take to answer (LCM's self-test, a loaded machine).
inline constexpr int64_t kStartupTimeout_ns = 30'000'000'000;

// This armctl, which runs again as `armctl lcm-echo` (stage 1) and inside the VM (stage 3).
std::string selfPath();
// arm-plant & co: --bin-dir, else next to armctl (installed), else the build tree's folders beside tools/.
std::string findBinary(const std::string& name, const std::string& folder, const std::string& bin_dir);
// The flags every node gets: the URL, and the config, overrides and real-time settings armctl was given; no key.
std::vector<std::string> nodeArgs(const Options& options, const std::string& url);
// `armctl lcm-echo` on the URL, under real time when the nodes are (--realtime, --rt-priority).
std::vector<std::string> echoArgs(const Options& options, const std::string& url);
// A private port by default, so the bench neither hears nor disturbs an arm running on LCM's default URL.
std::string benchUrl(const Options& options);

}  // namespace arm::armctl::bench
