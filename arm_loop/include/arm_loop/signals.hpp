#pragma once
// SIGINT and SIGTERM as a file descriptor for the poll() loop. Construct it before anything starts
// threads (LCM does), so that every thread inherits the blocked mask.
namespace arm {

class StopSignals {
 public:
  StopSignals();  // throws std::runtime_error
  ~StopSignals();
  StopSignals(const StopSignals&) = delete;
  StopSignals& operator=(const StopSignals&) = delete;

  int fd() const { return fd_; }
  // Reads a pending signal; returns its number, or 0 if none.
  int consume();

 private:
  int fd_ = -1;
};

}  // namespace arm
