// Each reflex trips at its threshold and not below, names the right joint with its value and the threshold on the
// same side, latches until reset(), and starts its counts afresh after one. The collision reflex, whose observer
// has tests of its own (tests/unit/momentum_observer_test.cpp), is in reflexes_collision_test.cpp.
#include "reflexes.hpp"

#include <gtest/gtest.h>

#include <stdexcept>
#include <string>

#include "reflexes_test_support.hpp"

namespace arm {
namespace {

using Config = ReflexSupervisor::Config;

TEST(Reflexes, EachHasItsName) {
  EXPECT_STREQ(reflexName(Reflex::None), "none");
  EXPECT_STREQ(reflexName(Reflex::FollowingError), "following_error");
  EXPECT_STREQ(reflexName(Reflex::JointVelocity), "joint_velocity");
  EXPECT_STREQ(reflexName(Reflex::JointLimit), "joint_limit");
  EXPECT_STREQ(reflexName(Reflex::TorqueSaturation), "torque_saturation");
  EXPECT_STREQ(reflexName(Reflex::Oscillation), "oscillation");
  EXPECT_STREQ(reflexName(Reflex::LoopDelay), "loop_delay");
  EXPECT_STREQ(reflexName(Reflex::Collision), "collision");
}

TEST(Reflexes, NothingTripsAtRest) {
  ReflexDriver d(Config{});
  d.input.has_reference = true;
  d.input.loop_delay_ticks = 0;
  const ReflexResult& r = d.ticks(5000);
  EXPECT_FALSE(r.tripped());
  EXPECT_EQ(r.reflex, Reflex::None);
  EXPECT_EQ(r.joint, 0);
}

TEST(Reflexes, FollowingErrorTripsBeyondItsLimitForLongerThanItsTime) {
  Config c;
  c.following_error_limit_rad = {0.1, 0.2, 0.3};
  c.following_error_time_s = 0.05;  // 50 ticks
  ReflexDriver d(c);
  d.input.has_reference = true;
  d.input.reference_position_rad = {1.0, 1.0, 1.0};
  d.input.position_rad = {1.0, 1.2, 1.0};  // joint 2 exactly at its limit: not beyond
  EXPECT_FALSE(d.ticks(1000).tripped());
  d.input.position_rad[1] = 1.0 + 0.2 + 1e-9;
  EXPECT_FALSE(d.ticks(50).tripped()) << "for exactly its time, not longer";
  EXPECT_TRUE(trippedWith(d.tick(), Reflex::FollowingError, 2, 0.2 + 1e-9, 0.2));
}

TEST(Reflexes, FollowingErrorReportsTheSideAndNeedsAReferenceAndAnUnbrokenSpell) {
  Config c;
  c.following_error_time_s = 0.01;  // 10 ticks
  ReflexDriver d(c);
  d.input.position_rad = {0.0, 0.0, -0.25};  // beyond 0.2 on joint 3, but no reference is followed
  EXPECT_FALSE(d.ticks(1000).tripped());
  d.input.has_reference = true;
  d.ticks(10);
  d.input.position_rad[2] = 0.0;  // the spell is broken: the count starts again
  d.tick();
  d.input.position_rad[2] = -0.25;
  EXPECT_FALSE(d.ticks(10).tripped());
  EXPECT_TRUE(trippedWith(d.tick(), Reflex::FollowingError, 3, -0.25, -0.2));
}

TEST(Reflexes, JointVelocityTripsAtOnceAboveItsLimit) {
  Config c;
  c.limits.velocity_max_rad_s = {4.0, 3.0, 2.0};
  ReflexDriver d(c);
  d.input.velocity_rad_s = {4.0, -3.0, 2.0};  // at the limits: not faster
  EXPECT_FALSE(d.ticks(100).tripped());
  d.input.velocity_rad_s[1] = -3.0 - 1e-9;
  EXPECT_TRUE(trippedWith(d.tick(), Reflex::JointVelocity, 2, -3.0 - 1e-9, -3.0));
}

TEST(Reflexes, JointLimitTripsPastALimitByMoreThanTheMargin) {
  Config c;
  c.limits.min_rad = {-1.0, -2.0, -3.0};
  c.limits.max_rad = {1.0, 2.0, 3.0};
  c.joint_limit_margin_rad = {0.1, 0.1, 0.1};
  ReflexDriver d(c);
  d.input.position_rad = {1.1, -2.1, 3.0};  // past the limits by exactly the margin
  EXPECT_FALSE(d.ticks(100).tripped());
  d.input.position_rad[0] = 1.1 + 1e-9;
  EXPECT_TRUE(trippedWith(d.tick(), Reflex::JointLimit, 1, 1.1 + 1e-9, 1.0 + 0.1));

  ReflexDriver below(c);
  below.input.position_rad = {0.0, -2.1 - 1e-9, 0.0};
  EXPECT_TRUE(trippedWith(below.tick(), Reflex::JointLimit, 2, -2.1 - 1e-9, -2.0 - 0.1));
}

TEST(Reflexes, TorqueSaturationTripsAtTheLimitForLongerThanItsTime) {
  Config c;
  c.torque_saturation_fraction = 0.99;
  c.torque_saturation_time_s = 0.2;  // 200 ticks
  ReflexDriver d(c);
  d.input.torque_limit_Nm = {10.0, 5.0, 0.5};
  d.input.applied_torque_Nm = {9.9 - 1e-9, -4.95 + 1e-9, 0.0};  // just under 99 % of the limit
  EXPECT_FALSE(d.ticks(5000).tripped());
  d.input.applied_torque_Nm[1] = -5.0;  // at the limit
  EXPECT_FALSE(d.ticks(200).tripped()) << "for exactly its time, not longer";
  EXPECT_TRUE(trippedWith(d.tick(), Reflex::TorqueSaturation, 2, -5.0, -4.95));
}

// A steady oscillation of the velocity error above the floor trips; the same below it, one that decays as a
// settling move does, and a slow swing below the window's rate do not.
TEST(Reflexes, OscillationTripsWhenSustainedAboveItsFloor) {
  Config c;  // floor 0.5 rad/s, 6 half cycles within 1 s
  const auto run = [&](double amplitude, double hz, double growth, int joint) {
    ReflexDriver d(c);
    for (int64_t k = 0; k < 5000; ++k) {
      d.input.velocity_rad_s.setZero();
      d.input.velocity_rad_s[joint] = swing(k, amplitude, hz, growth);
      if (d.tick().tripped()) break;
    }
    return d.supervisor.result();
  };
  const ReflexResult steady = run(0.51, 10.0, 1.0, 1);
  ASSERT_EQ(steady.reflex, Reflex::Oscillation);
  EXPECT_EQ(steady.joint, 2);
  EXPECT_NEAR(steady.value, 0.51, 1e-3);
  EXPECT_EQ(steady.threshold, 0.5);
  EXPECT_EQ(run(0.49, 10.0, 1.0, 1).reflex, Reflex::None) << "below the floor";
  EXPECT_EQ(run(3.0, 10.0, 0.6, 0).reflex, Reflex::None) << "a decaying swing: a move settling";
  EXPECT_EQ(run(3.0, 2.0, 1.0, 0).reflex, Reflex::None) << "2 Hz: fewer than 6 half cycles in a second";
  const ReflexResult growing = run(0.2, 12.0, 1.2, 2);
  ASSERT_EQ(growing.reflex, Reflex::Oscillation);
  EXPECT_EQ(growing.joint, 3);
  EXPECT_GT(growing.value, 0.5);
}

TEST(Reflexes, OscillationWatchesTheVelocityErrorWhileFollowingAReference) {
  ReflexDriver d(Config{});
  d.input.has_reference = true;
  for (int64_t k = 0; k < 5000; ++k) {
    d.input.velocity_rad_s[0] = swing(k, 2.0, 10.0);
    d.input.reference_velocity_rad_s[0] = d.input.velocity_rad_s[0] + 0.01 * swing(k, 1.0, 10.0);
    ASSERT_FALSE(d.tick().tripped()) << "a reference that swings is followed, not an oscillation";
  }
}

TEST(Reflexes, LoopDelayTripsWhenLateStatesPersist) {
  Config c;
  c.loop_delay = {2, 100, 10};  // worst case 2 ticks; more than 10 of the last 100 states late or lost
  ReflexDriver d(c);
  d.input.loop_delay_ticks = 2;  // at the worst case: on time
  EXPECT_FALSE(d.ticks(1000).tripped());
  d.input.loop_delay_ticks = 3;
  EXPECT_FALSE(d.ticks(10).tripped()) << "10 late states are the limit, not beyond it";
  d.input.loop_delay_ticks = 2;
  EXPECT_FALSE(d.ticks(90).tripped()) << "they leave the window after 100 states";
  d.input.loop_delay_ticks = 3;
  EXPECT_FALSE(d.tick().tripped()) << "the first late state has left the window";
  d.input.loop_delay_ticks = 2;
  d.ticks(100);
  d.input.loop_delay_ticks = 3;
  d.ticks(10);
  EXPECT_TRUE(trippedWith(d.tick(), Reflex::LoopDelay, 0, 11.0, 10.0));
}

TEST(Reflexes, LoopDelayCountsLostStatesAndNotARestart) {
  Config c;
  c.loop_delay = {0, 100, 10};
  ReflexDriver d(c);
  d.input.loop_delay_ticks = 0;
  d.ticks(200);
  d.seq += 9;  // nine states lost in a stall: the next one answers a command from before them, 9 ticks late
  d.input.loop_delay_ticks = 9;
  EXPECT_FALSE(d.tick().tripped()) << "ten late: the limit";
  d.input.loop_delay_ticks = 0;
  d.ticks(100);
  d.seq = 0;  // the plant restarted: its seq starts again, nothing is lost
  EXPECT_FALSE(d.ticks(100).tripped());
  d.seq += 10;
  d.input.loop_delay_ticks = 10;
  const ReflexResult& r = d.tick();
  ASSERT_EQ(r.reflex, Reflex::LoopDelay);
  EXPECT_EQ(r.value, 11.0);
  EXPECT_EQ(d.supervisor.config().loop_delay.late_or_lost_limit, 10);
}

TEST(Reflexes, LoopDelayCountsEachLostStateWhenTheDelayIsUnknown) {
  Config c;
  c.loop_delay = {0, 100, 10};
  ReflexDriver d(c);
  d.input.loop_delay_ticks = -1;  // no command known to have been applied: the gap alone says how late
  d.ticks(200);
  d.seq += 10;
  EXPECT_FALSE(d.tick().tripped()) << "10 lost: the limit";
  d.ticks(100);
  d.seq += 11;
  EXPECT_TRUE(trippedWith(d.tick(), Reflex::LoopDelay, 0, 11.0, 10.0));
}

TEST(Reflexes, LoopDelayTakesALossyLinksScatteredGapsForOnTimeAndAStallForLate) {
  Config c;
  c.loop_delay = {1, 100, 10};  // a loop proven with one tick of delay
  ReflexDriver d(c);
  d.input.loop_delay_ticks = 0;
  d.ticks(100);
  // Every fifth state lost: the one after it answers a command from before the gap, one tick old: on time.
  for (int i = 0; i < 200; ++i) {
    d.seq += 1;
    d.input.loop_delay_ticks = 1;
    ASSERT_FALSE(d.tick().tripped()) << "scattered loss " << i;
    d.input.loop_delay_ticks = 0;
    ASSERT_FALSE(d.ticks(4).tripped());
  }
  d.seq += 20;  // a stall of 20 ticks: those states were late with the one after them
  d.input.loop_delay_ticks = 20;
  EXPECT_TRUE(trippedWith(d.tick(), Reflex::LoopDelay, 0, 21.0, 10.0));
}

TEST(Reflexes, LoopDelayCountsAStateSentAgainAsLateNotAsARestart) {
  Config c;
  c.loop_delay = {2, 100, 10};
  ReflexDriver d(c);
  d.input.loop_delay_ticks = 1;
  d.ticks(200);
  // A lockstep plant resends its state when no answer came in time: the same seq again, each time late.
  for (int resend = 0; resend < 10; ++resend) {
    --d.seq;
    ASSERT_FALSE(d.tick().tripped()) << "resend " << resend + 1 << ": 10 are the limit";
  }
  --d.seq;
  EXPECT_TRUE(trippedWith(d.tick(), Reflex::LoopDelay, 0, 11.0, 10.0)) << "the window was not wiped by a resend";
}

TEST(Reflexes, TheFirstReflexLatchesUntilReset) {
  Config c;
  c.following_error_time_s = 0.01;
  ReflexDriver d(c);
  d.input.velocity_rad_s[2] = 5.0;
  ASSERT_EQ(d.tick().reflex, Reflex::JointVelocity);
  d.input.velocity_rad_s[2] = 0.0;  // the cause is gone, and another one comes
  d.input.position_rad[0] = 100.0;
  const ReflexResult& r = d.ticks(100);
  EXPECT_EQ(r.reflex, Reflex::JointVelocity);
  EXPECT_EQ(r.joint, 3);
  EXPECT_EQ(r.value, 5.0);
  d.supervisor.reset();
  EXPECT_FALSE(d.supervisor.tripped());
  EXPECT_EQ(d.supervisor.result().joint, 0);
  EXPECT_EQ(d.tick().reflex, Reflex::JointLimit);
  EXPECT_EQ(d.supervisor.result().joint, 1);
}

TEST(Reflexes, ResetStartsEveryCountAfresh) {
  Config c;
  c.following_error_time_s = 0.01;  // 10 ticks
  c.torque_saturation_time_s = 0.01;
  ReflexDriver d(c);
  d.input.has_reference = true;
  d.input.position_rad[0] = 0.3;
  d.input.applied_torque_Nm[1] = 10.0;
  d.ticks(10);
  d.supervisor.reset();
  EXPECT_FALSE(d.ticks(10).tripped()) << "the spells before the reset do not count";
  EXPECT_EQ(d.tick().reflex, Reflex::FollowingError) << "checked first on the same tick";
}

TEST(Reflexes, ConfigsOutsideTheirRangesAreRefusedNamingWhat) {
  const auto message = [](const Config& c) {
    try {
      ReflexSupervisor s(c, nullptr);
    } catch (const std::invalid_argument& e) {
      return std::string(e.what());
    }
    return std::string();
  };
  Config c;
  c.following_error_time_s = -1.0;
  EXPECT_NE(message(c).find("following_error_time_s"), std::string::npos);
  c = Config{};
  c.contact_threshold_Nm[1] = 6.0;
  EXPECT_NE(message(c).find("contact threshold"), std::string::npos);
  c = Config{};
  c.oscillation.half_cycles = 1;
  EXPECT_NE(message(c).find("half cycles"), std::string::npos);
  c = Config{};
  c.loop_delay.window_ticks = 5000;
  EXPECT_NE(message(c).find("window"), std::string::npos);
  c = Config{};
  c.period_s = 0.0;
  EXPECT_FALSE(message(c).empty());
}

}  // namespace
}  // namespace arm
