#pragma once
// Under systemd, stderr is a stream into the journal (JOURNAL_STREAM names it): each line then starts with its
// syslog priority, "<3>" for an error (sd-daemon(3)), so that journalctl files it at its level, not all at info.
#include <spdlog/pattern_formatter.h>

#include <memory>
#include <string>

namespace arm {

// JOURNAL_STREAM is "DEVICE:INODE" of the stream systemd connected; true when it is this fd's.
bool isJournalStream(const char* journal_stream, int fd);

// The syslog priority of a spdlog level: 7 debug and trace, 6 info, 4 warn, 3 error, 2 critical.
int syslogPriority(spdlog::level::level_enum level);

// The formatter of a process's log lines: `pattern`, led by the syslog prefix when to_journal.
std::unique_ptr<spdlog::formatter> logFormatter(const std::string& pattern, bool to_journal);

}  // namespace arm
