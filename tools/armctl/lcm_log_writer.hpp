#pragma once
// Writes an LCM log file, as lcm-logger does, through LCM's own eventlog API: a run that armctl records can be
// read again by armctl (identify --from-log, log2csv, plot), lcm-logplayer and lcm-spy.
#include <cstddef>
#include <cstdint>
#include <string>

typedef struct _lcm_eventlog_t lcm_eventlog_t;

namespace arm::armctl {

class LcmLogWriter {
 public:
  // Throws std::runtime_error naming the file when it cannot be created.
  explicit LcmLogWriter(const std::string& path);
  ~LcmLogWriter();
  LcmLogWriter(const LcmLogWriter&) = delete;
  LcmLogWriter& operator=(const LcmLogWriter&) = delete;

  // Throws std::runtime_error when the event cannot be written (a full disk).
  void write(int64_t timestamp_us, const std::string& channel, const uint8_t* data, size_t size);
  const std::string& path() const { return path_; }

 private:
  std::string path_;
  lcm_eventlog_t* log_ = nullptr;
  int64_t next_event_number_ = 0;
};

}  // namespace arm::armctl
