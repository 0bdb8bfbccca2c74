// armctl identify's offline half (--from-log), on logs written here as a run on the arm writes them: an arm the
// config does not know is simulated in-process, tracking the two planned excitations; its states, the
// controller's statuses and the excitations go into an LCM log. From the log: the recordings of each run, the
// fit, the consistent arm and the validation; and each bad log gets its reason and no parameters.
#include <arm/controller_status_t.hpp>
#include <arm/drive_torque_t.hpp>
#include <arm/joint_state_t.hpp>
#include <gtest/gtest.h>

#include <algorithm>
#include <cmath>
#include <filesystem>
#include <iostream>
#include <functional>

#include "arm_config/config.hpp"
#include "arm_identify/excitation_planner.hpp"
#include "arm_math/dynamics_regressor.hpp"
#include "excitation_message.hpp"
#include "identify_estimate.hpp"
#include "identify_recordings.hpp"
#include "lcm_log_writer.hpp"

namespace arm::armctl {
namespace {

constexpr double kPeriod_s = 1e-3;
constexpr int64_t kReportAfter_us = 150;

RigidBodyParams hiddenArm(const RigidBodyParams& shape) {
  RigidBodyParams p = shape;
  p.links = {RigidLink{0.8, 0.11, 0.004, 0.008}, RigidLink{0.6, 0.09, 0.002, -0.006},
             RigidLink{0.3, 0.012, 2e-5, 0.003}};
  p.armature_kg_m2 = {0.001, 0.0005, 2e-5};
  p.viscous_Nm_s_rad = {0.05, 0.03, 0.0008};
  p.coulomb_Nm = {0.03, 0.02, 0.0006};
  return p;
}

// What may go wrong with a run, to write a bad log.
struct RunFaults {
  bool stop_half_way = false;  // the controller drops the excitation half-way
  double gap_s = 0.0;          // states lost for this long, half-way
  bool braked = false;         // the arm does not move
};

// Drives that report their torque apart from the states, as ODrive's Get_Torques does through the bridge.
struct DriveReports {
  int every_ticks = 0;          // 0: none; the states' torque is then what the arm got
  double commanded_share = 1.0;  // the states carry the command: the drive gives only this share of it
  double report_gap_s = 0.0;    // no reports for this long, half-way through the identification run
};

class LogMaker {
 public:
  LogMaker(const std::string& path, const SystemConfig& config, const DriveReports& reports = {})
      : reports_(reports), log_(path), channels_(Channels::withPrefix(config.lcm.channel_prefix)),
        arm_(hiddenArm(config.dynamics.rigid_body), kPeriod_s, 4), model_(arm_.dynamics()) {}

  // The arm tracks the excitation: the true model's torque along it plus a PD on the error. As arm-plant does, each
  // state carries the torque averaged over the tick that ended at it (torque_lag_periods -0.5).
  void play(const FourierTrajectory& t, const std::string& name, const RunFaults& faults = {}) {
    const int64_t id = ++next_id_;
    write(channels_.excitation, toExcitationMessage(t, name, id));
    status(id, "moving");
    state_.position_rad = t.q_start;
    state_.velocity_rad_s.setZero();
    writeState(model_.inverseDynamics(t.q_start, JointVector::Zero(), JointVector::Zero()));
    const int ticks = static_cast<int>(std::lround(t.duration_s() / kPeriod_s));
    for (int k = 0; k < ticks; ++k) {
      const double t_s = k * kPeriod_s;
      if (faults.stop_half_way && k == ticks / 2) {
        status(0, "holding", "stopped: the target is dropped");
        return;
      }
      const FourierSample ref = t.sample(t_s);
      const JointVector gains(0.2, 0.05, 0.001);
      const JointVector torque =
          model_.inverseDynamics(ref.position_rad, ref.velocity_rad_s, ref.acceleration_rad_s2) +
          (400.0 * (ref.position_rad - state_.position_rad) + 40.0 * (ref.velocity_rad_s - state_.velocity_rad_s))
              .cwiseProduct(gains);
      if (!faults.braked) arm_.step(state_, torque);
      utime_ += 1000;
      const bool lost = faults.gap_s > 0.0 && t_s > t.duration_s() / 2 && t_s < t.duration_s() / 2 + faults.gap_s;
      if (!lost) writeState(torque / reports_.commanded_share);
      const bool silent = t_s > t.duration_s() / 2 && t_s < t.duration_s() / 2 + reports_.report_gap_s;
      if (reports_.every_ticks > 0 && k % reports_.every_ticks == 0 && !silent) writeReports(torque);
    }
    status(id, "holding");
  }

 private:
  template <class Message>
  void write(const std::string& channel, const Message& m) {
    std::vector<uint8_t> bytes(static_cast<size_t>(m.getEncodedSize()));
    m.encode(bytes.data(), 0, static_cast<int>(bytes.size()));
    log_.write(utime_, channel, bytes.data(), bytes.size());
  }
  void status(int64_t target, const char* mode, const std::string& message = "") {
    arm::controller_status_t s{};
    s.utime = utime_;
    s.mode = mode;
    s.message = message;
    s.target_utime = target;
    s.num_joints = 3;
    for (auto* v : {&s.target_q, &s.q_ref, &s.q, &s.q_error, &s.torque, &s.external_torque}) v->assign(3, 0.0);
    write(channels_.controller_status, s);
  }
  // Each a little after the state it goes with (kReportAfter_us), as a frame read after the encoder estimates is
  // stamped.
  void writeReports(const JointVector& torque) {
    for (int j = 0; j < 3; ++j) {
      arm::drive_torque_t r{};
      r.utime = utime_ + kReportAfter_us;
      r.state_seq = seq_ - 1;
      r.joint = j;
      r.torque = torque[j];
      r.torque_target = torque[j] / reports_.commanded_share;
      write(channels_.drive_torque, r);
    }
  }
  void writeState(const JointVector& torque) {
    arm::joint_state_t s{};
    s.utime = utime_;
    s.seq = seq_++;
    s.command_seq = s.seq;
    s.num_joints = 3;
    for (int i = 0; i < 3; ++i) {
      s.position.push_back(state_.position_rad[i]);
      s.velocity.push_back(state_.velocity_rad_s[i]);
      s.torque.push_back(torque[i]);
    }
    write(channels_.state, s);
  }

  DriveReports reports_;
  LcmLogWriter log_;
  Channels channels_;
  RigidBodyModel arm_;
  RigidBodyDynamics model_;
  JointState state_;
  int64_t utime_ = 1'000'000;
  int64_t seq_ = 0;
  int64_t next_id_ = 0;
};

class IdentifyFromLog : public ::testing::Test {
 protected:
  void SetUp() override {
    config_ = loadConfigFile(ARM_PHYSICAL_CONFIG);
    const ExcitationLimits limits = excitationLimitsOf(motionControllerConfig(config_));
    ExcitationOptions options;
    options.periods = 1;
    identify_ = planExcitation(limits, options).trajectory;
    options.variant = 1;
    validate_ = planExcitation(limits, options).trajectory;
    filter_.period_s = kPeriod_s;
    filter_.torque_lag_periods = -0.5;
  }
  std::string logPath(const std::string& name) const {
    return (std::filesystem::temp_directory_path() / ("identify_from_log_" + name + ".lcmlog")).string();
  }
  // Writes a log of both runs, the identification one with `faults`, and reads it back.
  IdentifyLog makeLog(const std::string& name, const RunFaults& faults = {}, const DriveReports& reports = {},
                      double report_lag_s = 0.0) {
    const std::string path = logPath(name);
    {
      LogMaker maker(path, config_, reports);
      maker.play(identify_, "identify", faults);
      maker.play(validate_, "validate");
    }
    IdentifyLog log = readIdentifyLog(path, Channels::withPrefix(""), report_lag_s);
    std::filesystem::remove(path);
    return log;
  }
  Identification identifyLog(const IdentifyLog& log) {
    return identifyArm(*findExcitation(log, "identify"), *findExcitation(log, "validate"), config_.dynamics.rigid_body,
                       filter_);
  }

  BaseParameters hiddenBase() const {
    return DynamicsRegressor(config_.dynamics.rigid_body).baseOf(hiddenArm(config_.dynamics.rigid_body));
  }
  // Every base parameter within `relative` of the hidden arm's, and the validation NRMS under 1 % per joint.
  void expectHiddenArm(const Identification& id, double relative, const std::string& what) const {
    const BaseParameters truth = hiddenBase();
    double worst = 0.0;
    for (int i = 0; i < kBaseParameters; ++i) {
      worst = std::max(worst, std::abs(id.base.beta[i] - truth[i]) / std::abs(truth[i]));
      EXPECT_NEAR(id.base.beta[i], truth[i], relative * std::abs(truth[i])) << baseParameterName(i);
    }
    std::cout << what << ": worst base parameter off by " << worst * 100.0 << " %, validation NRMS "
              << id.validation.nrms.transpose() * 100.0 << " %\n";
    for (int j = 0; j < 3; ++j) EXPECT_LT(id.validation.nrms[j], 0.01) << "joint " << j + 1;
  }

  SystemConfig config_;
  FourierTrajectory identify_, validate_;
  FilterOptions filter_;
};

TEST_F(IdentifyFromLog, EachRunsStatesAreFoundAndTheArmIsIdentified) {
  const IdentifyLog log = makeLog("good");
  ASSERT_EQ(log.excitations.size(), 2u);
  const ExcitationRecording& run = *findExcitation(log, "identify");
  EXPECT_TRUE(run.completed);
  EXPECT_EQ(static_cast<int>(run.ticks.size()), static_cast<int>(std::lround(identify_.duration_s() / kPeriod_s)) + 1);
  EXPECT_EQ(log.repeated_states, 0);
  EXPECT_EQ(run.trajectory.a, identify_.a) << "the log holds the excitation as it was sent";
  const Identification id = identifyLog(log);
  ASSERT_TRUE(id.ok()) << id.error;
  expectHiddenArm(id, 0.01, "from the log");
}

// Through ODrive the states carry the bridge's command, and a drive that gives 80 % of it (a torque constant off by
// a fifth) would make every inertial parameter a quarter too large; its own reports at 100 Hz are what the fit uses.
TEST_F(IdentifyFromLog, TheDrivesTorqueReportsAreTheTorqueFitted) {
  const DriveReports odrive{.every_ticks = 10, .commanded_share = 0.8};
  // Their torque is the one the state before them carries (acting half a tick before it), stamped 0.15 ms after it:
  // --report-lag says so. At 0, the smallest inertias (J2, J3) come out several per cent off, the validation NRMS
  // still under 0.03 %.
  const double report_lag_s = -0.5 * kPeriod_s - static_cast<double>(kReportAfter_us) * 1e-6;
  const IdentifyLog log = makeLog("reports", {}, odrive, report_lag_s);
  EXPECT_EQ(log.torque_reports, 3 * (std::lround(identify_.duration_s() / kPeriod_s) / 10 +
                                     std::lround(validate_.duration_s() / kPeriod_s) / 10));
  const ExcitationRecording& run = *findExcitation(log, "identify");
  for (int j = 0; j < 3; ++j) {
    EXPECT_TRUE(run.torque.reported[static_cast<size_t>(j)]);
    EXPECT_NEAR(run.torque.rate_hz[static_cast<size_t>(j)], 100.0, 1e-6);
  }
  EXPECT_LE(run.torque.cut_ticks, 20) << "only the ticks outside the reports, at the ends";
  const Identification id = identifyLog(log);
  ASSERT_TRUE(id.ok()) << id.error;
  expectHiddenArm(id, 0.02, "from the drives' reports at 100 Hz");
  const BaseParameters truth = hiddenBase();

  // The same runs with drives that report nothing: the states' torque, the command, a quarter too large throughout.
  const Identification from_states = identifyLog(makeLog("commanded", {}, {.commanded_share = 0.8}));
  ASSERT_TRUE(from_states.ok()) << from_states.error;
  for (int i = 0; i < kBaseParameters; ++i) {
    if (id.base.relative_std[i] < 1e-3) {  // the well determined ones: the command's error whole
      EXPECT_NEAR(from_states.base.beta[i] / truth[i], 1.25, 0.002) << baseParameterName(i);
    }
  }
}

TEST_F(IdentifyFromLog, DrivesThatStopReportingTheirTorqueRefuseTheRun) {
  const Identification id = identifyLog(makeLog("silent-drive", {}, {.every_ticks = 10, .report_gap_s = 0.2}));
  // "no torque for 0.210 s before t = ...": the gap is its 0.2 s and the interval on either side.
  EXPECT_NE(id.error.find("the identify run: joint 1's drive reported no torque for 0.2"), std::string::npos)
      << id.error;
  EXPECT_NE(id.error.find("(it reports every 10.0 ms): reports were lost"), std::string::npos) << id.error;
}

TEST_F(IdentifyFromLog, ARunStoppedHalfWayIsNotIdentified) {
  const Identification id = identifyLog(makeLog("stopped", {.stop_half_way = true}));
  EXPECT_EQ(id.error, "the identify run did not run to its end: stopped: the target is dropped");
}

TEST_F(IdentifyFromLog, ALogWithAGapIsNotIdentified) {
  const Identification id = identifyLog(makeLog("gap", {.gap_s = 0.5}));
  EXPECT_NE(id.error.find("the identify run: a gap of 0.50"), std::string::npos) << id.error;
  EXPECT_NE(id.error.find("states were lost"), std::string::npos) << id.error;
}

TEST_F(IdentifyFromLog, AnArmThatDoesNotMoveIsNotIdentified) {
  const Identification id = identifyLog(makeLog("braked", {.braked = true}));
  EXPECT_NE(id.error.find("joint 1 moved 0.0000 rad of the"), std::string::npos) << id.error;
  EXPECT_NE(id.error.find("the arm did not follow"), std::string::npos) << id.error;
}

TEST_F(IdentifyFromLog, AnExcitationInTheLogThatCouldNotHaveBeenPlayedIsNamed) {
  IdentifyLog log = makeLog("hostile");
  log.excitations[0].trajectory.base_frequency_hz = 0.0;  // a log from anywhere: its period would be infinite
  const Identification id = identifyLog(log);
  EXPECT_NE(id.error.find("the identify excitation in the log: "), std::string::npos) << id.error;
  EXPECT_NE(id.error.find("base_frequency_hz"), std::string::npos) << id.error;
  log.excitations[0].ticks.clear();
  log.excitations[0].trajectory = identify_;
  EXPECT_EQ(identifyLog(log).error, "the identify run: only 0 ticks recorded: identification needs at least 5000");
}

TEST_F(IdentifyFromLog, AValidationThatTheFilterLeavesNothingOfIsNotIdentified) {
  const std::string path = logPath("short-validation");
  {
    LogMaker maker(path, config_);
    maker.play(identify_, "identify");
    FourierTrajectory brief = validate_;
    brief.base_frequency_hz = 0.6;  // 1.7 s, less than the filter's 1 s at each end
    maker.play(brief, "validate");
  }
  const Identification id = identifyLog(readIdentifyLog(path, Channels::withPrefix("")));
  std::filesystem::remove(path);
  EXPECT_NE(id.error.find("the validation run leaves 0 ticks once the filter's 1 s at each end are dropped: it needs "
                          "500"),
            std::string::npos)
      << id.error;
}

TEST_F(IdentifyFromLog, ACutoffTheLoopCannotCarryIsRefused) {
  const IdentifyLog log = makeLog("cutoff");
  filter_.cutoff_hz = 501.0;
  EXPECT_EQ(identifyLog(log).error, "the filter's cutoff 501 Hz: it must be 0.05 Hz to 400 Hz, 0.4 of the loop's 1000 Hz");
}

TEST_F(IdentifyFromLog, ALogWithoutTheRunsHasNone) {
  const std::string path = logPath("empty");
  { LcmLogWriter empty(path); }
  const IdentifyLog log = readIdentifyLog(path, Channels::withPrefix(""));
  EXPECT_TRUE(log.excitations.empty());
  EXPECT_EQ(findExcitation(log, "identify"), nullptr);
  std::filesystem::remove(path);
}

}  // namespace
}  // namespace arm::armctl
