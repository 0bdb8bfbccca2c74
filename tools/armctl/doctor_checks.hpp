#pragma once
// armctl doctor's judgement: what a machine needs before a run, decided from readings of it. The
// readings are plain data (doctor_readings.cpp takes them from the live machine), so that tests can
// feed in any machine: no route, no ip, lo down, a CAN bus at the wrong bitrate, no real-time limits.
#include <cstdint>
#include <optional>
#include <string>
#include <vector>

namespace arm::doctor {

enum class Level { Ok, Warn, Fail, Skip };
const char* levelName(Level level);  // "ok", "warn", "fail", "skip"

struct Check {
  std::string name;
  Level level = Level::Ok;
  std::string detail;              // what was found, in words
  std::vector<std::string> fix;    // the commands (or config lines) that fix it, in order
};

// LCM's guide ("Kernel UDP receive buffer sizing", docs/content/multicast-setup.md in lcm-proj/lcm)
// asks for net.core.rmem_max and net.core.rmem_default of 2 MB, 2097152 bytes.
inline constexpr long kLcmWantedReceiveBuffer = 2097152;
inline constexpr const char* kLcmDefaultUrl = "udpm://239.255.76.67:7667?ttl=0";

struct LcmAddress {
  std::string url;                 // as LCM will open it
  bool udpm = false;               // only udpm:// uses multicast routes and kernel buffers
  std::string group;               // dotted quad
  int port = 0;
  int ttl = 0;
  std::optional<long> recv_buf_size;
};
// `url` "" means LCM's default: $LCM_DEFAULT_URL, else udpm://239.255.76.67:7667?ttl=0 (pass the
// variable's value as `default_url_env`).
LcmAddress parseLcmUrl(const std::string& url, const char* default_url_env);

// The kernel's answer to `ip -json route get GROUP`: the route LCM's datagrams to the group take.
enum class RouteAnswer { Route, NoRoute, IpMissing, IpFailed };
struct RouteReading {
  RouteAnswer answer = RouteAnswer::IpMissing;
  std::string device;   // Route: the interface the datagrams leave by
  std::string message;  // NoRoute: the kernel's reason ("Network is unreachable"); IpFailed: what ip printed
};
// From ip's exit status (-1: it did not end in time) and its stdout and stderr together.
RouteReading parseIpRouteGet(int exit_status, const std::string& output);

struct InterfaceReading {
  std::string name;
  bool exists = false;
  bool up = false;
  bool multicast = false;
  std::string kind;                // "can", "vcan", ... ("" when unknown)
  std::optional<long> bitrate;     // CAN bittiming, when the driver reports it
  std::string can_state;           // "ERROR-ACTIVE", "BUS-OFF", ... when reported
};
// One interface from `ip -details -json link show IFACE`.
InterfaceReading parseIpLinkJson(const std::string& json, const std::string& name);

struct RealtimeReading {
  std::optional<uint64_t> rtprio_soft;   // RLIMIT_RTPRIO; nullopt = unlimited
  std::optional<uint64_t> memlock_soft;  // RLIMIT_MEMLOCK in bytes; nullopt = unlimited
  bool cap_sys_nice = false;
  bool cap_ipc_lock = false;
  bool fifo_ok = false;                  // SCHED_FIFO could be set on a thread
  std::string fifo_error;
};
// The effective capability mask (CapEff) from /proc/self/status text; 0 when absent.
uint64_t parseCapEff(const std::string& proc_status);

struct SelfTest {
  bool ok = false;
  std::string detail;  // the round trip, or why it failed
};

struct Readings {
  LcmAddress lcm;
  RouteReading route;                         // to lcm.group (udpm:// only)
  InterfaceReading loopback;
  std::vector<std::string> lan_interfaces;    // up, not loopback: candidates for a ttl=1 route
  std::optional<long> rmem_max;
  std::optional<long> rmem_default;
  SelfTest self_test;
  bool check_can = false;                     // --can
  bool ip_available = true;                   // iproute2's ip, for the route and the CAN kind and bitrate
  InterfaceReading can;
  long can_bitrate_bps = 0;                   // can.bitrate_bps from the config
  RealtimeReading realtime;
  std::string key_file;     // security.key_file; "" without a key
  std::string key_id;       // the key's id, when it could be read
  std::string key_problem;  // why it could not be, "" if it could
};

Check checkMulticastRoute(const Readings& r);
Check checkLoopback(const Readings& r);
Check checkReceiveBuffers(const Readings& r);
Check checkSelfTest(const Readings& r);
Check checkCanInterface(const Readings& r);
std::vector<Check> checkRealtime(const RealtimeReading& rt);
// Who may move the arm: a warning when the URL reaches other hosts (ttl above 0) and no key is set.
Check checkAuthentication(const Readings& r);

std::vector<Check> evaluate(const Readings& r);
bool anyFailure(const std::vector<Check>& checks);

}  // namespace arm::doctor
