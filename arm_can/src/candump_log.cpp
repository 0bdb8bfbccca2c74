#include "arm_can/candump_log.hpp"

#include <linux/can.h>

#include <cerrno>
#include <chrono>
#include <cstring>
#include <stdexcept>

#include "arm_loop/thread_roles.hpp"

namespace arm::can {
namespace {

// Formats into a caller's buffer; returns the length.
int formatInto(char* out, size_t size, const CanFrame& frame, int64_t utime, const char* interface) {
  int n = std::snprintf(out, size, "(%lld.%06lld) %s ", static_cast<long long>(utime / 1000000),
                        static_cast<long long>(utime % 1000000), interface);
  if (frame.error) {
    n += std::snprintf(out + n, size - static_cast<size_t>(n), "%08X#", frame.id | CAN_ERR_FLAG);
  } else {
    n += std::snprintf(out + n, size - static_cast<size_t>(n), "%03X#", frame.id & CAN_SFF_MASK);
  }
  if (frame.rtr) return n + std::snprintf(out + n, size - static_cast<size_t>(n), "R");
  for (int i = 0; i < frame.len && i < 8; ++i) {
    n += std::snprintf(out + n, size - static_cast<size_t>(n), "%02X", frame.data[static_cast<size_t>(i)]);
  }
  return n;
}

}  // namespace

std::string formatCandumpLine(const CanFrame& frame, int64_t utime, const std::string& interface) {
  char line[128];
  const int n = formatInto(line, sizeof line, frame, utime, interface.c_str());
  return std::string(line, static_cast<size_t>(n));
}

CandumpLog::CandumpLog(const std::string& path, std::string interface)
    : interface_(std::move(interface)), ring_(std::make_unique<Entry[]>(kCapacity)) {
  file_ = std::fopen(path.c_str(), "w");
  if (file_ == nullptr) throw std::runtime_error("--can-log '" + path + "': " + std::strerror(errno));
  writer_ = std::thread([this] { runWriter(); });
}

CandumpLog::~CandumpLog() {
  stopping_.store(true);
  if (writer_.joinable()) writer_.join();
  writeOut();
  std::fclose(file_);
}

void CandumpLog::write(const CanFrame& frame, int64_t utime) {
  const size_t head = head_.load(std::memory_order_relaxed);
  if (head - tail_.load(std::memory_order_acquire) == kCapacity) {
    dropped_.fetch_add(1, std::memory_order_relaxed);
    return;
  }
  ring_[head & (kCapacity - 1)] = {frame, utime};
  head_.store(head + 1, std::memory_order_release);
}

void CandumpLog::writeOut() {
  // One consumer at a time: the writer thread, or flush() from the loop at stop.
  bool expected = false;
  while (!writing_.compare_exchange_weak(expected, true, std::memory_order_acquire)) {
    expected = false;
    std::this_thread::yield();
  }
  const size_t head = head_.load(std::memory_order_acquire);
  size_t tail = tail_.load(std::memory_order_relaxed);
  char line[128];
  for (; tail != head; ++tail) {
    const Entry& e = ring_[tail & (kCapacity - 1)];
    const int n = formatInto(line, sizeof line - 1, e.frame, e.utime, interface_.c_str());
    line[n] = '\n';
    std::fwrite(line, 1, static_cast<size_t>(n) + 1, file_);
    tail_.store(tail + 1, std::memory_order_release);
  }
  writing_.store(false, std::memory_order_release);
}

void CandumpLog::runWriter() {
  becomeHelperThread("can-log");  // a slow disk must never stall the loop it serves
  while (!stopping_.load()) {
    writeOut();
    std::this_thread::sleep_for(std::chrono::milliseconds(10));  // the drain period, not a wait for anything
  }
}

void CandumpLog::flush() {
  writeOut();
  std::fflush(file_);
}

}  // namespace arm::can
