// The drives' torque reports put onto the recording's ticks (useReportedTorque): interpolated at each tick's time,
// the ticks outside the reports cut, and the reports that cannot be used named.
#include "arm_identify/reported_torque.hpp"

#include <gtest/gtest.h>

namespace arm {
namespace {

Recording ticksEvery1ms(int count) {
  Recording ticks(static_cast<size_t>(count));
  for (int k = 0; k < count; ++k) {
    ticks[static_cast<size_t>(k)].t_s = 1.0 + k * 1e-3;
    ticks[static_cast<size_t>(k)].torque_Nm = JointVector(9.0, 9.0, 9.0);  // what the states carried
  }
  return ticks;
}

// A torque that is linear in time between reports is found exactly between them.
std::vector<TorqueReport> reportsOf(double first_s, double interval_s, int count, double slope_Nm_s) {
  std::vector<TorqueReport> r;
  for (int i = 0; i < count; ++i) {
    const double t = first_s + i * interval_s;
    r.push_back({t, slope_Nm_s * (t - 1.0)});
  }
  return r;
}

// 100 Hz reports from 0.995 s to 1.295 s, of a torque t - 1 N m, with `lost` of them missing after 1.085 s: a silence
// of (lost + 1) x 10 ms before the next.
std::vector<TorqueReport> reportsWithLost(int lost) {
  std::vector<TorqueReport> r = reportsOf(0.995, 0.01, 31, 1.0);
  r.erase(r.begin() + 10, r.begin() + 10 + lost);
  return r;
}

TEST(ReportedTorque, EachTickGetsTheReportsInterpolatedAtItsTimeAndTheTicksOutsideThemAreCut) {
  Recording ticks = ticksEvery1ms(200);  // 1.000 s to 1.199 s
  TorqueReports reports;
  reports[0] = reportsOf(1.0053, 0.01, 19, 2.0);   // 1.0053 s to 1.1853 s
  reports[1] = reportsOf(0.9953, 0.01, 21, -1.0);  // 0.9953 s to 1.1953 s
  const ReportedTorqueUse use = useReportedTorque(ticks, reports);
  ASSERT_EQ(use.problem, "");
  EXPECT_TRUE(use.reported[0]);
  EXPECT_TRUE(use.reported[1]);
  EXPECT_FALSE(use.reported[2]);
  EXPECT_NEAR(use.rate_hz[0], 100.0, 1e-9);
  // Joint 1's reports span 1.0053 s to 1.1853 s: ticks 1.006 s to 1.185 s stay, 180 of the 200.
  EXPECT_EQ(use.cut_ticks, 20);
  ASSERT_EQ(ticks.size(), 180u);
  EXPECT_DOUBLE_EQ(ticks.front().t_s, 1.006);
  EXPECT_DOUBLE_EQ(ticks.back().t_s, 1.185);
  for (const RecordedTick& t : ticks) {
    EXPECT_NEAR(t.torque_Nm[0], 2.0 * (t.t_s - 1.0), 1e-12) << t.t_s;
    EXPECT_NEAR(t.torque_Nm[1], -1.0 * (t.t_s - 1.0), 1e-12) << t.t_s;
    EXPECT_EQ(t.torque_Nm[2], 9.0) << "a joint without reports keeps the states' torque";
  }
}

TEST(ReportedTorque, WithoutReportsTheStatesTorqueStays) {
  Recording ticks = ticksEvery1ms(50);
  const ReportedTorqueUse use = useReportedTorque(ticks, TorqueReports{});
  EXPECT_FALSE(use.any());
  EXPECT_EQ(use.cut_ticks, 0);
  EXPECT_EQ(ticks.size(), 50u);
  EXPECT_EQ(ticks[10].torque_Nm[1], 9.0);
}

TEST(ReportedTorque, AReportStampedAtOrBeforeTheOneBeforeItIsSkipped) {
  Recording ticks = ticksEvery1ms(100);
  TorqueReports reports;
  reports[2] = reportsOf(0.995, 0.01, 12, 1.0);
  reports[2].insert(reports[2].begin() + 5, TorqueReport{1.0, 50.0});  // out of order, and wrong
  const ReportedTorqueUse use = useReportedTorque(ticks, reports);
  ASSERT_EQ(use.problem, "");
  EXPECT_EQ(use.reports_out_of_order, 1);
  for (const RecordedTick& t : ticks) EXPECT_NEAR(t.torque_Nm[2], t.t_s - 1.0, 1e-12);
}

TEST(ReportedTorque, FourReportsLostInARowAreInterpolatedOverAndFiveRefuseTheRun) {
  TorqueReports reports;
  reports[0] = reportsWithLost(4);  // 50 ms between two
  Recording four = ticksEvery1ms(300);
  EXPECT_EQ(useReportedTorque(four, reports).problem, "");
  for (const RecordedTick& t : four) EXPECT_NEAR(t.torque_Nm[0], t.t_s - 1.0, 1e-12) << t.t_s;
  reports[0] = reportsWithLost(6);  // 70 ms between 1.085 s and 1.155 s
  Recording six = ticksEvery1ms(300);
  EXPECT_EQ(useReportedTorque(six, reports).problem,
            "joint 1's drive reported no torque for 0.070 s before t = 1.155 s (it reports every 10.0 ms): reports were "
            "lost; record the run again");
}

TEST(ReportedTorque, ALongerSilenceIsInterpolatedOverWithinTheGapAllowedTheStates) {
  TorqueReports reports;
  reports[0] = reportsWithLost(6);  // 70 ms between 1.085 s and 1.155 s
  Recording ticks = ticksEvery1ms(300);
  const ReportedTorqueUse use = useReportedTorque(ticks, reports, 0.0, 0.075);
  ASSERT_EQ(use.problem, "");
  EXPECT_NEAR(use.longest_silence_s[0], 0.070, 1e-9) << "said in the report";
  for (const RecordedTick& t : ticks) EXPECT_NEAR(t.torque_Nm[0], t.t_s - 1.0, 1e-12) << t.t_s;
  Recording shorter = ticksEvery1ms(300);
  EXPECT_NE(useReportedTorque(shorter, reports, 0.0, 0.065).problem, "") << "65 ms do not cover a 70 ms silence";
}

TEST(ReportedTorque, ADriveThatStopsReportingBeforeTheRunEndsOrStartsLateRefusesIt) {
  TorqueReports reports;
  reports[1] = reportsOf(0.995, 0.01, 20, 1.0);  // up to 1.185 s of a run that ends at 1.299 s
  Recording ticks = ticksEvery1ms(300);
  EXPECT_EQ(useReportedTorque(ticks, reports).problem,
            "joint 2's drive reported no torque for 0.114 s at the run's end (it reports every 10.0 ms): reports were "
            "lost; record the run again");
  reports[1] = reportsOf(1.105, 0.01, 20, 1.0);
  Recording late = ticksEvery1ms(300);
  EXPECT_EQ(useReportedTorque(late, reports).problem,
            "joint 2's drive reported no torque for 0.105 s at the run's start (it reports every 10.0 ms): reports "
            "were lost; record the run again");
}

TEST(ReportedTorque, ADriveWhoseReportsAreAllOutsideTheRunLeavesItTheStatesTorque) {
  TorqueReports reports;
  reports[0] = reportsOf(0.5, 0.01, 20, 1.0);  // 0.50 s to 0.69 s: an earlier run's
  Recording ticks = ticksEvery1ms(100);
  const ReportedTorqueUse use = useReportedTorque(ticks, reports);
  EXPECT_EQ(use.problem, "");
  EXPECT_FALSE(use.any());
  EXPECT_EQ(ticks.size(), 100u);
}

TEST(ReportedTorque, EachReportIsPlacedWhereItsTorqueActs) {
  TorqueReports reports;
  reports[2] = reportsOf(0.9955, 0.01, 22, 1.0);  // stamped 0.5 ms after the instant the torque t - 1 s is at
  Recording ticks = ticksEvery1ms(200);
  ASSERT_EQ(useReportedTorque(ticks, reports, -0.0005).problem, "");
  for (const RecordedTick& t : ticks) EXPECT_NEAR(t.torque_Nm[2], t.t_s - 1.0 + 0.0005, 1e-12) << t.t_s;
}

TEST(ReportedTorque, ASingleReportIsTooFew) {
  Recording ticks = ticksEvery1ms(10);
  TorqueReports reports;
  reports[1] = {TorqueReport{1.002, 0.5}};
  EXPECT_EQ(useReportedTorque(ticks, reports).problem,
            "joint 2's drive reported its torque only once: too few to record");
}

}  // namespace
}  // namespace arm
