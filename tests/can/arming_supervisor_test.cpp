// bridge/arming_supervisor.hpp: the bridge's state, its latched fault code, and what counts as a change.
#include "arming_supervisor.hpp"

#include <gtest/gtest.h>

#include <cerrno>

namespace arm {
namespace {

constexpr int64_t kArmingMs = 1'000'000;

Fault faultOf(FaultCode code, int64_t value = 0) {
  Fault f;
  f.code = code;
  f.value = value;
  return f;
}

TEST(ArmingSupervisor, TheFirstFaultStaysLatchedAndALaterOneChangesNothing) {
  ArmingSupervisor s({500 * kArmingMs});
  ASSERT_TRUE(s.startArming(0, "arming"));
  EXPECT_TRUE(s.latch(faultOf(FaultCode::AxisNoHeartbeat, 500)));
  EXPECT_TRUE(s.faulted());
  EXPECT_FALSE(s.latch(faultOf(FaultCode::ControllerConflict)));
  EXPECT_EQ(s.fault().code, FaultCode::AxisNoHeartbeat);
  EXPECT_TRUE(s.showsFault());
}

TEST(ArmingSupervisor, TheCanLinkReplacesTheFaultAndTheSameNewsAgainIsNoChange) {
  ArmingSupervisor s({500 * kArmingMs});
  s.latch(faultOf(FaultCode::AxisError));
  EXPECT_TRUE(s.replace(faultOf(FaultCode::CanDown, ENETDOWN)));
  EXPECT_FALSE(s.replace(faultOf(FaultCode::CanDown, ENETDOWN))) << "every tick while down: compared, not worded";
  EXPECT_TRUE(s.replace(faultOf(FaultCode::CanDown, ENODEV)));
  EXPECT_TRUE(s.replace(faultOf(FaultCode::CanUpAgain, 2'000 * kArmingMs)));
  EXPECT_EQ(s.fault().code, FaultCode::CanUpAgain);
}

TEST(ArmingSupervisor, ANoteShowsOverTheFaultWithoutClearingItAndArmingClearsIt) {
  ArmingSupervisor s({500 * kArmingMs});
  s.latch(faultOf(FaultCode::BusOff));
  EXPECT_TRUE(s.set(BridgeState::Fault, "scan: listening"));
  EXPECT_FALSE(s.showsFault());
  EXPECT_EQ(s.fault().code, FaultCode::BusOff);
  EXPECT_FALSE(s.set(BridgeState::Fault, "scan: listening")) << "the same note again";
  EXPECT_TRUE(s.replace(faultOf(FaultCode::CanDown, ENETDOWN))) << "the fault shown again";
  EXPECT_TRUE(s.startArming(10 * kArmingMs, "arming"));
  EXPECT_EQ(s.fault().code, FaultCode::None);
  EXPECT_FALSE(s.faulted());
}

TEST(ArmingSupervisor, ArmingTimesOutAndAsksAgainEveryRearmInterval) {
  ArmingSupervisor s({500 * kArmingMs, 200 * kArmingMs});
  s.startArming(0, "arming");
  EXPECT_FALSE(s.rearmDue(200 * kArmingMs));
  EXPECT_TRUE(s.rearmDue(201 * kArmingMs));
  EXPECT_FALSE(s.rearmDue(300 * kArmingMs));
  EXPECT_FALSE(s.armingTimedOut(500 * kArmingMs));
  EXPECT_TRUE(s.armingTimedOut(501 * kArmingMs));
}

}  // namespace
}  // namespace arm
