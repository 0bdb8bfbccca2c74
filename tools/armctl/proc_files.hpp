#pragma once
// Small files of /proc and /sys, read whole: what armctl doctor reads the machine from.
#include <optional>
#include <string>

namespace arm::doctor {

std::optional<std::string> readFile(const std::string& path);  // nullopt when it cannot be opened
std::optional<long> readLong(const std::string& path);          // its leading decimal number, if any

}  // namespace arm::doctor
