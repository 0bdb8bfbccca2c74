#include "lcm_log_writer.hpp"

#include <lcm/eventlog.h>

#include <cerrno>
#include <cstring>
#include <stdexcept>

namespace arm::armctl {

LcmLogWriter::LcmLogWriter(const std::string& path) : path_(path), log_(lcm_eventlog_create(path.c_str(), "w")) {
  if (log_ == nullptr) throw std::runtime_error("cannot create LCM log '" + path + "': " + std::strerror(errno));
}

LcmLogWriter::~LcmLogWriter() { lcm_eventlog_destroy(log_); }

void LcmLogWriter::write(int64_t timestamp_us, const std::string& channel, const uint8_t* data, size_t size) {
  lcm_eventlog_event_t event{};
  event.eventnum = next_event_number_++;
  event.timestamp = timestamp_us;
  event.channellen = static_cast<int32_t>(channel.size());
  event.channel = const_cast<char*>(channel.c_str());  // LCM's API is not const; it only reads
  event.datalen = static_cast<int32_t>(size);
  event.data = const_cast<uint8_t*>(data);
  if (lcm_eventlog_write_event(log_, &event) != 0) {
    throw std::runtime_error("cannot write to LCM log '" + path_ + "': " + std::strerror(errno));
  }
}

}  // namespace arm::armctl
