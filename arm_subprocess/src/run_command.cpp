#include "arm_subprocess/run_command.hpp"

#include <stdlib.h>
#include <unistd.h>

#include <cerrno>
#include <filesystem>
#include <system_error>

#include "arm_subprocess/child_process.hpp"

namespace arm {

RunResult runCommand(const std::vector<std::string>& argv, std::chrono::milliseconds timeout,
                     const std::string& log_path) {
  ChildProcess child(argv, log_path);
  RunResult result;
  const auto status = child.wait(timeout);
  if (!status) child.stop(std::chrono::milliseconds(0));
  result.exit_status = status.value_or(-1);
  result.output = child.log();
  return result;
}

RunResult runCommand(const std::vector<std::string>& argv, std::chrono::milliseconds timeout) {
  std::string path = (std::filesystem::temp_directory_path() / "arm-command-XXXXXX").string();
  const int fd = ::mkstemp(path.data());
  if (fd < 0) throw std::system_error(errno, std::generic_category(), "cannot create a temporary file");
  ::close(fd);
  struct RemoveAtEnd {
    std::string path;
    ~RemoveAtEnd() { ::unlink(path.c_str()); }
  } remove{path};
  return runCommand(argv, timeout, path);
}

}  // namespace arm
