// A libFuzzer target for signed messages (arm_signing/message_auth.hpp), on a fixed key: any bytes checked by a
// receiver give a verdict and are counted once; any bytes long enough, once sealed, are accepted once, refused
// as a replay the second time, and refused as forged with one byte changed or on another channel.
#include <sys/stat.h>
#include <unistd.h>

#include <cstdint>
#include <cstdlib>
#include <fstream>
#include <memory>
#include <string>
#include <vector>

#include <spdlog/spdlog.h>

#include "arm_signing/message_auth.hpp"
#include "fuzz_check.hpp"

namespace {

arm::ManualClock g_clock;
std::unique_ptr<arm::MessageAuth> g_sender;
std::unique_ptr<arm::MessageAuth> g_receiver;

int64_t rejections(const arm::AuthCounters& c) { return c.unsigned_messages + c.bad_mac + c.replay + c.outside_window; }

}  // namespace

extern "C" int LLVMFuzzerInitialize(int*, char***) {
  char folder[] = "/tmp/arm-auth-fuzz.XXXXXX";
  if (mkdtemp(folder) == nullptr) std::abort();
  const std::string key = std::string(folder) + "/k";
  std::ofstream(key, std::ios::binary) << std::string(32, '\x42');
  chmod(key.c_str(), 0600);
  arm::SecurityConfig config;
  config.key_file = key;
  const auto channels = arm::signedChannels(arm::Channels::withPrefix(""));
  g_sender = std::make_unique<arm::MessageAuth>(config, channels, g_clock, arm::KeyRing::Watch::ByHand);
  g_receiver = std::make_unique<arm::MessageAuth>(config, channels, g_clock, arm::KeyRing::Watch::ByHand);
  unlink(key.c_str());  // read once, and never watched
  rmdir(folder);
  spdlog::set_level(spdlog::level::off);
  return 0;
}

extern "C" int LLVMFuzzerTestOneInput(const uint8_t* data, size_t size) {
  g_clock.advance(1'000'000);  // a millisecond per input: the counters stay within the clock window
  const arm::AuthCounters before = g_receiver->counters();
  const arm::AuthVerdict verdict = g_receiver->check("ARM_COMMAND", data, size);
  const arm::AuthCounters& after = g_receiver->counters();
  ARM_FUZZ_REQUIRE(after.accepted + rejections(after) == before.accepted + rejections(before) + 1);
  ARM_FUZZ_REQUIRE((verdict == arm::AuthVerdict::Accepted) == (after.accepted == before.accepted + 1));

  std::vector<uint8_t> bytes(data, data + size);
  if (!g_sender->seal("ARM_COMMAND", bytes.data(), bytes.size())) {
    ARM_FUZZ_REQUIRE(size < 8 + arm::kAuthBytes);
    return 0;
  }
  std::vector<uint8_t> elsewhere = bytes;
  ARM_FUZZ_REQUIRE(g_receiver->check("LEFT_ARM_COMMAND", elsewhere.data(), elsewhere.size()) ==
                   arm::AuthVerdict::BadMac);
  std::vector<uint8_t> altered = bytes;
  altered[data[0] % altered.size()] ^= 0x01;
  ARM_FUZZ_REQUIRE(g_receiver->check("ARM_COMMAND", altered.data(), altered.size()) == arm::AuthVerdict::BadMac);
  ARM_FUZZ_REQUIRE(g_receiver->check("ARM_COMMAND", bytes.data(), bytes.size()) == arm::AuthVerdict::Accepted);
  ARM_FUZZ_REQUIRE(g_receiver->check("ARM_COMMAND", bytes.data(), bytes.size()) == arm::AuthVerdict::Replay);
  return 0;
}
