#include "doctor_checks.hpp"

#include <fmt/format.h>

#include <algorithm>

namespace arm::doctor {

const char* levelName(Level level) {
  switch (level) {
    case Level::Ok: return "ok";
    case Level::Warn: return "warn";
    case Level::Fail: return "fail";
    case Level::Skip: return "skip";
  }
  return "?";
}

namespace {

bool isLoopback(const std::string& device) { return device == "lo"; }

std::string lanCandidate(const Readings& r) {
  return r.lan_interfaces.empty() ? "IFACE" : r.lan_interfaces.front();
}

}  // namespace

Check checkMulticastRoute(const Readings& r) {
  Check c{"multicast route", Level::Ok, "", {}};
  if (!r.lcm.udpm) {
    c.level = Level::Skip;
    c.detail = fmt::format("{} is not udpm://: no multicast", r.lcm.url);
    return c;
  }
  const RouteReading& route = r.route;
  if (route.answer == RouteAnswer::IpMissing) {
    c.level = Level::Warn;
    c.detail = fmt::format("cannot ask the kernel for the route to {}: iproute2's ip is not installed", r.lcm.group);
    c.fix = {"sudo apt-get install iproute2"};
    return c;
  }
  if (route.answer == RouteAnswer::IpFailed) {
    c.level = Level::Warn;
    c.detail = fmt::format("cannot ask the kernel for the route to {}: ip route get failed: {}", r.lcm.group,
                           route.message);
    c.fix = {fmt::format("ip route get {}", r.lcm.group)};
    return c;
  }
  if (route.answer == RouteAnswer::NoRoute) {
    c.level = Level::Fail;
    if (r.lcm.ttl == 0) {
      c.detail = fmt::format("no route to {} (the kernel: {}): LCM cannot open {}", r.lcm.group, route.message,
                             r.lcm.url);
      if (!r.loopback.up) c.fix.push_back("sudo ip link set lo up");
      c.fix.push_back("sudo ip route add 224.0.0.0/4 dev lo");
    } else {
      c.detail = fmt::format("no route to {} (the kernel: {}): with ttl={} it must go out of the interface that "
                             "links the hosts",
                             r.lcm.group, route.message, r.lcm.ttl);
      c.fix.push_back(fmt::format("sudo ip route add 224.0.0.0/4 dev {}", lanCandidate(r)));
    }
    return c;
  }
  const std::string how = fmt::format("{} routes through {}", r.lcm.group, route.device);
  if (r.lcm.ttl == 0) {
    c.detail = how + "; ttl=0 keeps LCM on this host";
  } else if (isLoopback(route.device)) {
    c.level = Level::Fail;
    c.detail = how + fmt::format(", but ttl={} is meant for other hosts: they will not hear this one", r.lcm.ttl);
    c.fix.push_back(fmt::format("sudo ip route replace 224.0.0.0/4 dev {}", lanCandidate(r)));
  } else {
    c.detail = how + fmt::format("; ttl={} reaches the hosts on {}'s network", r.lcm.ttl, route.device);
  }
  return c;
}

Check checkLoopback(const Readings& r) {
  Check c{"loopback", Level::Ok, "", {}};
  const bool used = r.lcm.udpm && r.route.answer == RouteAnswer::Route && isLoopback(r.route.device);
  if (!r.loopback.up) {
    c.level = used ? Level::Fail : Level::Warn;
    c.detail = "lo is down";
    c.fix = {"sudo ip link set lo up"};
    return c;
  }
  if (!used) {
    c.detail = "lo is up; LCM multicast does not use it";
    return c;
  }
  if (!r.loopback.multicast) {
    // Recent kernels deliver multicast on lo without the flag; LCM's guide still asks for it.
    c.level = Level::Warn;
    c.detail = "LCM multicast goes through lo, which lacks the MULTICAST flag (LCM's guide asks for it; the "
               "self test shows whether this kernel needs it)";
    c.fix = {"sudo ip link set lo multicast on"};
    return c;
  }
  c.detail = "LCM multicast goes through lo: up, MULTICAST";
  return c;
}

Check checkReceiveBuffers(const Readings& r) {
  Check c{"receive buffers", Level::Ok, "", {}};
  if (!r.lcm.udpm) {
    c.level = Level::Skip;
    c.detail = "not udpm://";
    return c;
  }
  if (!r.rmem_max || !r.rmem_default) {
    c.level = Level::Warn;
    c.detail = "cannot read net.core.rmem_max / net.core.rmem_default";
    c.fix = {"sysctl net.core.rmem_max net.core.rmem_default"};
    return c;
  }
  std::vector<std::string> low;
  for (const auto& [key, value] : {std::pair{"net.core.rmem_max", *r.rmem_max},
                                   std::pair{"net.core.rmem_default", *r.rmem_default}}) {
    if (value < kLcmWantedReceiveBuffer) {
      low.push_back(fmt::format("{} is {}", key, value));
      c.fix.push_back(fmt::format("sudo sysctl -w {}={}", key, kLcmWantedReceiveBuffer));
    }
  }
  if (r.lcm.recv_buf_size && *r.lcm.recv_buf_size > *r.rmem_max) {
    low.push_back(fmt::format("recv_buf_size={} in the URL is above net.core.rmem_max {}, which caps it",
                              *r.lcm.recv_buf_size, *r.rmem_max));
    if (*r.lcm.recv_buf_size > kLcmWantedReceiveBuffer) {
      c.fix.push_back(fmt::format("sudo sysctl -w net.core.rmem_max={}", *r.lcm.recv_buf_size));
    }
  }
  if (low.empty()) {
    c.detail = fmt::format("rmem_max {}, rmem_default {} bytes (LCM asks for {})", *r.rmem_max, *r.rmem_default,
                           kLcmWantedReceiveBuffer);
    return c;
  }
  c.level = Level::Warn;
  c.detail = fmt::format("{} bytes; LCM's guide asks for {} so that bursts are not dropped", fmt::join(low, ", "),
                         kLcmWantedReceiveBuffer);
  c.fix.push_back(fmt::format("printf 'net.core.rmem_max={0}\\nnet.core.rmem_default={0}\\n' | "
                              "sudo tee /etc/sysctl.d/60-lcm.conf",
                              kLcmWantedReceiveBuffer));
  return c;
}

Check checkSelfTest(const Readings& r) {
  Check c{"lcm self test", r.self_test.ok ? Level::Ok : Level::Fail, r.self_test.detail, {}};
  if (!r.self_test.ok && r.lcm.udpm) {
    c.fix.push_back("# fix the failures above first");
    c.fix.push_back(fmt::format("# then a firewall may drop UDP to {}:{} (sudo iptables -S INPUT lists its rules)",
                                r.lcm.group, r.lcm.port));
  }
  return c;
}

Check checkCanInterface(const Readings& r) {
  const std::string& name = r.can.name;
  Check c{"can interface", Level::Ok, "", {}};
  if (!r.check_can) {
    c.level = Level::Skip;
    c.detail = fmt::format("not asked: give --can on the machine that runs arm-bridge or arm-plant --can "
                           "(it checks can.interface, now '{}')",
                           name);
    return c;
  }
  const bool virtual_bus = r.can.kind == "vcan" || (r.can.kind.empty() && name.rfind("vcan", 0) == 0);
  const std::string up_fix = virtual_bus
                                 ? fmt::format("sudo ip link set {} up", name)
                                 : fmt::format("sudo ip link set {} up type can bitrate {}", name, r.can_bitrate_bps);
  if (!r.can.exists) {
    c.level = Level::Fail;
    c.detail = fmt::format("no interface '{}' (can.interface)", name);
    if (virtual_bus) {
      c.fix = {"sudo modprobe vcan", fmt::format("sudo ip link add dev {} type vcan", name), up_fix};
    } else {
      c.fix = {"ip -details link show type can   # the CAN interfaces this machine has; set can.interface to one"};
    }
    return c;
  }
  if (!r.ip_available) {
    c.level = r.can.up ? Level::Warn : Level::Fail;
    c.detail = fmt::format("{} is {}; without iproute2's ip its kind and bitrate are unknown", name,
                           r.can.up ? "up" : "down");
    c.fix = {"sudo apt-get install iproute2"};
    if (!r.can.up) c.fix.push_back(up_fix);
    return c;
  }
  if (r.can.kind != "can" && r.can.kind != "vcan") {
    c.level = Level::Fail;
    c.detail = fmt::format("{} is not a CAN interface (kind '{}')", name, r.can.kind);
    c.fix = {"ip -details link show type can   # the CAN interfaces this machine has; set can.interface to one"};
    return c;
  }
  if (!r.can.up) {
    c.level = Level::Fail;
    c.detail = fmt::format("{} is down", name);
    c.fix = {up_fix};
    return c;
  }
  if (r.can.kind == "vcan") {
    c.detail = fmt::format("{} is up (virtual CAN: it has no bitrate)", name);
    return c;
  }
  const std::string reset = fmt::format("sudo ip link set {} down", name);
  if (r.can.can_state == "BUS-OFF") {
    c.level = Level::Fail;
    c.detail = fmt::format("{} is bus-off: a node or the wiring (termination, bitrate) is faulty", name);
    c.fix = {reset, up_fix + " restart-ms 100"};
    return c;
  }
  if (!r.can.bitrate) {
    c.level = Level::Warn;
    c.detail = fmt::format("{} is up; its driver reports no bitrate (can.bitrate_bps is {})", name, r.can_bitrate_bps);
    return c;
  }
  if (*r.can.bitrate != r.can_bitrate_bps) {
    c.level = Level::Fail;
    c.detail = fmt::format("{} runs at {} bit/s; can.bitrate_bps and the drives want {}", name, *r.can.bitrate,
                           r.can_bitrate_bps);
    c.fix = {reset, up_fix};
    return c;
  }
  c.detail = fmt::format("{} is up at {} bit/s{}", name, *r.can.bitrate,
                         r.can.can_state.empty() ? "" : ", " + r.can.can_state);
  if (r.can.can_state == "ERROR-PASSIVE" || r.can.can_state == "ERROR-WARNING") {
    c.level = Level::Warn;
    c.detail += ": frames are failing (check termination and the other nodes)";
  }
  return c;
}

std::vector<Check> checkRealtime(const RealtimeReading& rt) {
  // Real time is opt-in (the processes' --realtime), so nothing here is a failure.
  constexpr const char* kUnitHint = "# or run under the deploy/systemd units: they set LimitRTPRIO and LimitMEMLOCK";
  std::vector<Check> checks;
  Check prio{"rtprio limit", Level::Ok, "", {}};
  if (rt.cap_sys_nice) {
    prio.detail = "CAP_SYS_NICE: any SCHED_FIFO priority";
  } else if (!rt.rtprio_soft || *rt.rtprio_soft > 0) {
    prio.detail = rt.rtprio_soft ? fmt::format("RLIMIT_RTPRIO {}: SCHED_FIFO up to that priority", *rt.rtprio_soft)
                                 : std::string("RLIMIT_RTPRIO unlimited");
  } else {
    prio.level = Level::Warn;
    prio.detail = "RLIMIT_RTPRIO is 0: this user cannot use SCHED_FIFO";
    prio.fix = {"echo '@lcm-arm - rtprio 90' | sudo tee /etc/security/limits.d/90-lcm-arm.conf   # log in again",
                kUnitHint};
  }
  checks.push_back(prio);

  Check memlock{"memlock limit", Level::Ok, "", {}};
  if (rt.cap_ipc_lock) {
    memlock.detail = "CAP_IPC_LOCK: mlockall is not limited";
  } else if (!rt.memlock_soft) {
    memlock.detail = "RLIMIT_MEMLOCK unlimited";
  } else {
    memlock.level = Level::Warn;
    memlock.detail = fmt::format("RLIMIT_MEMLOCK {} KiB: too little for mlockall of a process", *rt.memlock_soft / 1024);
    memlock.fix = {"echo '@lcm-arm - memlock unlimited' | sudo tee -a /etc/security/limits.d/90-lcm-arm.conf", kUnitHint};
  }
  checks.push_back(memlock);

  Check fifo{"SCHED_FIFO", rt.fifo_ok ? Level::Ok : Level::Warn, "", {}};
  if (rt.fifo_ok) {
    fifo.detail = "a thread of this process could switch to SCHED_FIFO";
  } else {
    fifo.detail = "SCHED_FIFO refused: " + rt.fifo_error;
    fifo.fix = {"sysctl kernel.sched_rt_runtime_us   # must be -1 or > 0; a container may need --cap-add SYS_NICE",
                "# and see 'rtprio limit'"};
  }
  checks.push_back(fifo);
  return checks;
}

Check checkAuthentication(const Readings& r) {
  Check c{"authentication", Level::Ok, "", {}};
  if (!r.key_file.empty()) {
    if (!r.key_problem.empty()) {
      c.level = Level::Fail;
      c.detail = r.key_problem + ": the processes will not start";
      c.fix = {"armctl keygen " + r.key_file + "   (a new key: then copy it to every host of the arm)",
               "chmod 600 " + r.key_file};
    } else {
      c.detail = fmt::format("signed messages with key {} from {}", r.key_id, r.key_file);
    }
    return c;
  }
  if (r.lcm.ttl == 0) {
    c.detail = "unauthenticated (no security.key_file); ttl=0 keeps LCM on this host, so only its users can move the arm";
    return c;
  }
  c.level = Level::Warn;
  c.detail = fmt::format("unauthenticated (no security.key_file) and ttl={}: any host that reaches the LCM URL can "
                         "move the arm, or forge its state", r.lcm.ttl);
  c.fix = {"armctl keygen /etc/lcm-arm/arm.key   (then copy it, mode 0600, to every host of the arm: scp -p)",
           "[security] key_file = \"/etc/lcm-arm/arm.key\"   (in the config of every host)"};
  return c;
}

std::vector<Check> evaluate(const Readings& r) {
  std::vector<Check> checks{checkMulticastRoute(r), checkLoopback(r), checkReceiveBuffers(r), checkSelfTest(r),
                            checkCanInterface(r), checkAuthentication(r)};
  for (auto& c : checkRealtime(r.realtime)) checks.push_back(std::move(c));
  return checks;
}

bool anyFailure(const std::vector<Check>& checks) {
  return std::any_of(checks.begin(), checks.end(), [](const Check& c) { return c.level == Level::Fail; });
}

}  // namespace arm::doctor
