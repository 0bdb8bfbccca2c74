// What makes a recording unusable, each named: too short, not finite, time going back, a gap of lost states.
#include "arm_identify/recording.hpp"

#include <gtest/gtest.h>

#include <limits>

namespace arm {
namespace {

Recording steady(int ticks, double period_s) {
  Recording r(static_cast<size_t>(ticks));
  for (int k = 0; k < ticks; ++k) r[static_cast<size_t>(k)].t_s = 10.0 + k * period_s;
  return r;
}

TEST(Recording, ASteadyRecordingIsUsable) { EXPECT_EQ(recordingProblem(steady(100, 1e-3), 1e-3, 100), ""); }

TEST(Recording, AMissedTickOrTwoIsNoGap) {
  Recording r = steady(100, 1e-3);
  r.erase(r.begin() + 50, r.begin() + 52);
  EXPECT_EQ(recordingProblem(r, 1e-3, 90), "");
}

TEST(Recording, EachProblemIsNamed) {
  EXPECT_EQ(recordingProblem(steady(10, 1e-3), 1e-3, 100), "only 10 ticks recorded: identification needs at least 100");
  Recording nan = steady(100, 1e-3);
  nan[7].torque_Nm[2] = std::numeric_limits<double>::quiet_NaN();
  EXPECT_EQ(recordingProblem(nan, 1e-3, 100), "tick 7 (t = 10.007 s) holds a value that is not finite");
  Recording back = steady(100, 1e-3);
  back[20].t_s = back[19].t_s;
  EXPECT_EQ(recordingProblem(back, 1e-3, 100), "the time does not increase at tick 20 (t = 10.019 s)");
  Recording gap = steady(100, 1e-3);
  for (size_t k = 60; k < gap.size(); ++k) gap[k].t_s += 0.5;
  EXPECT_EQ(recordingProblem(gap, 1e-3, 100),
            "a gap of 0.501 s (501 periods) before t = 10.560 s: states were lost; record the run again");
}

}  // namespace
}  // namespace arm
