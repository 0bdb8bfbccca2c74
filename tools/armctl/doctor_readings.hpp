#pragma once
// Takes armctl doctor's readings from the live machine: /proc, sysctl, ioctl, `ip -json` (the kernel's route
// to the group, the CAN link), getrlimit, a SCHED_FIFO attempt on a throwaway thread, and an LCM round trip
// on the configured URL.
#include <string>

#include "doctor_checks.hpp"

namespace arm::doctor {

struct ReadOptions {
  std::string lcm_url;         // from the config ("" = LCM's default)
  bool check_can = false;
  std::string can_interface;
  long can_bitrate_bps = 0;
  int self_test_timeout_ms = 1000;
};

Readings readMachine(const ReadOptions& options);

}  // namespace arm::doctor
