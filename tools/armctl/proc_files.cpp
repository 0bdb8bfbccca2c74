#include "proc_files.hpp"

#include <cstdlib>
#include <fstream>
#include <sstream>

namespace arm::doctor {

std::optional<std::string> readFile(const std::string& path) {
  std::ifstream in(path);
  if (!in) return std::nullopt;
  std::stringstream ss;
  ss << in.rdbuf();
  return ss.str();
}

std::optional<long> readLong(const std::string& path) {
  const auto text = readFile(path);
  if (!text) return std::nullopt;
  char* end = nullptr;
  const long value = std::strtol(text->c_str(), &end, 10);
  if (end == text->c_str()) return std::nullopt;
  return value;
}

}  // namespace arm::doctor
