#include "arm_loop/journal_stream.hpp"

#include <spdlog/pattern_formatter.h>
#include <sys/stat.h>

#include <cinttypes>
#include <cstdio>

namespace arm {
namespace {

constexpr const char* kPattern = "%Y-%m-%d %H:%M:%S.%e %n %^%l%$: %v";
constexpr const char* kJournalPattern = "%*%Y-%m-%d %H:%M:%S.%e %n %^%l%$: %v";  // %*: PriorityFlag

// "<N>" before the line: formatted on the log writer's thread, like the rest of the line.
class PriorityFlag : public spdlog::custom_flag_formatter {
 public:
  void format(const spdlog::details::log_msg& msg, const std::tm&, spdlog::memory_buf_t& dest) override {
    const char prefix[3] = {'<', static_cast<char>('0' + syslogPriority(msg.level)), '>'};
    dest.append(prefix, prefix + 3);
  }
  std::unique_ptr<custom_flag_formatter> clone() const override { return std::make_unique<PriorityFlag>(); }
};

}  // namespace

bool isJournalStream(const char* journal_stream, int stderr_fd) {
  if (journal_stream == nullptr) return false;
  uintmax_t device = 0;
  uintmax_t inode = 0;
  char rest = 0;
  if (std::sscanf(journal_stream, "%" SCNuMAX ":%" SCNuMAX "%c", &device, &inode, &rest) != 2) return false;
  struct stat st {};
  if (::fstat(stderr_fd, &st) != 0) return false;
  return static_cast<uintmax_t>(st.st_dev) == device && static_cast<uintmax_t>(st.st_ino) == inode;
}

int syslogPriority(spdlog::level::level_enum level) {
  switch (level) {
    case spdlog::level::critical: return 2;
    case spdlog::level::err: return 3;
    case spdlog::level::warn: return 4;
    case spdlog::level::info: return 6;
    default: return 7;
  }
}

std::unique_ptr<spdlog::formatter> makeLogFormatter(bool journal) {
  auto formatter = std::make_unique<spdlog::pattern_formatter>();
  formatter->add_flag<PriorityFlag>('*').set_pattern(journal ? kJournalPattern : kPattern);
  return formatter;
}

}  // namespace arm
