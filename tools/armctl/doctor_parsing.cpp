// armctl doctor's parsers: the readings from the text that LCM URLs, iproute2's JSON and /proc give.
#include <fmt/format.h>

#include <nlohmann/json.hpp>
#include <sstream>
#include <string_view>

#include "doctor_checks.hpp"

namespace arm::doctor {

LcmAddress parseLcmUrl(const std::string& url, const char* default_url_env) {
  LcmAddress a;
  a.url = url;
  if (a.url.empty()) a.url = (default_url_env != nullptr && *default_url_env != '\0') ? default_url_env : kLcmDefaultUrl;
  const std::string scheme = "udpm://";
  if (a.url.rfind(scheme, 0) != 0) return a;
  a.udpm = true;
  // LCM's defaults for the parts a udpm URL leaves out.
  a.group = "239.255.76.67";
  a.port = 7667;
  std::string rest = a.url.substr(scheme.size());
  std::string options;
  if (const auto q = rest.find('?'); q != std::string::npos) {
    options = rest.substr(q + 1);
    rest = rest.substr(0, q);
  }
  if (const auto colon = rest.find(':'); colon != std::string::npos) {
    a.port = std::atoi(rest.substr(colon + 1).c_str());
    rest = rest.substr(0, colon);
  }
  if (!rest.empty()) a.group = rest;
  std::stringstream ss(options);
  std::string option;
  while (std::getline(ss, option, '&')) {
    const auto eq = option.find('=');
    if (eq == std::string::npos) continue;
    const std::string key = option.substr(0, eq);
    const std::string value = option.substr(eq + 1);
    if (key == "ttl") a.ttl = std::atoi(value.c_str());
    if (key == "recv_buf_size") a.recv_buf_size = std::atol(value.c_str());
  }
  return a;
}

namespace {

std::string trimmed(const std::string& text) {
  const auto begin = text.find_first_not_of(" \t\r\n");
  if (begin == std::string::npos) return "";
  return text.substr(begin, text.find_last_not_of(" \t\r\n") - begin + 1);
}

}  // namespace

RouteReading parseIpRouteGet(int exit_status, const std::string& output) {
  RouteReading reading;
  reading.answer = RouteAnswer::IpFailed;
  const std::string text = trimmed(output);
  if (exit_status != 0) {
    // "RTNETLINK answers: Network is unreachable": the kernel has no route; anything else is ip's own trouble.
    constexpr std::string_view kKernelSays = "RTNETLINK answers: ";
    if (const auto at = text.find(kKernelSays); at != std::string::npos) {
      reading.answer = RouteAnswer::NoRoute;
      reading.message = trimmed(text.substr(at + kKernelSays.size()));
    } else if (exit_status < 0) {
      reading.message = "it did not answer in time";
    } else {
      reading.message = text.empty() ? fmt::format("exit status {}", exit_status) : text;
    }
    return reading;
  }
  const auto parsed = nlohmann::json::parse(text, nullptr, /*allow_exceptions=*/false);
  if (parsed.is_array() && !parsed.empty() && parsed[0].is_object() && parsed[0].contains("dev") &&
      parsed[0]["dev"].is_string()) {
    reading.answer = RouteAnswer::Route;
    reading.device = parsed[0]["dev"].get<std::string>();
    return reading;
  }
  reading.message = "unexpected output: " + text;
  return reading;
}

InterfaceReading parseIpLinkJson(const std::string& json, const std::string& name) {
  InterfaceReading reading;
  reading.name = name;
  const auto parsed = nlohmann::json::parse(json, nullptr, /*allow_exceptions=*/false);
  if (!parsed.is_array()) return reading;
  for (const auto& link : parsed) {
    if (!link.is_object() || link.value("ifname", "") != name) continue;
    reading.exists = true;
    if (link.contains("flags") && link["flags"].is_array()) {
      for (const auto& flag : link["flags"]) {
        if (flag == "UP") reading.up = true;
        if (flag == "MULTICAST") reading.multicast = true;
      }
    }
    if (!link.contains("linkinfo") || !link["linkinfo"].is_object()) break;
    const auto& info = link["linkinfo"];
    reading.kind = info.value("info_kind", "");
    if (!info.contains("info_data") || !info["info_data"].is_object()) break;
    const auto& data = info["info_data"];
    reading.can_state = data.value("state", "");
    if (data.contains("bittiming") && data["bittiming"].is_object() && data["bittiming"].contains("bitrate") &&
        data["bittiming"]["bitrate"].is_number()) {
      reading.bitrate = data["bittiming"]["bitrate"].get<long>();
    }
    break;
  }
  return reading;
}

uint64_t parseCapEff(const std::string& proc_status) {
  const std::string key = "CapEff:";
  const auto at = proc_status.find(key);
  if (at == std::string::npos) return 0;
  return std::stoull(proc_status.substr(at + key.size()), nullptr, 16);
}

}  // namespace arm::doctor
