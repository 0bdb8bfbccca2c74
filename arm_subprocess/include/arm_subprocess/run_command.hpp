#pragma once
// Runs a command to completion and returns what it printed.
#include <chrono>
#include <string>
#include <vector>

namespace arm {

struct RunResult {
  int exit_status = -1;  // -1: killed after the timeout
  std::string output;    // stdout and stderr together
};

// The output is kept in log_path too. Throws std::system_error when the program cannot start.
RunResult runCommand(const std::vector<std::string>& argv, std::chrono::milliseconds timeout,
                     const std::string& log_path);
// The same, with the output in a temporary file that is removed afterwards.
RunResult runCommand(const std::vector<std::string>& argv, std::chrono::milliseconds timeout);

}  // namespace arm
