// The bridge's stamps come from its loop clock: ARM_STATE.utime rises with the monotonic clock, one period per
// round of encoder estimates, whatever the wall clock does (an NTP step back would otherwise make the
// controller drop every state as old until its stale fault; a step forwards would kick its PI with a huge dt).
#include "bridge_fixture.hpp"

namespace arm::test {
namespace {

TEST_F(BridgeTest, StateStampsFollowTheMonotonicClockThroughWallClockSteps) {
  armWithEmulator();
  std::vector<int64_t> stamps;
  const auto record = [&](int ticks) {
    for (int i = 0; i < ticks; ++i) {
      const int before = states_received_;
      tick();
      ASSERT_EQ(states_received_, before + 1) << "one state per round of estimates";
      stamps.push_back(state_->utime);
    }
  };
  record(100);
  clock_.stepWall(-10'000'000);  // the wall clock steps 10 s back...
  record(100);
  clock_.stepWall(+3'600'000'000);  // ...and an hour forwards
  record(100);
  for (size_t k = 1; k < stamps.size(); ++k) {
    ASSERT_EQ(stamps[k] - stamps[k - 1], 1000) << "state " << k << ": one period of the loop, in us";
  }
  const arm::bridge_status_t s = status();
  EXPECT_GT(s.utime, stamps.front()) << "the status is stamped on the same clock";
  EXPECT_LE(s.utime, stamps.back() + 1000);
}

}  // namespace
}  // namespace arm::test
