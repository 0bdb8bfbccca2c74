// Runs in the VM: SocketCanBus's receive stamps on a real vcan0. One socket sends three frames 5 ms apart; the
// other reads them only 20 ms after the last, as a bridge woken late would. Each must carry the kernel's stamp,
// carried over to CLOCK_MONOTONIC (arm_can/receive_time.hpp): older than the late read by at least the 20 ms it
// waited, rising frame by frame, and not the time of the read. The sleeps make the lateness; no check depends on
// how long they took beyond their lower bound.
#include <time.h>
#include <unistd.h>

#include <cstdint>
#include <cstdio>

#include "arm_can/socketcan_bus.hpp"

namespace {

int64_t monotonicNowNs() {
  timespec ts{};
  clock_gettime(CLOCK_MONOTONIC, &ts);
  return int64_t{ts.tv_sec} * 1'000'000'000 + ts.tv_nsec;
}

int fail(const char* what) {
  std::fprintf(stderr, "can_stamp_probe: FAIL: %s\n", what);
  return 1;
}

}  // namespace

int main() {
  arm::can::SocketCanBus sender("vcan0", {});
  arm::can::SocketCanBus receiver("vcan0", {});
  constexpr int kFrames = 3;
  for (int k = 0; k < kFrames; ++k) {
    arm::can::CanFrame frame;
    frame.id = 0x120 + static_cast<uint32_t>(k);
    frame.len = 1;
    if (!sender.send(frame)) return fail("send");
    usleep(5'000);
  }
  usleep(20'000);
  const int64_t read_ns = monotonicNowNs();
  int64_t previous_ns = 0;
  int received = 0;
  arm::can::CanFrame frame;
  int64_t stamp_ns = 0;
  while (received < kFrames && receiver.receive(frame, stamp_ns)) {
    const double age_ms = static_cast<double>(read_ns - stamp_ns) * 1e-6;
    std::printf("frame 0x%03X: received %.3f ms before the read\n", frame.id, age_ms);
    if (stamp_ns == arm::can::kNoReceiveTime) return fail("a frame without the kernel's stamp");
    if (age_ms < 20.0 || age_ms > 1000.0) return fail("a stamp that is not the frame's time of arrival");
    if (received > 0 && stamp_ns <= previous_ns) return fail("stamps that do not rise frame by frame");
    previous_ns = stamp_ns;
    ++received;
  }
  if (received != kFrames) return fail("fewer frames than were sent");
  std::puts("can_stamp_probe: every frame carries its own time of arrival");
  return 0;
}
