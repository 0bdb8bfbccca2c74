#pragma once
// Log lines at their levels in the systemd journal. Under a unit, stderr is a stream to journald, and systemd says
// so in JOURNAL_STREAM ("DEVICE:INODE" of that stream, systemd.exec(5)). Each line then starts with its syslog
// priority, "<4>" for a warning, which journald strips and keeps as the line's PRIORITY (sd-daemon(3)); elsewhere
// (a terminal, a file, a pipe) the lines stay as they were.
#include <spdlog/common.h>
#include <spdlog/formatter.h>

#include <memory>

namespace arm {

// True when journal_stream (JOURNAL_STREAM's value, or nullptr) names the device and inode of stderr_fd.
bool isJournalStream(const char* journal_stream, int stderr_fd);
// syslog's priority of an spdlog level: critical 2, error 3, warn 4, info 6, debug and trace 7.
int syslogPriority(spdlog::level::level_enum level);
// The processes' log pattern; with journal, each line prefixed with its priority.
std::unique_ptr<spdlog::formatter> makeLogFormatter(bool journal);

}  // namespace arm
