#pragma once
// What the reflex tests share: a supervisor fed one explicit input a tick, with the seq counted for it, and a
// signal that oscillates at a given amplitude and frequency.
#include <gtest/gtest.h>

#include <cmath>
#include <cstdint>

#include "reflexes.hpp"

namespace arm {

inline constexpr double kTestPeriod_s = 0.001;

// Feeds a supervisor: each tick() sends `input` with the next seq.
class ReflexDriver {
 public:
  explicit ReflexDriver(const ReflexSupervisor::Config& config, const DynamicsModel* model = nullptr)
      : supervisor(config, model) {
    input.torque_limit_Nm = JointVector::Constant(10.0);
  }
  const ReflexResult& tick() {
    input.state_seq = ++seq;
    return supervisor.update(input);
  }
  // n ticks of the same input; the result after the last.
  const ReflexResult& ticks(int64_t n) {
    for (int64_t i = 1; i < n; ++i) tick();
    return tick();
  }

  ReflexSupervisor supervisor;
  ReflexInput input;
  int64_t seq = 0;
};

// The result names this reflex, joint (1..3, 0 for none), value and threshold (to within `tolerance`).
inline ::testing::AssertionResult trippedWith(const ReflexResult& r, Reflex reflex, int joint, double value,
                                              double threshold, double tolerance = 1e-12) {
  if (r.reflex == reflex && r.joint == joint && std::abs(r.value - value) <= tolerance &&
      std::abs(r.threshold - threshold) <= tolerance) {
    return ::testing::AssertionSuccess();
  }
  return ::testing::AssertionFailure() << reflexName(r.reflex) << " joint " << r.joint << " value " << r.value
                                       << " threshold " << r.threshold << ", expected " << reflexName(reflex)
                                       << " joint " << joint << " value " << value << " threshold " << threshold;
}

// A sinusoid of this amplitude and frequency at tick k, whose amplitude grows by `growth` per half cycle.
inline double swing(int64_t k, double amplitude, double frequency_hz, double growth = 1.0) {
  const double t = static_cast<double>(k) * kTestPeriod_s;
  const double half_cycles = 2.0 * frequency_hz * t;
  return amplitude * std::pow(growth, half_cycles) * std::sin(2.0 * 3.141592653589793 * frequency_hz * t);
}

}  // namespace arm
