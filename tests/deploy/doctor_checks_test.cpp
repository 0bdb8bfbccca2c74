// armctl doctor's judgement over fake machines: each reading that an operator can get wrong gives the
// verdict and the exact fix command.
#include <gtest/gtest.h>

#include <algorithm>

#include "doctor_checks.hpp"

namespace arm::doctor {
namespace {

// `ip -json route get 239.255.76.67` as iproute2 prints it: on a LAN host, whose default route through eth0
// also carries multicast; after LCM's single-host fix (224.0.0.0/4 on lo); and in a namespace with no route.
const char* kThroughEth0 =
    R"([{"type":"multicast","dst":"239.255.76.67","dev":"eth0","prefsrc":"192.0.2.2","flags":["rt_offload_failed"],"uid":0,"cache":["mc"]}])"
    "\n";
const char* kThroughLo =
    R"([{"type":"multicast","dst":"239.255.76.67","dev":"lo","flags":["rt_offload_failed"],"uid":0,"cache":["mc"]}])"
    "\n";
const char* kUnreachable = "RTNETLINK answers: Network is unreachable\n";
constexpr int kIpKernelError = 2;  // ip's exit status when the kernel refuses the request

Readings healthyMachine() {
  Readings r;
  r.lcm = parseLcmUrl("udpm://239.255.76.67:7667?ttl=0", nullptr);
  r.route = parseIpRouteGet(0, kThroughEth0);
  r.loopback = {"lo", true, true, false, "", {}, ""};
  r.lan_interfaces = {"eth0"};
  r.rmem_max = kLcmWantedReceiveBuffer;
  r.rmem_default = kLcmWantedReceiveBuffer;
  r.self_test = {true, "round trip"};
  r.can_bitrate_bps = 1000000;
  r.can.name = "can0";
  r.realtime.rtprio_soft = 90;
  r.realtime.memlock_soft = std::nullopt;
  r.realtime.fifo_ok = true;
  return r;
}

Readings isolatedMachine() {  // a fresh network namespace: lo down, no route at all
  Readings r = healthyMachine();
  r.route = parseIpRouteGet(kIpKernelError, kUnreachable);
  r.loopback = {"lo", true, false, false, "", {}, ""};
  r.lan_interfaces = {};
  r.self_test = {false, "LCM cannot start"};
  return r;
}

bool hasFix(const Check& c, const std::string& command) {
  return std::find(c.fix.begin(), c.fix.end(), command) != c.fix.end();
}

TEST(DoctorUrl, ParsesGroupPortTtlAndReceiveBuffer) {
  const auto a = parseLcmUrl("udpm://239.255.76.68:7890?ttl=1&recv_buf_size=4194304", nullptr);
  EXPECT_TRUE(a.udpm);
  EXPECT_EQ(a.group, "239.255.76.68");
  EXPECT_EQ(a.port, 7890);
  EXPECT_EQ(a.ttl, 1);
  EXPECT_EQ(a.recv_buf_size, 4194304);
}

TEST(DoctorUrl, EmptyMeansLcmDefaultOrTheEnvironment) {
  EXPECT_EQ(parseLcmUrl("", nullptr).url, "udpm://239.255.76.67:7667?ttl=0");
  const auto from_env = parseLcmUrl("", "udpm://239.255.76.67:7700?ttl=1");
  EXPECT_EQ(from_env.port, 7700);
  EXPECT_EQ(from_env.ttl, 1);
  EXPECT_FALSE(parseLcmUrl("memq://", nullptr).udpm);
}

TEST(DoctorRoutes, ReadsTheKernelsAnswerFromIpRouteGet) {
  RouteReading route = parseIpRouteGet(0, kThroughEth0);
  EXPECT_EQ(route.answer, RouteAnswer::Route);
  EXPECT_EQ(route.device, "eth0");
  EXPECT_EQ(parseIpRouteGet(0, kThroughLo).device, "lo");
  route = parseIpRouteGet(kIpKernelError, kUnreachable);
  EXPECT_EQ(route.answer, RouteAnswer::NoRoute);
  EXPECT_EQ(route.message, "Network is unreachable");
}

TEST(DoctorRoutes, AnIpThatFailsOrSaysNothingUsefulIsNotANoRoute) {
  RouteReading route = parseIpRouteGet(255, "Option \"-json\" is unknown, try \"ip -help\".\n");  // iproute2 < 4.13
  EXPECT_EQ(route.answer, RouteAnswer::IpFailed);
  EXPECT_EQ(route.message, "Option \"-json\" is unknown, try \"ip -help\".");
  EXPECT_EQ(parseIpRouteGet(0, "not json").answer, RouteAnswer::IpFailed);
  EXPECT_EQ(parseIpRouteGet(0, "[]").answer, RouteAnswer::IpFailed);
  EXPECT_EQ(parseIpRouteGet(1, "").message, "exit status 1");
  EXPECT_EQ(parseIpRouteGet(-1, "").message, "it did not answer in time");
}

TEST(DoctorRoutes, WithoutIpOrWhenItFailsTheRouteWarnsAndSaysWhy) {
  Readings r = healthyMachine();
  r.route = RouteReading{};  // no ip on this machine
  Check c = checkMulticastRoute(r);
  EXPECT_EQ(c.level, Level::Warn);
  EXPECT_NE(c.detail.find("iproute2's ip is not installed"), std::string::npos) << c.detail;
  EXPECT_TRUE(hasFix(c, "sudo apt-get install iproute2"));

  r.route = parseIpRouteGet(1, "Cannot open netlink socket: Permission denied\n");
  c = checkMulticastRoute(r);
  EXPECT_EQ(c.level, Level::Warn);
  EXPECT_NE(c.detail.find("ip route get failed: Cannot open netlink socket: Permission denied"), std::string::npos)
      << c.detail;
  EXPECT_TRUE(hasFix(c, "ip route get 239.255.76.67"));
}

TEST(DoctorRoutes, NoRouteFailsWithTheLoopbackRouteAndLoUpFirst) {
  const Check c = checkMulticastRoute(isolatedMachine());
  EXPECT_EQ(c.level, Level::Fail);
  EXPECT_NE(c.detail.find("no route to 239.255.76.67 (the kernel: Network is unreachable)"), std::string::npos)
      << c.detail;
  ASSERT_EQ(c.fix.size(), 2u);
  EXPECT_EQ(c.fix[0], "sudo ip link set lo up");  // a route on a down lo is refused
  EXPECT_EQ(c.fix[1], "sudo ip route add 224.0.0.0/4 dev lo");
}

TEST(DoctorRoutes, TtlOneThroughLoopbackFailsBecauseOtherHostsHearNothing) {
  Readings r = healthyMachine();
  r.lcm = parseLcmUrl("udpm://239.255.76.67:7667?ttl=1", nullptr);
  r.route = parseIpRouteGet(0, kThroughLo);
  const Check c = checkMulticastRoute(r);
  EXPECT_EQ(c.level, Level::Fail);
  EXPECT_TRUE(hasFix(c, "sudo ip route replace 224.0.0.0/4 dev eth0")) << c.fix.front();

  r.route = parseIpRouteGet(0, kThroughEth0);
  EXPECT_EQ(checkMulticastRoute(r).level, Level::Ok);
  r.route = parseIpRouteGet(kIpKernelError, kUnreachable);
  EXPECT_TRUE(hasFix(checkMulticastRoute(r), "sudo ip route add 224.0.0.0/4 dev eth0"));
}

TEST(DoctorLoopback, DownLoFailsOnlyWhenLcmRoutesThroughIt) {
  Readings r = healthyMachine();
  r.loopback.up = false;
  EXPECT_EQ(checkLoopback(r).level, Level::Warn);
  r.route = parseIpRouteGet(0, kThroughLo);
  const Check c = checkLoopback(r);
  EXPECT_EQ(c.level, Level::Fail);
  EXPECT_TRUE(hasFix(c, "sudo ip link set lo up"));
  r.loopback = {"lo", true, true, false, "", {}, ""};
  EXPECT_TRUE(hasFix(checkLoopback(r), "sudo ip link set lo multicast on"));
  r.loopback.multicast = true;
  EXPECT_EQ(checkLoopback(r).level, Level::Ok);
}

TEST(DoctorBuffers, BelowLcmsTwoMegabytesWarnsWithSysctl) {
  Readings r = healthyMachine();
  EXPECT_EQ(checkReceiveBuffers(r).level, Level::Ok);
  r.rmem_default = 212992;  // Linux's default
  const Check c = checkReceiveBuffers(r);
  EXPECT_EQ(c.level, Level::Warn);
  EXPECT_TRUE(hasFix(c, "sudo sysctl -w net.core.rmem_default=2097152"));
  EXPECT_FALSE(hasFix(c, "sudo sysctl -w net.core.rmem_max=2097152"));

  r = healthyMachine();
  r.lcm = parseLcmUrl("udpm://239.255.76.67:7667?ttl=0&recv_buf_size=8388608", nullptr);
  EXPECT_TRUE(hasFix(checkReceiveBuffers(r), "sudo sysctl -w net.core.rmem_max=8388608"));
}

TEST(DoctorSelfTest, AFailedRoundTripFails) {
  EXPECT_EQ(checkSelfTest(healthyMachine()).level, Level::Ok);
  EXPECT_EQ(checkSelfTest(isolatedMachine()).level, Level::Fail);
}

// `ip -details -json link show can0` of a CAN adapter, in iproute2's layout.
std::string canJson(const std::string& flags, long bitrate, const std::string& state) {
  return R"([{"ifindex":4,"ifname":"can0","flags":[)" + flags +
         R"(],"mtu":16,"operstate":"UP","link_type":"can","linkinfo":{"info_kind":"can","info_data":{"ctrlmode":[],"state":")" +
         state + R"(","restart_ms":0,"bittiming":{"bitrate":)" + std::to_string(bitrate) +
         R"(,"sample_point":"0.875","tq":125,"prop_seg":6,"phase_seg1":7,"phase_seg2":2,"sjw":1,"brp":1}}}}])";
}

Readings canMachine(const std::string& json) {
  Readings r = healthyMachine();
  r.check_can = true;
  r.can = parseIpLinkJson(json, "can0");
  return r;
}

TEST(DoctorCan, ParsesIpJson) {
  const auto can = parseIpLinkJson(canJson(R"("NOARP","UP","LOWER_UP","ECHO")", 1000000, "ERROR-ACTIVE"), "can0");
  EXPECT_TRUE(can.exists);
  EXPECT_TRUE(can.up);
  EXPECT_EQ(can.kind, "can");
  EXPECT_EQ(can.bitrate, 1000000);
  EXPECT_EQ(can.can_state, "ERROR-ACTIVE");
  EXPECT_FALSE(parseIpLinkJson("not json", "can0").exists);
  EXPECT_FALSE(parseIpLinkJson(canJson("", 1, ""), "can1").exists);
}

TEST(DoctorCan, UpAtTheConfiguredBitrateIsOk) {
  const Check c = checkCanInterface(canMachine(canJson(R"("NOARP","UP","LOWER_UP")", 1000000, "ERROR-ACTIVE")));
  EXPECT_EQ(c.level, Level::Ok) << c.detail;
  EXPECT_NE(c.detail.find("1000000 bit/s"), std::string::npos);
}

TEST(DoctorCan, WrongBitrateFailsWithTheCommandThatSetsIt) {
  const Check c = checkCanInterface(canMachine(canJson(R"("NOARP","UP","LOWER_UP")", 500000, "ERROR-ACTIVE")));
  EXPECT_EQ(c.level, Level::Fail);
  EXPECT_NE(c.detail.find("500000"), std::string::npos);
  ASSERT_EQ(c.fix.size(), 2u);
  EXPECT_EQ(c.fix[0], "sudo ip link set can0 down");
  EXPECT_EQ(c.fix[1], "sudo ip link set can0 up type can bitrate 1000000");
}

TEST(DoctorCan, DownOrBusOffFails) {
  const Check down = checkCanInterface(canMachine(canJson(R"("NOARP","ECHO")", 1000000, "STOPPED")));
  EXPECT_EQ(down.level, Level::Fail);
  EXPECT_TRUE(hasFix(down, "sudo ip link set can0 up type can bitrate 1000000"));
  const Check off = checkCanInterface(canMachine(canJson(R"("NOARP","UP")", 1000000, "BUS-OFF")));
  EXPECT_EQ(off.level, Level::Fail);
  EXPECT_NE(off.detail.find("bus-off"), std::string::npos);
  EXPECT_EQ(checkCanInterface(canMachine(canJson(R"("UP")", 1000000, "ERROR-PASSIVE"))).level, Level::Warn);
}

TEST(DoctorCan, VcanHasNoBitrateAndSaysSo) {
  Readings r = healthyMachine();
  r.check_can = true;
  r.can = parseIpLinkJson(R"([{"ifname":"vcan0","flags":["NOARP","UP","LOWER_UP"],"linkinfo":{"info_kind":"vcan"}}])",
                          "vcan0");
  const Check c = checkCanInterface(r);
  EXPECT_EQ(c.level, Level::Ok);
  EXPECT_NE(c.detail.find("no bitrate"), std::string::npos);
}

TEST(DoctorCan, MissingVcanGivesTheCommandsThatCreateIt) {
  Readings r = healthyMachine();
  r.check_can = true;
  r.can = InterfaceReading{};
  r.can.name = "vcan0";
  const Check c = checkCanInterface(r);
  EXPECT_EQ(c.level, Level::Fail);
  EXPECT_EQ(c.fix, (std::vector<std::string>{"sudo modprobe vcan", "sudo ip link add dev vcan0 type vcan",
                                              "sudo ip link set vcan0 up"}));
  r.check_can = false;
  EXPECT_EQ(checkCanInterface(r).level, Level::Skip);
}

TEST(DoctorCan, AnInterfaceThatIsNotCanFails) {
  Readings r = healthyMachine();
  r.check_can = true;
  r.can = parseIpLinkJson(R"([{"ifname":"can0","flags":["UP"],"linkinfo":{"info_kind":"veth"}}])", "can0");
  EXPECT_EQ(checkCanInterface(r).level, Level::Fail);
}

TEST(DoctorRealtime, NoLimitsWarnWithLimitsConfLines) {
  RealtimeReading rt;
  rt.rtprio_soft = 0;
  rt.memlock_soft = 8u << 20;
  rt.fifo_ok = false;
  rt.fifo_error = "Operation not permitted";
  const auto checks = checkRealtime(rt);
  ASSERT_EQ(checks.size(), 3u);
  for (const auto& c : checks) EXPECT_EQ(c.level, Level::Warn) << c.name;
  EXPECT_NE(checks[0].fix[0].find("@lcm-arm - rtprio 90"), std::string::npos);
  EXPECT_NE(checks[1].fix[0].find("@lcm-arm - memlock unlimited"), std::string::npos);
  EXPECT_NE(checks[1].detail.find("8192 KiB"), std::string::npos);
  EXPECT_NE(checks[2].detail.find("Operation not permitted"), std::string::npos);
  rt.cap_sys_nice = rt.cap_ipc_lock = rt.fifo_ok = true;
  for (const auto& c : checkRealtime(rt)) EXPECT_EQ(c.level, Level::Ok) << c.name;
}

TEST(DoctorRealtime, ReadsCapabilitiesFromProcStatus) {
  const uint64_t caps = parseCapEff("Name:\tarmctl\nCapPrm:\t0000000000000000\nCapEff:\t0000000000804000\n");
  EXPECT_TRUE((caps >> 14) & 1U);  // CAP_IPC_LOCK
  EXPECT_TRUE((caps >> 23) & 1U);  // CAP_SYS_NICE
  EXPECT_EQ(parseCapEff("Name:\tx\n"), 0u);
}

TEST(DoctorAuthentication, WarnsWhenOtherHostsCanReachAnArmWithoutAKey) {
  Readings lan = healthyMachine();
  lan.lcm = parseLcmUrl("udpm://239.255.76.67:7667?ttl=1", nullptr);
  const Check c = checkAuthentication(lan);
  EXPECT_EQ(c.level, Level::Warn);
  EXPECT_NE(c.detail.find("ttl=1: any host that reaches the LCM URL can move the arm"), std::string::npos) << c.detail;
  ASSERT_EQ(c.fix.size(), 2u);
  EXPECT_EQ(c.fix[0].rfind("armctl keygen /etc/lcm-arm/arm.key", 0), 0u);
  EXPECT_FALSE(anyFailure({c}));
  const Check local = checkAuthentication(healthyMachine());  // ttl=0: this host only
  EXPECT_EQ(local.level, Level::Ok);
  EXPECT_NE(local.detail.find("unauthenticated"), std::string::npos);
}

TEST(DoctorAuthentication, AKeyIsNamedByItsIdAndAnUnusableOneFails) {
  Readings keyed = healthyMachine();
  keyed.lcm = parseLcmUrl("udpm://239.255.76.67:7667?ttl=1", nullptr);
  keyed.key_file = "/etc/lcm-arm/arm.key";
  keyed.key_id = "0a1b2c3d";
  EXPECT_EQ(checkAuthentication(keyed).level, Level::Ok);
  EXPECT_EQ(checkAuthentication(keyed).detail, "signed messages with key 0a1b2c3d from /etc/lcm-arm/arm.key");
  keyed.key_problem = "security key file '/etc/lcm-arm/arm.key': mode 0644 lets others read or write it";
  const Check broken = checkAuthentication(keyed);
  EXPECT_EQ(broken.level, Level::Fail);
  EXPECT_NE(broken.detail.find("mode 0644"), std::string::npos);
  EXPECT_EQ(broken.fix.back(), "chmod 600 /etc/lcm-arm/arm.key");
}

TEST(DoctorVerdict, OnlyFailuresFail) {
  EXPECT_FALSE(anyFailure(evaluate(healthyMachine())));
  Readings warned = healthyMachine();
  warned.rmem_default = 212992;
  warned.realtime.fifo_ok = false;
  EXPECT_FALSE(anyFailure(evaluate(warned)));
  EXPECT_TRUE(anyFailure(evaluate(isolatedMachine())));
}

}  // namespace
}  // namespace arm::doctor
