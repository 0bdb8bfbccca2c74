#include "arm_loop/loop_clock.hpp"

#include "arm_loop/clock.hpp"

namespace arm {
namespace {

class SystemClock final : public ClockSource {
 public:
  int64_t monotonicNs() const override { return arm::monotonicNs(); }
  int64_t wallUtime() const override { return arm::wallUtime(); }
};

}  // namespace

const ClockSource& systemClock() {
  static const SystemClock clock;
  return clock;
}

}  // namespace arm
