// A process under systemd writes each log line into the journal with its syslog priority (journal_stream.hpp), so
// that journalctl -p and its colours see warnings and errors as such; elsewhere the lines are as before.
#include "arm_loop/journal_stream.hpp"

#include <fcntl.h>
#include <gtest/gtest.h>
#include <sys/stat.h>
#include <unistd.h>

#include <cstdio>
#include <string>

namespace arm {
namespace {

std::string formatted(bool to_journal, spdlog::level::level_enum level, const char* text) {
  const auto formatter = logFormatter("%n %l: %v", to_journal);
  spdlog::details::log_msg msg("arm-plant", level, text);
  spdlog::memory_buf_t out;
  formatter->format(msg, out);
  return std::string(out.data(), out.size());
}

TEST(JournalStream, EachLineIntoTheJournalStartsWithItsPriority) {
  EXPECT_EQ(formatted(true, spdlog::level::err, "CAN bus-off"), "<3>arm-plant error: CAN bus-off\n");
  EXPECT_EQ(formatted(true, spdlog::level::warn, "late"), "<4>arm-plant warning: late\n");
  EXPECT_EQ(formatted(true, spdlog::level::info, "started"), "<6>arm-plant info: started\n");
  EXPECT_EQ(formatted(true, spdlog::level::critical, "x"), "<2>arm-plant critical: x\n");
  EXPECT_EQ(formatted(true, spdlog::level::debug, "x"), "<7>arm-plant debug: x\n");
  EXPECT_EQ(formatted(true, spdlog::level::trace, "x"), "<7>arm-plant trace: x\n");
}

TEST(JournalStream, ElsewhereTheLinesHaveNoPrefix) {
  EXPECT_EQ(formatted(false, spdlog::level::err, "CAN bus-off"), "arm-plant error: CAN bus-off\n");
}

TEST(JournalStream, OnlyTheStreamJournalStreamNamesIsTheJournal) {
  char path[] = "/tmp/journal_stream_testXXXXXX";
  const int fd = mkstemp(path);
  ASSERT_GE(fd, 0);
  struct stat st {};
  ASSERT_EQ(fstat(fd, &st), 0);
  const std::string same = std::to_string(st.st_dev) + ":" + std::to_string(st.st_ino);
  const std::string other = std::to_string(st.st_dev) + ":" + std::to_string(st.st_ino + 1);
  EXPECT_TRUE(isJournalStream(same.c_str(), fd));
  EXPECT_FALSE(isJournalStream(other.c_str(), fd)) << "a child whose stderr was redirected keeps the variable";
  EXPECT_FALSE(isJournalStream(nullptr, fd));
  EXPECT_FALSE(isJournalStream("", fd));
  EXPECT_FALSE(isJournalStream("not-numbers", fd));
  close(fd);
  unlink(path);
}

}  // namespace
}  // namespace arm
