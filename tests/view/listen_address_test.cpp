// --listen parsing and the rule for which pages may talk to the view.
#include <gtest/gtest.h>

#include <unistd.h>

#include <stdexcept>

#include "listen_address.hpp"

namespace arm::view {
namespace {

TEST(ListenAddress, ParsesIpv4Ipv6AndLocalhost) {
  const ListenAddress v4 = parseListenAddress("127.0.0.1:8080");
  EXPECT_EQ(v4.host, "127.0.0.1");
  EXPECT_EQ(v4.port, 8080);
  EXPECT_TRUE(v4.loopback());
  EXPECT_EQ(v4.url(8080), "http://127.0.0.1:8080/");

  const ListenAddress v6 = parseListenAddress("[::1]:9000");
  EXPECT_EQ(v6.host, "::1");
  EXPECT_TRUE(v6.loopback());
  EXPECT_EQ(v6.url(9000), "http://[::1]:9000/");

  EXPECT_EQ(parseListenAddress("localhost:0").host, "127.0.0.1");
  const ListenAddress any = parseListenAddress("0.0.0.0:8080");
  EXPECT_FALSE(any.loopback());
  EXPECT_EQ(any.url(8080), "http://127.0.0.1:8080/");  // the URL a browser on this machine opens
}

TEST(ListenAddress, RefusesMalformedAddressesNamingTheProblem) {
  for (const char* bad : {"8080", "127.0.0.1", "127.0.0.1:", ":8080", "127.0.0.1:http", "127.0.0.1:70000",
                          "::1:8080", "127.0.0.1:80x"}) {
    EXPECT_THROW(parseListenAddress(bad), std::invalid_argument) << bad;
  }
  try {
    parseListenAddress("::1:8080");
  } catch (const std::invalid_argument& e) {
    EXPECT_NE(std::string(e.what()).find("brackets"), std::string::npos) << e.what();
  }
}

const HostPolicy kLoopback{true, {}};
const HostPolicy kNetwork{false, {"arm-host", "arm-host.lan"}};

TEST(RequestPolicy, ServesItsOwnPagesAndToolsWithoutAnOrigin) {
  EXPECT_FALSE(refuseRequest("127.0.0.1:8080", "http://127.0.0.1:8080", kLoopback));
  EXPECT_FALSE(refuseRequest("localhost:8080", "http://localhost:8080", kLoopback));
  EXPECT_FALSE(refuseRequest("LocalHost:8080", "http://localhost:8080", kLoopback));  // names are not case-sensitive
  EXPECT_FALSE(refuseRequest("[::1]:8080", "http://[::1]:8080", kLoopback));
  EXPECT_FALSE(refuseRequest("127.1.2.3:8080", "", kLoopback));  // all of 127/8, and curl, a test, armctl
  EXPECT_FALSE(refuseRequest("arm-host.lan:8080", "http://arm-host.lan:8080", kNetwork));
  EXPECT_FALSE(refuseRequest("192.168.1.20:8080", "http://192.168.1.20:8080", kNetwork));
}

TEST(RequestPolicy, RefusesAPageFromAnotherSite) {
  const auto reason = refuseRequest("127.0.0.1:8080", "http://evil.example", kLoopback);
  ASSERT_TRUE(reason);
  EXPECT_NE(reason->find("evil.example"), std::string::npos);
  EXPECT_TRUE(refuseRequest("127.0.0.1:8080", "null", kLoopback));                   // a file:// page
  EXPECT_TRUE(refuseRequest("127.0.0.1:8080", "http://127.0.0.1:9999", kLoopback));  // another port is another site
  EXPECT_TRUE(refuseRequest("arm-host.lan:8080", "http://evil.example", kNetwork));
  EXPECT_TRUE(refuseRequest("", "", kLoopback));  // HTTP/1.1 without a Host
}

TEST(RequestPolicy, RefusesARebindingAttacksHostName) {
  // evil.example resolved to this machine: the page is same-origin with itself, but its Host gives it away.
  EXPECT_TRUE(refuseRequest("evil.example:8080", "http://evil.example:8080", kLoopback));
  EXPECT_TRUE(refuseRequest("evil.example:8080", "", kLoopback));
  EXPECT_TRUE(refuseRequest("127.evil.example:8080", "http://127.evil.example:8080", kLoopback));  // a name, not 127/8
  EXPECT_TRUE(refuseRequest("localhost.evil.example:8080", "", kLoopback));
  const auto network = refuseRequest("evil.example:8080", "http://evil.example:8080", kNetwork);
  ASSERT_TRUE(network);
  EXPECT_NE(network->find("--allow-host"), std::string::npos);
}

TEST(RequestPolicy, OnTheNetworkAllowsThisMachinesOwnNames) {
  const HostPolicy policy = HostPolicy::forListening(parseListenAddress("0.0.0.0:8080"), {"Arm-PC.example"});
  EXPECT_FALSE(policy.loopback_only);
  EXPECT_FALSE(refuseRequest("arm-pc.example:8080", "", policy));
  char name[256] = {};
  ASSERT_EQ(gethostname(name, sizeof name - 1), 0);
  EXPECT_FALSE(refuseRequest(std::string(name) + ":8080", "", policy)) << name;
  EXPECT_TRUE(HostPolicy::forListening(parseListenAddress("127.0.0.1:8080"), {}).loopback_only);
}

}  // namespace
}  // namespace arm::view
