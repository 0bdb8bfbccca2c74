#pragma once
// Writes frames in candump's -L log format, which canplayer replays:
//   (1702412345.123456) vcan0 06E#0000C03F
// The loop thread only puts each frame into a lock-free ring; a writer thread of the log's own formats and
// writes them, so a slow disk never stalls the loop. A full ring drops frames from the log, and counts them.
#include <atomic>
#include <cstdint>
#include <cstdio>
#include <memory>
#include <string>
#include <thread>

#include "arm_can/can_frame.hpp"

namespace arm::can {

// One log line without the newline, e.g. "(12.000001) vcan0 063#R".
std::string formatCandumpLine(const CanFrame& frame, int64_t utime, const std::string& interface);

class CandumpLog {
 public:
  // Throws std::runtime_error when the file cannot be opened.
  CandumpLog(const std::string& path, std::string interface);
  ~CandumpLog();
  CandumpLog(const CandumpLog&) = delete;
  CandumpLog& operator=(const CandumpLog&) = delete;

  // From the loop: never blocks, never allocates, never touches the disk.
  void write(const CanFrame& frame, int64_t utime);
  // Writes out every frame given so far and flushes the file.
  void flush();
  int64_t dropped() const { return dropped_.load(std::memory_order_relaxed); }

 private:
  struct Entry {
    CanFrame frame;
    int64_t utime = 0;
  };
  static constexpr size_t kCapacity = size_t{1} << 15;  // a power of two: 0.5 s of a saturated 1 Mbit/s bus, 64 times
  void writeOut();  // the consumer: writes what is in the ring
  void runWriter();

  std::FILE* file_ = nullptr;
  std::string interface_;
  std::unique_ptr<Entry[]> ring_;
  std::atomic<size_t> head_{0};  // written by the loop
  std::atomic<size_t> tail_{0};  // written by the consumer
  std::atomic<int64_t> dropped_{0};
  std::atomic<bool> stopping_{false};
  std::atomic<bool> writing_{false};  // the writer thread or flush() is consuming
  std::thread writer_;
};

}  // namespace arm::can
