// Log lines at their levels in the journal (arm_loop/journal_stream.hpp): JOURNAL_STREAM recognised only when it
// names stderr's own device and inode, and then each line prefixed with its syslog priority.
#include "arm_loop/journal_stream.hpp"

#include <gtest/gtest.h>
#include <spdlog/details/log_msg.h>
#include <sys/stat.h>
#include <unistd.h>

#include <string>

namespace {

std::string streamOf(int fd) {
  struct stat st {};
  EXPECT_EQ(::fstat(fd, &st), 0);
  return std::to_string(st.st_dev) + ":" + std::to_string(st.st_ino);
}

std::string formatted(bool journal, spdlog::level::level_enum level) {
  const spdlog::details::log_msg msg("arm-plant", level, "command timeout");
  spdlog::memory_buf_t out;
  arm::makeLogFormatter(journal)->format(msg, out);
  return std::string(out.data(), out.size());
}

TEST(JournalStream, RecognisedOnlyWhenItNamesStderrItself) {
  const std::string own = streamOf(STDERR_FILENO);
  EXPECT_TRUE(arm::isJournalStream(own.c_str(), STDERR_FILENO));
  EXPECT_FALSE(arm::isJournalStream(nullptr, STDERR_FILENO)) << "not under systemd";
  EXPECT_FALSE(arm::isJournalStream("", STDERR_FILENO));
  EXPECT_FALSE(arm::isJournalStream("12", STDERR_FILENO));
  EXPECT_FALSE(arm::isJournalStream((own + "x").c_str(), STDERR_FILENO));
  EXPECT_FALSE(arm::isJournalStream((own + "1").c_str(), STDERR_FILENO)) << "another inode";
}

TEST(JournalStream, EachLevelHasItsSyslogPriority) {
  EXPECT_EQ(arm::syslogPriority(spdlog::level::critical), 2);
  EXPECT_EQ(arm::syslogPriority(spdlog::level::err), 3);
  EXPECT_EQ(arm::syslogPriority(spdlog::level::warn), 4);
  EXPECT_EQ(arm::syslogPriority(spdlog::level::info), 6);
  EXPECT_EQ(arm::syslogPriority(spdlog::level::debug), 7);
  EXPECT_EQ(arm::syslogPriority(spdlog::level::trace), 7);
}

TEST(JournalStream, JournalLinesStartWithTheirPriorityOthersAsBefore) {
  EXPECT_EQ(formatted(true, spdlog::level::warn).substr(0, 3), "<4>");
  EXPECT_EQ(formatted(true, spdlog::level::err).substr(0, 3), "<3>");
  EXPECT_EQ(formatted(true, spdlog::level::info).substr(0, 3), "<6>");
  const std::string plain = formatted(false, spdlog::level::warn);
  EXPECT_NE(plain.front(), '<');
  EXPECT_NE(plain.find(" arm-plant warning: command timeout"), std::string::npos) << plain;
  EXPECT_EQ(formatted(true, spdlog::level::warn).substr(3), plain) << "the rest of the line is unchanged";
}

}  // namespace
