// candump -L log lines (the format canplayer replays) and SocketCAN error frames in words.
// Golden lines are written by hand: "(<seconds>.<6-digit microseconds>) <iface> <id>#<hex bytes>", a 3-digit
// id for standard frames, "R" for an RTR, and 8 hex digits with CAN_ERR_FLAG (0x20000000) for error frames.
#include "arm_can/candump_log.hpp"

#include <gtest/gtest.h>
#include <linux/can.h>
#include <linux/can/error.h>
#include <unistd.h>

#include <cstdio>
#include <cstdlib>
#include <fstream>
#include <stdexcept>
#include <string>
#include <vector>

#include "arm_can/can_errors.hpp"

namespace arm::can {
namespace {

CanFrame dataFrame(uint32_t id, std::initializer_list<uint8_t> bytes) {
  CanFrame frame;
  frame.id = id;
  frame.len = static_cast<uint8_t>(bytes.size());
  std::size_t i = 0;
  for (const uint8_t b : bytes) frame.data.at(i++) = b;
  return frame;
}

CanFrame errorFrame(uint32_t classes, uint8_t controller_byte = 0) {
  CanFrame frame;
  frame.error = true;
  frame.id = classes;
  frame.len = 8;  // CAN_ERR_DLC
  frame.data[1] = controller_byte;
  return frame;
}

// ---- formatCandumpLine -----------------------------------------------------------------------------------

TEST(CandumpLine, SetInputTorqueGolden) {
  // Node 3 Set_Input_Torque 1.5 N m: id 3 << 5 | 0x0E = 0x06E; 1.5f = 0x3FC00000, little-endian 00 00 C0 3F.
  const CanFrame frame = dataFrame(0x06E, {0x00, 0x00, 0xC0, 0x3F});
  EXPECT_EQ(formatCandumpLine(frame, 1'000'002, "vcan0"), "(1.000002) vcan0 06E#0000C03F");
}

TEST(CandumpLine, RtrFrameIsPrintedWithR) {
  CanFrame frame;
  frame.id = 0x063;  // node 3 Get_Error request
  frame.rtr = true;
  EXPECT_EQ(formatCandumpLine(frame, 12'000'001, "vcan0"), "(12.000001) vcan0 063#R");
}

TEST(CandumpLine, ZeroLengthFrameHasNothingAfterTheHash) {
  const CanFrame frame = dataFrame(0x002, {});  // node 0 Estop
  EXPECT_EQ(formatCandumpLine(frame, 0, "can0"), "(0.000000) can0 002#");
}

TEST(CandumpLine, ErrorFrameHasEightHexDigitsWithTheErrorFlag) {
  // Bus-off is class 0x40; with CAN_ERR_FLAG 0x20000000 that is 20000040, then the 8 data bytes.
  const CanFrame frame = errorFrame(CAN_ERR_BUSOFF);
  EXPECT_EQ(formatCandumpLine(frame, 3'000'000, "vcan0"), "(3.000000) vcan0 20000040#0000000000000000");
  // Controller problem 0x04 with rx overflow (0x01) in byte 1.
  const CanFrame crtl = errorFrame(CAN_ERR_CRTL, CAN_ERR_CRTL_RX_OVERFLOW);
  EXPECT_EQ(formatCandumpLine(crtl, 3'000'000, "vcan0"), "(3.000000) vcan0 20000004#0001000000000000");
}

TEST(CandumpLine, EightByteFrameAndMicrosecondPadding) {
  // Node 1 encoder estimates: pos 1.0f = 0x3F800000, vel -2.0f = 0xC0000000.
  const CanFrame frame = dataFrame(0x029, {0x00, 0x00, 0x80, 0x3F, 0x00, 0x00, 0x00, 0xC0});
  EXPECT_EQ(formatCandumpLine(frame, 1'702'412'345'000'042, "vcan0"),
            "(1702412345.000042) vcan0 029#0000803F000000C0");
  EXPECT_EQ(formatCandumpLine(dataFrame(0x7FF, {0xAB}), 5, "can1"), "(0.000005) can1 7FF#AB");
}

TEST(CandumpLine, OnlyTheFirstLenBytesArePrinted) {
  CanFrame frame = dataFrame(0x038, {0x01});  // node 1 Clear_Errors, identify
  frame.data[1] = 0xEE;                       // beyond len: not on the wire
  EXPECT_EQ(formatCandumpLine(frame, 1'000'000, "vcan0"), "(1.000000) vcan0 038#01");
}

// ---- CandumpLog ------------------------------------------------------------------------------------------

class TempFile {
 public:
  TempFile() {
    char name[] = "/tmp/arm_can_candump_XXXXXX";
    const int fd = mkstemp(name);
    if (fd < 0) throw std::runtime_error("mkstemp failed");
    close(fd);
    path_ = name;
  }
  ~TempFile() { std::remove(path_.c_str()); }
  TempFile(const TempFile&) = delete;
  TempFile& operator=(const TempFile&) = delete;
  const std::string& path() const { return path_; }

 private:
  std::string path_;
};

std::vector<std::string> readLines(const std::string& path) {
  std::ifstream in(path);
  std::vector<std::string> lines;
  for (std::string line; std::getline(in, line);) lines.push_back(line);
  return lines;
}

// A reader of candump -L lines as canplayer parses them: "(sec.usec) iface ID#DATA" or "ID#R".
struct ParsedLine {
  long long seconds = 0;
  long long micros = 0;
  std::string interface;
  CanFrame frame;
};

bool parseLine(const std::string& line, ParsedLine& out) {
  char iface[32] = {};
  char body[64] = {};
  if (std::sscanf(line.c_str(), "(%lld.%6lld) %31s %63s", &out.seconds, &out.micros, iface, body) != 4) return false;
  out.interface = iface;
  const std::string text = body;
  const auto hash = text.find('#');
  if (hash == std::string::npos) return false;
  const std::string id = text.substr(0, hash);
  const std::string data = text.substr(hash + 1);
  const unsigned long raw_id = std::strtoul(id.c_str(), nullptr, 16);
  out.frame = CanFrame{};
  if (id.size() == 8) {
    out.frame.error = (raw_id & CAN_ERR_FLAG) != 0;
    out.frame.id = static_cast<uint32_t>(raw_id & CAN_ERR_MASK);
  } else if (id.size() == 3) {
    out.frame.id = static_cast<uint32_t>(raw_id);
  } else {
    return false;
  }
  if (data == "R") {
    out.frame.rtr = true;
    return true;
  }
  if (data.size() % 2 != 0 || data.size() > 16) return false;
  out.frame.len = static_cast<uint8_t>(data.size() / 2);
  for (std::size_t i = 0; i < out.frame.len; ++i) {
    out.frame.data[i] = static_cast<uint8_t>(std::strtoul(data.substr(2 * i, 2).c_str(), nullptr, 16));
  }
  return true;
}

TEST(CandumpLog, WritesOneLinePerFrameThatAReaderReadsBack) {
  TempFile file;
  CanFrame rtr;
  rtr.id = 0x043;
  rtr.rtr = true;
  const std::vector<CanFrame> frames{
      dataFrame(0x06E, {0x00, 0x00, 0xC0, 0x3F}),
      rtr,
      dataFrame(0x002, {}),
      errorFrame(CAN_ERR_CRTL, CAN_ERR_CRTL_TX_PASSIVE),
      dataFrame(0x021, {0x00, 0x00, 0x00, 0x00, 0x08, 0x00, 0x00, 0x00}),
  };
  {
    CandumpLog log(file.path(), "vcan0");
    for (std::size_t i = 0; i < frames.size(); ++i) log.write(frames[i], 1'000'000 + static_cast<int64_t>(i));
    log.flush();
  }
  const std::vector<std::string> lines = readLines(file.path());
  ASSERT_EQ(lines.size(), frames.size());
  EXPECT_EQ(lines[0], "(1.000000) vcan0 06E#0000C03F");
  EXPECT_EQ(lines[1], "(1.000001) vcan0 043#R");
  EXPECT_EQ(lines[2], "(1.000002) vcan0 002#");
  EXPECT_EQ(lines[3], "(1.000003) vcan0 20000004#0020000000000000");
  EXPECT_EQ(lines[4], "(1.000004) vcan0 021#0000000008000000");
  for (std::size_t i = 0; i < frames.size(); ++i) {
    SCOPED_TRACE(lines[i]);
    ParsedLine parsed;
    ASSERT_TRUE(parseLine(lines[i], parsed));
    EXPECT_EQ(parsed.seconds, 1);
    EXPECT_EQ(parsed.micros, static_cast<long long>(i));
    EXPECT_EQ(parsed.interface, "vcan0");
    EXPECT_EQ(parsed.frame, frames[i]);
  }
}

TEST(CandumpLog, TheDestructorFlushes) {
  TempFile file;
  {
    CandumpLog log(file.path(), "can0");
    log.write(dataFrame(0x02E, {0x00, 0x00, 0x00, 0x00}), 2'500'000);
  }
  const std::vector<std::string> lines = readLines(file.path());
  ASSERT_EQ(lines.size(), 1u);
  EXPECT_EQ(lines[0], "(2.500000) can0 02E#00000000");
}

TEST(CandumpLog, EveryFrameIsWrittenInOrderOrCountedAsDropped) {
  // Far more frames than the ring holds, as fast as one thread can give them: the writer thread keeps up with
  // some, and whatever it could not is counted, never lost unseen nor reordered.
  TempFile file;
  constexpr int kFrames = 200'000;
  int64_t dropped = 0;
  {
    CandumpLog log(file.path(), "vcan0");
    for (int i = 0; i < kFrames; ++i) log.write(dataFrame(0x06E, {0, 0, 0, 0}), 1'000'000 + i);
    log.flush();
    dropped = log.dropped();
  }
  const std::vector<std::string> lines = readLines(file.path());
  EXPECT_EQ(static_cast<int64_t>(lines.size()) + dropped, kFrames);
  EXPECT_GE(lines.size(), 32'768u) << "at least a full ring is written";
  EXPECT_EQ(lines.front(), "(1.000000) vcan0 06E#00000000");
  std::string previous;
  for (const std::string& line : lines) {
    ASSERT_LT(previous, line) << "written in the order given";
    previous = line;
  }
}

TEST(CandumpLog, AnUnopenablePathThrowsNamingIt) {
  try {
    CandumpLog log("/nonexistent-dir/arm/can.log", "vcan0");
    FAIL() << "expected std::runtime_error";
  } catch (const std::runtime_error& e) {
    EXPECT_NE(std::string(e.what()).find("/nonexistent-dir/arm/can.log"), std::string::npos) << e.what();
  }
}

// ---- describeErrorFrame / isBusOff -----------------------------------------------------------------------

TEST(CanErrors, BusOff) {
  const CanFrame frame = errorFrame(CAN_ERR_BUSOFF);
  EXPECT_TRUE(isBusOff(frame));
  EXPECT_EQ(describeErrorFrame(frame), "bus-off");
}

TEST(CanErrors, ControllerProblemIsDecodedFromByteOneAndIsNotBusOff) {
  const CanFrame frame = errorFrame(CAN_ERR_CRTL, CAN_ERR_CRTL_RX_OVERFLOW | CAN_ERR_CRTL_TX_PASSIVE);
  EXPECT_FALSE(isBusOff(frame));
  EXPECT_EQ(describeErrorFrame(frame), "controller problem: rx buffer overflow, tx error-passive");
  EXPECT_EQ(describeErrorFrame(errorFrame(CAN_ERR_CRTL, CAN_ERR_CRTL_RX_WARNING)),
            "controller problem: rx error warning");
  EXPECT_EQ(describeErrorFrame(errorFrame(CAN_ERR_CRTL)), "controller problem");
}

TEST(CanErrors, SeveralClassesAreListedTogether) {
  const CanFrame frame = errorFrame(CAN_ERR_BUSOFF | CAN_ERR_CRTL | CAN_ERR_ACK, CAN_ERR_CRTL_TX_PASSIVE);
  EXPECT_TRUE(isBusOff(frame));
  EXPECT_EQ(describeErrorFrame(frame),
            "bus-off, controller problem: tx error-passive, no ACK on transmission (no other node on the bus?)");
}

TEST(CanErrors, OtherClassesAndEdgeCases) {
  EXPECT_EQ(describeErrorFrame(errorFrame(CAN_ERR_TX_TIMEOUT)), "tx timeout");
  EXPECT_EQ(describeErrorFrame(errorFrame(CAN_ERR_RESTARTED)), "controller restarted");
  EXPECT_EQ(describeErrorFrame(errorFrame(0)), "unspecified error frame");
  // A data frame whose id happens to have the bus-off bit (node 2, cmd 0: id 0x040) is not an error.
  const CanFrame data = dataFrame(0x040, {0x01});
  EXPECT_FALSE(isBusOff(data));
  EXPECT_EQ(describeErrorFrame(data), "not an error frame");
}

}  // namespace
}  // namespace arm::can
