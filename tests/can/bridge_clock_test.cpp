// The bridge's stamps come from its loop clock: ARM_STATE.utime rises with the monotonic clock, one period per
// round of encoder estimates, whatever the wall clock does (an NTP step back would otherwise make the
// controller drop every state as old until its stale fault; a step forwards would kick its PI with a huge dt).
#include "bridge_fixture.hpp"

namespace arm::test {
namespace {

// Every ARM_STATE the bridge publishes from its construction on, not only the newest.
struct EveryState {
  EveryState(LcmBus& lcm, const Channels& channels) {
    lcm.subscribe(channels.state, [this](const uint8_t* data, size_t size, int64_t) {
      arm::joint_state_t m;
      if (m.decode(data, 0, static_cast<int>(size)) == static_cast<int>(size)) states.push_back(m);
    }, LcmBus::Delivery::Each);
  }
  std::vector<arm::joint_state_t> states;
};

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

// Under load the bridge wakes late, with several rounds of estimates waiting: each state is stamped with when
// its round was received (the kernel's stamp; here the fake bus's), not with the wake-up that found it.
TEST_F(BridgeByHandTest, StatesFoundByOneLateWakeUpKeepTheTimesTheirRoundsArrived) {
  armByHand();
  EveryState every(lcm_, channels_);
  const std::vector<arm::joint_state_t>& states = every.states;
  const int64_t first_round_ns = now_ + 200'000;  // 0.2 ms after the tick, then one round a period
  for (int round = 0; round < 4; ++round) {
    network_.setTime(first_round_ns + round * kMs);
    const float turns = 0.01f * static_cast<float>(round + 1);
    sendEstimates(1, turns, 0.0f);
    sendEstimates(2, -turns, 0.0f);
    sendEstimates(3, turns, 0.0f);
  }
  const int64_t wake_ns = first_round_ns + 3 * kMs + 700'000;  // long after the last round
  bridge_.receiveFrames(wake_ns);
  bridge_.handleLcm(wake_ns);
  ASSERT_EQ(states.size(), 4u) << "one state per round";
  const LoopClock loop_clock(clock_);  // the bridge's: built from the same clock, not advanced since
  for (size_t k = 0; k < states.size(); ++k) {
    const int64_t round_ns = first_round_ns + static_cast<int64_t>(k) * kMs;
    EXPECT_EQ(states[k].utime, loop_clock.utimeAt(round_ns)) << "state " << k << ": its round's receive time";
    EXPECT_NE(states[k].utime, loop_clock.utimeAt(wake_ns)) << "state " << k << ": not the wake-up's";
    if (k > 0) {
      EXPECT_GT(states[k].utime, states[k - 1].utime) << "state " << k;
      EXPECT_NE(states[k].position[0], states[k - 1].position[0]) << "state " << k << ": its own sample";
    }
  }
}

// Stamps that would go back (a wall-clock step while the frames waited, or a stamp too old to carry over, after
// which younger ones follow) never make ARM_STATE's utime go back: the controller would drop those states.
TEST_F(BridgeByHandTest, AStampThatWouldGoBackNeverMakesAStatesTimeGoBack) {
  armByHand();
  EveryState every(lcm_, channels_);
  const std::vector<arm::joint_state_t>& states = every.states;
  const int64_t first_ns = now_ + 200'000;
  const std::vector<int64_t> stamps{first_ns + 2 * kMs, can::kNoReceiveTime, first_ns, first_ns + kMs};
  for (size_t round = 0; round < stamps.size(); ++round) {
    network_.setTime(stamps[round]);
    const float turns = 0.01f * static_cast<float>(round + 1);
    sendEstimates(1, turns, 0.0f);
    sendEstimates(2, -turns, 0.0f);
    sendEstimates(3, turns, 0.0f);
  }
  const int64_t wake_ns = first_ns + 3 * kMs;
  bridge_.receiveFrames(wake_ns);
  bridge_.handleLcm(wake_ns);
  ASSERT_EQ(states.size(), stamps.size()) << "one state per round, none dropped";
  const LoopClock loop_clock(clock_);
  EXPECT_EQ(states[0].utime, loop_clock.utimeAt(first_ns + 2 * kMs)) << "the first keeps its own stamp";
  for (size_t k = 1; k < states.size(); ++k) {
    EXPECT_GE(states[k].utime, states[k - 1].utime) << "state " << k << " went back";
    EXPECT_LE(states[k].utime, loop_clock.utimeAt(wake_ns)) << "state " << k << ": never after its wake-up";
  }
}

// A frame the bus did not stamp is taken as received at the wake-up that found it.
TEST_F(BridgeByHandTest, AnUnstampedRoundIsStampedWithTheWakeUp) {
  armByHand();
  network_.setTime(can::kNoReceiveTime);
  sendEstimates(1, 0.02f, 0.0f);
  sendEstimates(2, 0.02f, 0.0f);
  sendEstimates(3, 0.02f, 0.0f);
  const int64_t wake_ns = now_ + 500'000;
  bridge_.receiveFrames(wake_ns);
  bridge_.handleLcm(wake_ns);
  ASSERT_TRUE(state_.has_value());
  EXPECT_EQ(state_->utime, LoopClock(clock_).utimeAt(wake_ns));
}

}  // namespace
}  // namespace arm::test
