#pragma once
// arm-view's --listen ADDR:PORT, and which pages may talk to it. Without Boost, so that the rules are tested
// in plain unit tests and the server's one heavy file only applies them.
#include <cstdint>
#include <optional>
#include <string>
#include <string_view>
#include <vector>

namespace arm::view {

struct ListenAddress {
  std::string host;   // an IPv4 or IPv6 literal, without brackets ("localhost" becomes 127.0.0.1)
  uint16_t port = 0;  // 0: the kernel picks one, and the printed URL says which
  bool loopback() const;
  // The URL a browser on this machine opens, e.g. http://127.0.0.1:8080/.
  std::string url(uint16_t bound_port) const;
};

// "127.0.0.1:8080", "[::1]:8080", "0.0.0.0:8080" or "localhost:8080". Throws std::invalid_argument naming
// what is wrong.
ListenAddress parseListenAddress(std::string_view text);

// Which Host names a request may carry. A DNS name that an attacker points at this machine (DNS rebinding) makes
// their page same-origin with the view, so names are allowed by list: IP literals, "localhost" on loopback, and
// on other addresses this machine's own names (gethostname, with and without its domain) and --allow-host's.
struct HostPolicy {
  bool loopback_only = true;        // listening on a loopback address
  std::vector<std::string> names;   // allowed besides IP literals
  // The policy for a server listening at `address`.
  static HostPolicy forListening(const ListenAddress& address, const std::vector<std::string>& allowed_hosts);
};

// Whether a request may be served, given its Host and Origin headers (empty when absent). A page from another
// site must not steer the arm through the visitor's browser (cross-site WebSocket hijacking), so an Origin must
// name this server's own Host; and the Host must pass the policy. Returns the reason to refuse, or nothing.
std::optional<std::string> refuseRequest(std::string_view host_header, std::string_view origin_header,
                                         const HostPolicy& policy);

}  // namespace arm::view
