#pragma once
// A child process whose stdout and stderr go to a log file, with stdin from /dev/null. The destructor
// stops it (SIGTERM, then SIGKILL), so that a failing test or tool leaves nothing behind.
#include <sys/types.h>

#include <chrono>
#include <optional>
#include <string>
#include <vector>

namespace arm {

class ChildProcess {
 public:
  // argv[0] is a path, or a program name looked up in PATH. Throws std::system_error when the program
  // cannot start (its code is std::errc::no_such_file_or_directory when there is no such program).
  ChildProcess(const std::vector<std::string>& argv, const std::string& log_path);
  ~ChildProcess();
  ChildProcess(const ChildProcess&) = delete;
  ChildProcess& operator=(const ChildProcess&) = delete;

  bool running();
  void signal(int sig);
  // Waits for the process to end; returns its exit status (128 + the signal when a signal ended it), or
  // nothing on timeout.
  std::optional<int> wait(std::chrono::milliseconds timeout);
  // SIGTERM, then SIGKILL if it has not ended after `grace`; returns its exit status.
  int stop(std::chrono::milliseconds grace = std::chrono::seconds(5));
  std::string log() const;
  // The program and its log, for an error message.
  std::string describe() const;
  pid_t pid() const { return pid_; }

 private:
  bool reap(int options);

  std::string program_;
  std::string log_path_;
  pid_t pid_ = -1;
  int pidfd_ = -1;  // readable when the process has ended; -1 on kernels before 5.3
  std::optional<int> exit_status_;
};

}  // namespace arm
