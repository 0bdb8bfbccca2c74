// ARM_EXCITATION through the controller node, in-process in lockstep: an excitation sent as armctl sends it plays to
// its end with its name and progress in the status, then holds its start; one away from the arm's start is refused
// with what to do; hostile excitations are dropped (undecodable) or refused with their reason.
#include <arm/excitation_t.hpp>
#include <gtest/gtest.h>

#include <cstdint>
#include <limits>
#include <vector>

#include "../controller/excitation_fixture.hpp"
#include "excitation_message.hpp"
#include "in_process_arm.hpp"

namespace arm::test {
namespace {

const JointVector kExcitationStart{0.3, -0.5, 0.2};

std::vector<uint8_t> encode(const arm::excitation_t& m) {
  std::vector<uint8_t> bytes(static_cast<size_t>(m.getEncodedSize()));
  m.encode(bytes.data(), 0, static_cast<int>(bytes.size()));
  return bytes;
}

class ExcitationMessages : public ::testing::Test {
 protected:
  ExcitationMessages() : arm_(/*lockstep=*/true) {
    arm_.startController();
    EXPECT_TRUE(arm_.tickUntil([&] { return arm_.seen().has_status && arm_.status().states_received > 0; }));
    const int64_t id = arm_.sendJointTarget(kExcitationStart);
    EXPECT_TRUE(arm_.tickUntil([&] { return arm_.targetSettled(id); }));
    EXPECT_EQ(arm_.status().mode, "holding");
  }
  arm::excitation_t excitation(const JointVector& start) const {
    return armctl::toExcitationMessage(smallExcitation(start), "in process", 0);
  }
  InProcessArm arm_;
};

TEST_F(ExcitationMessages, AnExcitationPlaysToItsEndAndHoldsItsStart) {
  const int64_t id = arm_.sendExcitation(excitation(kExcitationStart));
  ASSERT_TRUE(arm_.tickUntil([&] { return arm_.status().target_utime == id; }));
  EXPECT_EQ(arm_.status().mode, "moving");
  EXPECT_EQ(arm_.status().target_type, arm::controller_status_t::TARGET_EXCITATION);
  EXPECT_EQ(arm_.status().program_name, "in process");
  EXPECT_EQ(arm_.status().path_space, arm::controller_status_t::PATH_NONE);
  double progress = 0.0;
  bool monotonic = true;
  ASSERT_TRUE(arm_.tickUntil([&] {
    monotonic = monotonic && arm_.status().trajectory_progress >= progress;
    progress = arm_.status().trajectory_progress;
    return arm_.status().mode == "holding";
  }, 15'000));
  EXPECT_TRUE(monotonic);
  EXPECT_EQ(arm_.status().target_utime, id);
  EXPECT_DOUBLE_EQ(arm_.status().trajectory_progress, 1.0);
  for (int i = 0; i < 3; ++i) EXPECT_NEAR(arm_.status().q[static_cast<size_t>(i)], kExcitationStart[i], 2e-3);
}

TEST_F(ExcitationMessages, OneAwayFromTheArmIsRefusedWithWhatToDo) {
  const int64_t id = arm_.sendExcitation(excitation(JointVector{0.5, -0.5, 0.2}));
  ASSERT_TRUE(arm_.tickUntil([&] { return arm_.status().last_rejected_utime == id; }));
  EXPECT_EQ(arm_.status().last_rejection.rfind("move to the excitation's start first: joint target 0.500000 -0.500000 "
                                               "0.200000 rad", 0),
            0u)
      << arm_.status().last_rejection;
  EXPECT_EQ(arm_.status().target_type, arm::controller_status_t::TARGET_JOINT) << "the target before it stays";
}

TEST_F(ExcitationMessages, HostileExcitationsAreDroppedOrRefusedWithTheirReason) {
  const DropCounters before = arm_.controller()->drops();
  arm::excitation_t good = excitation(kExcitationStart);
  good.utime = 1'000'000;
  std::vector<uint8_t> cut = encode(good);
  cut.resize(cut.size() - 10);
  arm_.publishAsIntruder(arm_.channels().excitation, cut);
  arm_.ticks(2);
  std::vector<uint8_t> huge_name = encode(good);
  huge_name[8 + 8] = 0x7f;  // the name's length: 2 GB promised in a few hundred bytes
  arm_.publishAsIntruder(arm_.channels().excitation, huge_name);
  arm_.ticks(2);
  EXPECT_EQ(arm_.controller()->drops().undecodable, before.undecodable + 2);

  arm::excitation_t nan = excitation(kExcitationStart);
  nan.a[1][2] = std::numeric_limits<double>::quiet_NaN();
  const int64_t nan_id = arm_.sendExcitation(nan);
  ASSERT_TRUE(arm_.tickUntil([&] { return arm_.status().last_rejected_utime == nan_id; }));
  EXPECT_EQ(arm_.status().last_rejection, "the excitation has a value not finite (NaN or Inf)");
  arm::excitation_t nine = excitation(kExcitationStart);
  nine.harmonics = 9;
  const int64_t nine_id = arm_.sendExcitation(nine);
  ASSERT_TRUE(arm_.tickUntil([&] { return arm_.status().last_rejected_utime == nine_id; }));
  EXPECT_EQ(arm_.status().last_rejection, "the excitation has 9 harmonics: 1 to 8");
  EXPECT_EQ(arm_.controller()->drops().non_finite, before.non_finite + 1);
  EXPECT_EQ(arm_.controller()->drops().out_of_range, before.out_of_range + 1);
  EXPECT_EQ(arm_.status().target_type, arm::controller_status_t::TARGET_JOINT) << "nothing was taken";
}

}  // namespace
}  // namespace arm::test
