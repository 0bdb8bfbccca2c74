#pragma once
// Waiting for what a file or a child process's log says, without sleeping: inotify reports each write to the
// file (and its close, as when the process writing it ends), and the condition is looked at again after each.
#include <sys/types.h>

#include <chrono>
#include <functional>
#include <string>

#include "arm_subprocess/child_process.hpp"

namespace arm::test {

// Until `done` holds (looked at first, then after each change to the file at `path`, which need not exist
// yet), or the process `pid` has ended (when pid > 0), or the timeout has passed; returns done().
bool waitForFile(const std::string& path, const std::function<bool()>& done, std::chrono::milliseconds timeout,
                 pid_t pid = -1);

// Until the log at `log_path` of `child` holds `text`, or the child has ended; true if the log holds it.
bool waitForLogText(ChildProcess& child, const std::string& log_path, const std::string& text,
                    std::chrono::milliseconds timeout = std::chrono::seconds(60));

}  // namespace arm::test
