// Recording, replaying and plotting a run: the real lcm-logger records the lockstep arm moving to a pose,
// armctl log2csv exports it, armctl plot draws it, and lcm-logplayer replays it onto another network.
#include <arm/controller_status_t.hpp>
#include <arm/joint_state_t.hpp>
#include <gtest/gtest.h>
#include <lcm/eventlog.h>

#include <cmath>
#include <csignal>
#include <filesystem>
#include <fstream>
#include <map>
#include <sstream>
#include "arm_math/angles.hpp"
#include "arm_system.hpp"
#include "file_wait.hpp"

namespace arm::test {
namespace {

constexpr auto kCommandTimeout = std::chrono::seconds(120);
const std::vector<std::string> kColumns{"t_s",      "utime",    "seq",          "q1",     "q2",     "q3",
                                        "q_ref1",   "q_ref2",   "q_ref3",       "torque1", "torque2", "torque3",
                                        "tool_x",   "tool_y",   "tool_alpha",   "target_x", "target_y",
                                        "target_alpha", "mode",   "program_move", "motion_state"};

std::vector<std::string> splitCsv(const std::string& line) {
  std::vector<std::string> fields;
  std::stringstream in(line);
  std::string field;
  while (std::getline(in, field, ',')) fields.push_back(field);
  if (!line.empty() && line.back() == ',') fields.emplace_back();
  return fields;
}

std::vector<std::vector<std::string>> readCsv(const std::string& path) {
  std::ifstream in(path);
  std::vector<std::vector<std::string>> rows;
  std::string line;
  while (std::getline(in, line)) rows.push_back(splitCsv(line));
  return rows;
}

const std::string& field(const std::vector<std::string>& row, const std::string& column) {
  for (size_t i = 0; i < kColumns.size(); ++i) {
    if (kColumns[i] == column) return row.at(i);
  }
  throw std::invalid_argument("no column " + column);
}

double num(const std::vector<std::string>& row, const std::string& column) { return std::stod(field(row, column)); }

RunResult armctl(const std::string& dir, const std::string& name, const std::vector<std::string>& args) {
  std::vector<std::string> argv{ARM_ARMCTL_BIN};
  argv.insert(argv.end(), args.begin(), args.end());
  return runCommand(argv, kCommandTimeout, dir + "/" + name + ".log");
}

// lcm-logger recording the lockstep arm while it moves to (0.3, 0.1) m, 30 deg. Each test records its own
// run on its own port, so that ctest may run them at once.
class RecordedRun : public ::testing::Test {
 protected:
  void record(int port) {
    system_ = std::make_unique<ArmSystem>(::testing::UnitTest::GetInstance()->current_test_info()->name(), port);
    log_ = system_->dir() + "/run.lcm";
    ChildProcess logger({"/usr/bin/env", "lcm-logger", "--lcm-url=" + system_->url(), "--quiet", "--force", log_},
                        system_->dir() + "/lcm-logger.log");
    system_->startPlant(true);
    system_->startController();
    const bool recording = system_->waitFor([&] {
      std::error_code ec;
      return std::filesystem::file_size(log_, ec) > 10000 || !logger.running();
    });
    ASSERT_TRUE(recording && logger.running()) << logger.log();
    const int64_t id = system_->sendPoseTarget(0.3, 0.1, degToRad(30.0));
    ASSERT_TRUE(system_->waitFor([&] { return system_->targetSettled(id); })) << system_->diagnostics();
    ASSERT_EQ(system_->listener().status().mode, "holding");
    ASSERT_TRUE(system_->waitTicks(500));
    // lcm-logger writes from a queue; on a loaded machine it lags, and SIGINT drops what is still queued.
    // So it is stopped only once the log holds the state last seen here: looked at after each write to it.
    const int64_t last_seen = system_->listener().state().seq;
    ASSERT_TRUE(waitForFile(log_, [&] { return lastLoggedSeq() >= last_seen; }, std::chrono::seconds(60), logger.pid()))
        << "lcm-logger did not write seq " << last_seen << "\n" << logger.log();
    logger.signal(SIGINT);
    ASSERT_EQ(logger.wait(std::chrono::seconds(30)), std::optional<int>(0)) << logger.log();
  }

  int64_t lastLoggedSeq() {
    const std::string csv = system_->dir() + "/so-far.csv";
    if (armctl(system_->dir(), "so-far", {"log2csv", log_, "-o", csv}).exit_status != 0) return -1;
    const auto rows = readCsv(csv);
    return rows.size() < 2 ? -1 : static_cast<int64_t>(num(rows.back(), "seq"));
  }

  std::unique_ptr<ArmSystem> system_;
  std::string log_;
};

TEST_F(RecordedRun, Log2csvExportsEveryStateWithTheControllersView) {
  ASSERT_NO_FATAL_FAILURE(record(7872));
  const std::string csv = system_->dir() + "/run.csv";
  const RunResult r = armctl(system_->dir(), "log2csv", {"log2csv", log_, "-o", csv});
  ASSERT_EQ(r.exit_status, 0) << r.output;
  const auto rows = readCsv(csv);
  ASSERT_GT(rows.size(), 1000u) << r.output;  // the move alone takes well over a second of simulated time
  EXPECT_EQ(rows[0], kColumns);
  EXPECT_NE(r.output.find(std::to_string(rows.size() - 1) + " joint states"), std::string::npos) << r.output;

  // The plant's clock is simulated: 1 ms per seq, so every row's time stamp follows from its seq.
  const double seq0 = num(rows[1], "seq");
  const double utime0 = num(rows[1], "utime");
  EXPECT_EQ(num(rows[1], "t_s"), 0.0);
  for (size_t i = 2; i < rows.size(); ++i) {
    ASSERT_EQ(rows[i].size(), kColumns.size()) << "row " << i;
    ASSERT_GT(num(rows[i], "seq"), num(rows[i - 1], "seq")) << "row " << i;
    ASSERT_GT(num(rows[i], "utime"), num(rows[i - 1], "utime")) << "row " << i;
    ASSERT_EQ(num(rows[i], "utime") - utime0, (num(rows[i], "seq") - seq0) * 1000.0) << "row " << i;
  }

  // The end of the run: holding the target, at the elbow-up IK solution (docs/armctl.md: armctl ik 0.3 0.1 30).
  const auto& last = rows.back();
  EXPECT_EQ(field(last, "mode"), "holding");
  EXPECT_EQ(field(last, "program_move"), "") << "a single target is no program";
  EXPECT_EQ(field(last, "motion_state"), "running");
  EXPECT_NEAR(radToDeg(num(last, "q1")), 56.196, 0.05);
  EXPECT_NEAR(radToDeg(num(last, "q2")), -75.522, 0.05);
  EXPECT_NEAR(radToDeg(num(last, "q3")), 49.326, 0.05);
  EXPECT_NEAR(num(last, "tool_x"), 0.3, 1e-4);
  EXPECT_NEAR(num(last, "tool_y"), 0.1, 1e-4);
  EXPECT_NEAR(num(last, "target_x"), 0.3, 1e-12);
  EXPECT_NEAR(num(last, "target_y"), 0.1, 1e-12);
  EXPECT_NEAR(num(last, "target_alpha"), degToRad(30.0), 1e-12);
  for (const char* j : {"1", "2", "3"}) {
    EXPECT_NEAR(num(last, std::string("q_ref") + j), num(last, std::string("q") + j), degToRad(0.05)) << j;
  }
  // Holding against gravity takes torque on joints 1 and 2.
  EXPECT_GT(std::abs(num(last, "torque1")), 0.1);
}

TEST_F(RecordedRun, PlotDrawsAPng) {
  ASSERT_NO_FATAL_FAILURE(record(7874));
  const std::string png = system_->dir() + "/run.png";
  const RunResult r = armctl(system_->dir(), "plot", {"plot", log_, "-o", png});
  ASSERT_EQ(r.exit_status, 0) << r.output;
  EXPECT_NE(r.output.find("wrote " + png), std::string::npos) << r.output;
  std::ifstream in(png, std::ios::binary);
  std::string bytes((std::istreambuf_iterator<char>(in)), std::istreambuf_iterator<char>());
  ASSERT_GT(bytes.size(), 30u * 1024u);  // four panels of curves; an empty picture is a few KB
  EXPECT_EQ(bytes.substr(0, 8), std::string("\x89PNG\r\n\x1a\n", 8));
  EXPECT_EQ(bytes.substr(12, 4), "IHDR");
  const auto be32 = [&](size_t at) {
    return static_cast<uint32_t>(static_cast<uint8_t>(bytes[at])) << 24 |
           static_cast<uint32_t>(static_cast<uint8_t>(bytes[at + 1])) << 16 |
           static_cast<uint32_t>(static_cast<uint8_t>(bytes[at + 2])) << 8 | static_cast<uint8_t>(bytes[at + 3]);
  };
  EXPECT_EQ(be32(16), 1600u);  // width
  EXPECT_EQ(be32(20), 1100u);  // height
}

TEST_F(RecordedRun, LogplayerReplaysTheRunOntoAnotherNetwork) {
  ASSERT_NO_FATAL_FAILURE(record(7875));
  const std::string csv = system_->dir() + "/replay.csv";
  ASSERT_EQ(armctl(system_->dir(), "log2csv-replay", {"log2csv", log_, "-o", csv}).exit_status, 0);
  std::map<int64_t, std::vector<std::string>> recorded;  // by seq
  const auto rows = readCsv(csv);
  for (size_t i = 1; i < rows.size(); ++i) recorded[static_cast<int64_t>(num(rows[i], "seq"))] = rows[i];

  const std::string url = privateLcmUrl(7873);
  LcmBus bus(url);
  ArmListener listener(bus, Channels::withPrefix(""));
  ChildProcess player({"/usr/bin/env", "lcm-logplayer", "--lcm-url=" + url, "--speed=4", log_},
                      system_->dir() + "/lcm-logplayer.log");
  // UDP may drop a datagram on a loaded machine, so the check is on what did arrive: recorded states,
  // byte for byte, up to (nearly) the end of the run.
  int64_t checked = 0;
  int64_t last_seq = -1;
  while (player.running() || checked == 0) {
    if (!listener.spinOnce(10) || !listener.hasState()) continue;
    const auto& state = listener.state();
    if (state.seq == last_seq) continue;
    last_seq = state.seq;
    const auto row = recorded.find(state.seq);
    ASSERT_NE(row, recorded.end()) << "replayed seq " << state.seq << " was not recorded";
    ASSERT_EQ(static_cast<double>(state.utime), num(row->second, "utime"));
    ASSERT_EQ(state.position[0], num(row->second, "q1"));
    ASSERT_EQ(state.position[1], num(row->second, "q2"));
    ++checked;
    if (!player.running()) break;
  }
  EXPECT_EQ(player.wait(std::chrono::seconds(10)), std::optional<int>(0)) << player.log();
  EXPECT_GT(checked, 10) << player.log();
  EXPECT_GT(last_seq, recorded.rbegin()->first - 500) << "the replay stopped short of the end";
  EXPECT_TRUE(listener.hasStatus());
}

// A hand-made log: good and broken messages, on the default channels and under a prefix.
class HandMadeLog {
 public:
  explicit HandMadeLog(const std::string& path) : log_(lcm_eventlog_create(path.c_str(), "w")) {}
  ~HandMadeLog() { lcm_eventlog_destroy(log_); }
  template <class Message>
  void write(const std::string& channel, const Message& m) {
    std::vector<uint8_t> bytes(static_cast<size_t>(m.getEncodedSize()));
    m.encode(bytes.data(), 0, static_cast<int>(bytes.size()));
    writeBytes(channel, bytes);
  }
  void writeBytes(const std::string& channel, std::vector<uint8_t> bytes) {
    lcm_eventlog_event_t event{};
    event.timestamp = ++time_us_;
    event.channellen = static_cast<int32_t>(channel.size());
    event.datalen = static_cast<int32_t>(bytes.size());
    event.channel = const_cast<char*>(channel.c_str());
    event.data = bytes.data();
    lcm_eventlog_write_event(log_, &event);
  }

 private:
  lcm_eventlog_t* log_;
  int64_t time_us_ = 1000;
};

arm::joint_state_t stateAt(int64_t seq) {
  arm::joint_state_t s{};
  s.utime = 1000 * seq;
  s.seq = seq;
  s.command_seq = seq - 1;
  s.num_joints = 3;
  s.position = {0.1 * static_cast<double>(seq), 0.2, 0.3};
  s.velocity = {0, 0, 0};
  s.torque = {1, 2, 3};
  return s;
}

TEST(ArmctlLog, CountsAndSkipsMalformedEventsAndHonoursTheChannelPrefix) {
  const std::string dir = testDirectory("log_malformed");
  const std::string path = dir + "/hand.lcm";
  {
    HandMadeLog log(path);
    log.write("ARM2_ARM_STATE", stateAt(1));
    std::vector<uint8_t> truncated(static_cast<size_t>(stateAt(2).getEncodedSize()));
    stateAt(2).encode(truncated.data(), 0, static_cast<int>(truncated.size()));
    truncated.resize(truncated.size() - 8);
    log.writeBytes("ARM2_ARM_STATE", truncated);
    arm::joint_state_t nan = stateAt(3);
    nan.position[1] = std::nan("");
    log.write("ARM2_ARM_STATE", nan);
    log.writeBytes("ARM2_ARM_CONTROLLER_STATUS", {1, 2, 3, 4, 5});
    log.write("ARM2_ARM_STATE", stateAt(4));
    log.write("ARM2_ARM_STATE", stateAt(4));  // a lockstep resend
    log.write("ARM_STATE", stateAt(9));       // another arm's
  }
  const RunResult r = armctl(dir, "prefixed", {"log2csv", path, "--channel-prefix", "ARM2_", "-o", dir + "/out.csv"});
  ASSERT_EQ(r.exit_status, 0) << r.output;
  EXPECT_NE(r.output.find("7 events: 2 joint states, 0 controller statuses, 1 repeated states kept once; "
                          "skipped malformed: 2 states, 1 controller statuses"),
            std::string::npos)
      << r.output;
  const auto rows = readCsv(dir + "/out.csv");
  ASSERT_EQ(rows.size(), 3u);
  EXPECT_EQ(num(rows[1], "seq"), 1.0);
  EXPECT_EQ(num(rows[2], "seq"), 4.0);
  EXPECT_NEAR(num(rows[2], "q1"), 0.4, 1e-12);
  EXPECT_NEAR(num(rows[2], "t_s"), 0.003, 1e-12);
  EXPECT_EQ(rows[2].back(), "");  // no controller status yet: empty cells

  const RunResult other = armctl(dir, "default-prefix", {"log2csv", path});
  ASSERT_EQ(other.exit_status, 0) << other.output;
  EXPECT_NE(other.output.find("\n0.000000,9000,9,0.9"), std::string::npos) << other.output;
}

TEST(ArmctlLog, ALogWithoutStatesOrNotALogFailsWithAReason) {
  const std::string dir = testDirectory("log_bad");
  std::ofstream(dir + "/empty.lcm").close();
  std::ofstream(dir + "/text.lcm") << "this is not an LCM log\n";
  for (const char* name : {"empty.lcm", "text.lcm"}) {
    for (const char* command : {"log2csv", "plot"}) {
      const RunResult r = armctl(dir, std::string(command) + "-" + name, {command, dir + "/" + name, "-o", dir + "/x"});
      EXPECT_EQ(r.exit_status, 1) << command << " " << name << "\n" << r.output;
      EXPECT_NE(r.output.find("no joint states on channel 'ARM_STATE'"), std::string::npos) << r.output;
    }
  }
  EXPECT_FALSE(std::filesystem::exists(dir + "/x"));
  const RunResult missing = armctl(dir, "missing", {"plot", dir + "/nonexistent.lcm"});
  EXPECT_EQ(missing.exit_status, 2) << missing.output;
  EXPECT_NE(missing.output.find("nonexistent.lcm"), std::string::npos) << missing.output;
}

}  // namespace
}  // namespace arm::test
