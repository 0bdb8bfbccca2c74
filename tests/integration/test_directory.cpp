#include "test_directory.hpp"

#include <unistd.h>

#include <filesystem>

namespace arm::test {

std::string testDirectory(const std::string& name) {
  const auto dir = std::filesystem::temp_directory_path() / ("lcm-arm-test-" + std::to_string(getpid()) + "-" + name);
  std::filesystem::create_directories(dir);
  return dir.string();
}

}  // namespace arm::test
