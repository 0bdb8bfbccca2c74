#include "listen_address.hpp"

#include <arpa/inet.h>
#include <unistd.h>

#include <algorithm>
#include <array>
#include <cctype>
#include <charconv>
#include <stdexcept>

namespace arm::view {
namespace {

// The host part of a Host header or of an Origin's authority: "[::1]:8080" -> "::1", "a.b:80" -> "a.b".
std::string_view hostName(std::string_view authority) {
  if (authority.starts_with('[')) {
    const size_t close = authority.find(']');
    return close == std::string_view::npos ? authority : authority.substr(1, close - 1);
  }
  return authority.substr(0, authority.rfind(':'));
}

bool isIpv4(std::string_view host, in_addr& address) {
  return inet_pton(AF_INET, std::string(host).c_str(), &address) == 1;
}
bool isIpv6(std::string_view host, in6_addr& address) {
  return inet_pton(AF_INET6, std::string(host).c_str(), &address) == 1;
}
bool isIpLiteral(std::string_view host) {
  in_addr v4{};
  in6_addr v6{};
  return isIpv4(host, v4) || isIpv6(host, v6);
}

// 127.0.0.0/8, ::1 and "localhost", read as addresses: "127.evil.example" is a name, not a loopback address.
bool isLoopbackName(std::string_view host) {
  if (host == "localhost") return true;
  in_addr v4{};
  if (isIpv4(host, v4)) return (ntohl(v4.s_addr) >> 24) == 127;
  in6_addr v6{};
  return isIpv6(host, v6) && IN6_IS_ADDR_LOOPBACK(&v6);
}

std::string lowercase(std::string_view text) {
  std::string out(text);
  std::transform(out.begin(), out.end(), out.begin(), [](unsigned char c) { return static_cast<char>(std::tolower(c)); });
  return out;
}

}  // namespace

bool ListenAddress::loopback() const { return isLoopbackName(host); }

std::string ListenAddress::url(uint16_t bound_port) const {
  std::string shown = host;
  if (host == "0.0.0.0") shown = "127.0.0.1";  // every address: this machine's own is one of them
  if (host == "::") shown = "::1";
  if (shown.find(':') != std::string::npos) shown = "[" + shown + "]";
  return "http://" + shown + ":" + std::to_string(bound_port) + "/";
}

ListenAddress parseListenAddress(std::string_view text) {
  const size_t colon = text.rfind(':');
  if (colon == std::string_view::npos || colon + 1 == text.size()) {
    throw std::invalid_argument("--listen '" + std::string(text) + "': expected ADDR:PORT, e.g. 127.0.0.1:8080");
  }
  std::string_view host = text.substr(0, colon);
  const std::string_view port_text = text.substr(colon + 1);
  if (host.starts_with('[') && host.ends_with(']')) {
    host = host.substr(1, host.size() - 2);
  } else if (host.find(':') != std::string_view::npos) {
    throw std::invalid_argument("--listen '" + std::string(text) + "': write an IPv6 address in brackets, [::1]:8080");
  }
  if (host.empty()) throw std::invalid_argument("--listen '" + std::string(text) + "': the address is missing");
  unsigned port = 0;
  const auto [end, error] = std::from_chars(port_text.data(), port_text.data() + port_text.size(), port);
  if (error != std::errc{} || end != port_text.data() + port_text.size() || port > 65535) {
    throw std::invalid_argument("--listen '" + std::string(text) + "': the port must be a number from 0 to 65535");
  }
  ListenAddress address{std::string(host), static_cast<uint16_t>(port)};
  if (address.host == "localhost") address.host = "127.0.0.1";
  return address;
}

HostPolicy HostPolicy::forListening(const ListenAddress& address, const std::vector<std::string>& allowed_hosts) {
  HostPolicy policy;
  policy.loopback_only = address.loopback();
  for (const std::string& name : allowed_hosts) policy.names.push_back(lowercase(name));
  if (!policy.loopback_only) {
    std::array<char, 256> name{};
    if (gethostname(name.data(), name.size() - 1) == 0 && name[0] != '\0') {
      const std::string full = lowercase(name.data());
      policy.names.push_back(full);
      policy.names.push_back(full.substr(0, full.find('.')));
    }
  }
  return policy;
}

std::optional<std::string> refuseRequest(std::string_view host_header, std::string_view origin_header,
                                         const HostPolicy& policy) {
  if (host_header.empty()) return "a request without a Host header";  // HTTP/1.1 requires one
  const std::string host = lowercase(hostName(host_header));
  if (policy.loopback_only) {
    if (!isLoopbackName(host)) {
      return "Host '" + std::string(host_header) + "' is not this machine: the view listens on loopback only";
    }
  } else if (!isIpLiteral(host) && host != "localhost" &&
             std::find(policy.names.begin(), policy.names.end(), host) == policy.names.end()) {
    return "Host '" + std::string(host_header) + "' is not one of this machine's names (arm-view --allow-host NAME adds one)";
  }
  if (origin_header.empty()) return std::nullopt;  // not a browser page: a tool on this machine
  std::string_view authority = origin_header;
  for (const std::string_view scheme : {"http://", "https://"}) {
    if (authority.starts_with(scheme)) authority.remove_prefix(scheme.size());
  }
  if (lowercase(authority) != lowercase(host_header)) {
    return "a page from " + std::string(origin_header) + " may not use this view (it serves " +
           std::string(host_header) + ")";
  }
  return std::nullopt;
}

}  // namespace arm::view
