#include "doctor_readings.hpp"

#include <fcntl.h>
#include <net/if.h>
#include <pthread.h>
#include <sched.h>
#include <sys/ioctl.h>
#include <sys/resource.h>
#include <sys/socket.h>
#include <unistd.h>

#include <cerrno>
#include <chrono>
#include <cstdio>
#include <cstdlib>
#include <cstring>
#include <fmt/format.h>
#include <fstream>
#include <sstream>
#include <system_error>
#include <thread>

#include "arm_lcm/lcm_bus.hpp"
#include "proc_files.hpp"
#include "arm_subprocess/run_command.hpp"

namespace arm::doctor {
namespace {

// Interface flags by ioctl, which needs no iproute2.
std::optional<unsigned> interfaceFlags(const std::string& name) {
  if (name.empty() || name.size() >= IFNAMSIZ) return std::nullopt;
  const int fd = ::socket(AF_INET, SOCK_DGRAM | SOCK_CLOEXEC, 0);
  if (fd < 0) return std::nullopt;
  ifreq request{};
  std::memcpy(request.ifr_name, name.c_str(), name.size());
  const int rc = ::ioctl(fd, SIOCGIFFLAGS, &request);
  ::close(fd);
  if (rc != 0) return std::nullopt;
  return static_cast<unsigned short>(request.ifr_flags);
}

InterfaceReading interfaceByIoctl(const std::string& name) {
  InterfaceReading r;
  r.name = name;
  const auto flags = interfaceFlags(name);
  r.exists = flags.has_value();
  if (flags) {
    r.up = (*flags & IFF_UP) != 0;
    r.multicast = (*flags & IFF_MULTICAST) != 0;
  }
  return r;
}

std::vector<std::string> lanInterfaces() {
  std::vector<std::string> names;
  struct if_nameindex* list = ::if_nameindex();
  if (list == nullptr) return names;
  for (auto* i = list; i->if_index != 0; ++i) {
    const auto flags = interfaceFlags(i->if_name);
    if (flags && (*flags & IFF_UP) && !(*flags & IFF_LOOPBACK)) names.emplace_back(i->if_name);
  }
  ::if_freenameindex(list);
  return names;
}

std::optional<std::string> findInPath(const std::string& program) {
  const char* path = std::getenv("PATH");
  std::stringstream dirs(path != nullptr ? path : "/usr/sbin:/usr/bin:/sbin:/bin");
  std::string dir;
  while (std::getline(dirs, dir, ':')) {
    const std::string candidate = dir + "/" + program;
    if (::access(candidate.c_str(), X_OK) == 0) return candidate;
  }
  for (const char* d : {"/usr/sbin/", "/sbin/"}) {  // ip often lives outside a user's PATH
    const std::string candidate = d + program;
    if (::access(candidate.c_str(), X_OK) == 0) return candidate;
  }
  return std::nullopt;
}

constexpr auto kIpTimeout = std::chrono::seconds(5);  // ip answers from netlink at once

RouteReading askKernelForRoute(const std::optional<std::string>& ip, const std::string& group) {
  if (!ip) return {};
  try {
    const RunResult r = runCommand({*ip, "-json", "route", "get", group}, kIpTimeout);
    return parseIpRouteGet(r.exit_status, r.output);
  } catch (const std::system_error& e) {
    return {RouteAnswer::IpFailed, "", e.what()};
  }
}

InterfaceReading detailedInterface(const std::string& ip, const std::string& name) {
  try {
    const RunResult r = runCommand({ip, "-details", "-json", "link", "show", "dev", name}, kIpTimeout);
    if (r.exit_status == 0) return parseIpLinkJson(r.output, name);
  } catch (const std::system_error&) {
    // the ioctl reading stands; its kind stays unknown
  }
  return {};
}

RealtimeReading readRealtime() {
  RealtimeReading rt;
  rlimit limit{};
  if (::getrlimit(RLIMIT_RTPRIO, &limit) == 0 && limit.rlim_cur != RLIM_INFINITY) rt.rtprio_soft = limit.rlim_cur;
  if (::getrlimit(RLIMIT_MEMLOCK, &limit) == 0 && limit.rlim_cur != RLIM_INFINITY) rt.memlock_soft = limit.rlim_cur;
  constexpr int kCapIpcLock = 14;
  constexpr int kCapSysNice = 23;
  const uint64_t caps = parseCapEff(readFile("/proc/self/status").value_or(""));
  rt.cap_ipc_lock = (caps >> kCapIpcLock) & 1U;
  rt.cap_sys_nice = (caps >> kCapSysNice) & 1U;
  // Try on a throwaway thread so that armctl itself stays SCHED_OTHER.
  int error = 0;
  std::thread probe([&] {
    sched_param param{};
    param.sched_priority = 1;
    error = ::pthread_setschedparam(::pthread_self(), SCHED_FIFO, &param);
  });
  probe.join();
  rt.fifo_ok = error == 0;
  if (!rt.fifo_ok) rt.fifo_error = std::strerror(error);
  return rt;
}

// LCM prints its own advice (with ifconfig and route) to stderr when it cannot start; doctor gives
// the current commands instead, so LCM's stderr is silenced while the bus opens.
std::unique_ptr<LcmBus> openQuietly(const std::string& url, std::string& error) {
  std::fflush(stderr);
  const int saved = ::dup(STDERR_FILENO);
  const int null = ::open("/dev/null", O_WRONLY | O_CLOEXEC);
  if (saved >= 0 && null >= 0) ::dup2(null, STDERR_FILENO);
  std::unique_ptr<LcmBus> bus;
  try {
    bus = std::make_unique<LcmBus>(url);
  } catch (const std::exception& e) {
    error = e.what();
  }
  std::fflush(stderr);
  if (saved >= 0) {
    ::dup2(saved, STDERR_FILENO);
    ::close(saved);
  }
  if (null >= 0) ::close(null);
  return bus;
}

SelfTest lcmSelfTest(const std::string& url, int timeout_ms) {
  SelfTest result;
  std::string error;
  auto bus = openQuietly(url, error);
  if (!bus) {
    result.detail = fmt::format("LCM cannot start on {}: {}", url, error);
    return result;
  }
  const std::string channel = fmt::format("ARMCTL_DOCTOR_{}", ::getpid());
  const auto token = fmt::format("{}", std::chrono::steady_clock::now().time_since_epoch().count());
  bool heard = false;
  bus->subscribe(channel, [&](const uint8_t* data, size_t size, int64_t) {
    heard = heard || std::string(reinterpret_cast<const char*>(data), size) == token;
  });
  const auto start = std::chrono::steady_clock::now();
  const auto deadline = start + std::chrono::milliseconds(timeout_ms);
  auto next_publish = start;
  while (!heard && std::chrono::steady_clock::now() < deadline) {
    if (std::chrono::steady_clock::now() >= next_publish) {
      if (!bus->publish(channel, token.data(), token.size())) {
        result.detail = fmt::format("LCM refused to publish on {}", url);
        return result;
      }
      next_publish += std::chrono::milliseconds(200);  // a lost datagram gets another chance
    }
    bus->handleWithin(20);
  }
  const double ms = std::chrono::duration<double, std::milli>(std::chrono::steady_clock::now() - start).count();
  result.ok = heard;
  result.detail = heard ? fmt::format("published and received a message on {} in {:.2f} ms", url, ms)
                        : fmt::format("published on {} but heard nothing back within {} ms", url, timeout_ms);
  return result;
}

}  // namespace

Readings readMachine(const ReadOptions& options) {
  Readings r;
  r.lcm = parseLcmUrl(options.lcm_url, std::getenv("LCM_DEFAULT_URL"));
  const auto ip = findInPath("ip");
  r.ip_available = ip.has_value();
  if (r.lcm.udpm) r.route = askKernelForRoute(ip, r.lcm.group);
  r.loopback = interfaceByIoctl("lo");
  r.lan_interfaces = lanInterfaces();
  r.rmem_max = readLong("/proc/sys/net/core/rmem_max");
  r.rmem_default = readLong("/proc/sys/net/core/rmem_default");
  r.self_test = lcmSelfTest(r.lcm.url, options.self_test_timeout_ms);
  r.check_can = options.check_can;
  r.can_bitrate_bps = options.can_bitrate_bps;
  r.can.name = options.can_interface;
  if (options.check_can) {
    r.can = interfaceByIoctl(options.can_interface);
    if (r.can.exists && ip) {
      InterfaceReading detailed = detailedInterface(*ip, options.can_interface);
      if (detailed.exists) r.can = detailed;
    }
  }
  r.realtime = readRealtime();
  return r;
}

}  // namespace arm::doctor
