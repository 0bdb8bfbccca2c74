// --listen parsing and the rule for which pages may talk to the view.
#include <gtest/gtest.h>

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

TEST(RequestPolicy, ServesItsOwnPagesAndToolsWithoutAnOrigin) {
  EXPECT_FALSE(refuseRequest("127.0.0.1:8080", "http://127.0.0.1:8080", true));
  EXPECT_FALSE(refuseRequest("localhost:8080", "http://localhost:8080", true));
  EXPECT_FALSE(refuseRequest("[::1]:8080", "http://[::1]:8080", true));
  EXPECT_FALSE(refuseRequest("127.0.0.1:8080", "", true));  // curl, a test, armctl
  EXPECT_FALSE(refuseRequest("arm-host.lan:8080", "http://arm-host.lan:8080", false));
}

TEST(RequestPolicy, RefusesAPageFromAnotherSite) {
  const auto reason = refuseRequest("127.0.0.1:8080", "http://evil.example", true);
  ASSERT_TRUE(reason);
  EXPECT_NE(reason->find("evil.example"), std::string::npos);
  EXPECT_TRUE(refuseRequest("127.0.0.1:8080", "null", true));                    // a file:// page
  EXPECT_TRUE(refuseRequest("127.0.0.1:8080", "http://127.0.0.1:9999", true));   // another port is another site
  EXPECT_TRUE(refuseRequest("arm-host.lan:8080", "http://evil.example", false));
}

TEST(RequestPolicy, OnLoopbackRefusesAForeignHostNameAsARebindingAttack) {
  // evil.example resolved to 127.0.0.1: the page is same-origin with itself, but its Host gives it away.
  EXPECT_TRUE(refuseRequest("evil.example:8080", "http://evil.example:8080", true));
  EXPECT_TRUE(refuseRequest("evil.example:8080", "", true));
}

}  // namespace
}  // namespace arm::view
