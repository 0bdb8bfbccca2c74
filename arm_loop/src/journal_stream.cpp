#include "arm_loop/journal_stream.hpp"

#include <sys/stat.h>

#include <cinttypes>
#include <cstdio>

namespace arm {
namespace {

// "%*" in a pattern: the line's "<N>".
class SyslogPrefix final : public spdlog::custom_flag_formatter {
 public:
  void format(const spdlog::details::log_msg& msg, const std::tm&, spdlog::memory_buf_t& dest) override {
    const char prefix[3] = {'<', static_cast<char>('0' + syslogPriority(msg.level)), '>'};
    dest.append(prefix, prefix + 3);
  }
  std::unique_ptr<custom_flag_formatter> clone() const override { return std::make_unique<SyslogPrefix>(); }
};

}  // namespace

bool isJournalStream(const char* journal_stream, int fd) {
  if (journal_stream == nullptr) return false;
  uintmax_t device = 0, inode = 0;
  if (std::sscanf(journal_stream, "%ju:%ju", &device, &inode) != 2) return false;
  struct stat st {};
  return fstat(fd, &st) == 0 && static_cast<uintmax_t>(st.st_dev) == device && static_cast<uintmax_t>(st.st_ino) == inode;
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

std::unique_ptr<spdlog::formatter> logFormatter(const std::string& pattern, bool to_journal) {
  auto formatter = std::make_unique<spdlog::pattern_formatter>();
  formatter->add_flag<SyslogPrefix>('*');
  formatter->set_pattern(to_journal ? "%*" + pattern : pattern);
  return formatter;
}

}  // namespace arm
