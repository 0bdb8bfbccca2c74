// arm-view: the live view of the arm in a browser. It reads the arm's LCM channels and serves a page, its
// script and styles (compiled in: it works offline) and a WebSocket of frames at the display's pace.
#include <spdlog/spdlog.h>

#include <nlohmann/json.hpp>

#include "arm_config/process_cli.hpp"
#include "arm_loop/clock.hpp"
#include "arm_loop/logging.hpp"
#include "arm_loop/loop_clock.hpp"
#include "arm_loop/signals.hpp"
#include "arm_signing/message_auth.hpp"
#include "embedded_assets.hpp"
#include "listen_address.hpp"
#include "view_node.hpp"
#include "web_server.hpp"

namespace {

std::string statusJson(const arm::view::ViewNode& node, const arm::view::WebServer& server, bool control) {
  const arm::view::ViewCounters& v = node.counters();
  const arm::view::ServerCounters s = server.counters();
  const int64_t now = arm::monotonicNs();
  const auto& snapshot = node.snapshot();
  const auto age = [now](const auto& latest) { return latest.seen() ? nlohmann::json(latest.ageAt(now)) : nlohmann::json(nullptr); };
  return nlohmann::json{{"control", control},
                        {"state_age_s", age(snapshot.state)},
                        {"controller_status_age_s", age(snapshot.controller)},
                        {"states_received", snapshot.state.count},
                        {"messages_dropped", snapshot.dropped},
                        {"frames_made", v.frames_made},
                        {"requests", v.requests},
                        {"requests_refused", v.requests_refused},
                        {"requests_invalid", v.requests_invalid},
                        {"requests_throttled", v.requests_throttled},
                        {"targets_sent", v.targets_sent},
                        {"targets_unanswered", v.targets_unanswered},
                        {"publish_failures", v.publish_failures},
                        {"http_requests", s.http_requests},
                        {"requests_forbidden", s.requests_forbidden},
                        {"pages_open", s.pages_open},
                        {"pages_total", s.pages_total},
                        {"pages_refused", s.pages_refused},
                        {"connections_refused", s.connections_refused},
                        {"messages_written", s.messages_written},
                        {"frames_dropped", s.frames_dropped},
                        {"replies_dropped", s.replies_dropped}}
      .dump(2);
}

}  // namespace

int main(int argc, char** argv) {
  CLI::App app{"arm-view: a live view of the arm in the browser. It reads ARM_STATE and the statuses and serves "
               "a page that draws the arm; with --control, a click on the page sends the arm there.", "arm-view"};
  arm::CommonOptions options;
  arm::addCommonOptions(app, options);
  std::string listen = "127.0.0.1:8080";
  bool control = false;
  double fps = 30.0;
  std::vector<std::string> allowed_hosts;
  app.add_option("--listen", listen, "ADDR:PORT to serve the page on (port 0: any free one; the URL is printed)")
      ->capture_default_str();
  app.add_flag("--control", control, "Let the page send pose and joint targets (without it, the page only watches)");
  app.add_option("--allow-host", allowed_hosts,
                 "A name of this machine that pages may use in their URL, besides its IP addresses and hostname "
                 "(with --listen on a non-loopback address)");
  app.add_option("--fps", fps, "Frames a second sent to each page")->check(CLI::Range(1.0, 60.0))->capture_default_str();
  return arm::runProcess(app, argc, argv, [&] {
    const arm::SystemConfig config = arm::resolveConfig(options);
    arm::setupLogging("arm-view", options.log_level);
    const arm::view::ListenAddress address = arm::view::parseListenAddress(listen);
    if (config.realtime.wanted()) spdlog::info("arm-view: not a control loop; it runs without real-time scheduling");
    arm::StopSignals signals;  // before LCM starts its thread
    arm::LcmBus bus(config.lcm.url);
    spdlog::info("arm-view: {}", arm::authenticateBus(bus, config));
    arm::view::ViewSettings settings;
    settings.geometry = config.geometry;
    settings.limits = config.limits;
    settings.channel_prefix = config.lcm.channel_prefix;
    settings.control = control;
    settings.fps = fps;
    arm::view::ViewNode node(settings, bus, arm::systemClock());
    arm::view::WebServer* server_ptr = nullptr;
    arm::view::WebServer server(address, arm::view::HostPolicy::forListening(address, allowed_hosts),
                                arm::view::embeddedAssets(),
                                {[&node] { return node.greeting(); },
                                 [&node](std::string_view text, int64_t now) { return node.onPageMessage(text, now); },
                                 [&node, &server_ptr, control] { return statusJson(node, *server_ptr, control); }});
    server_ptr = &server;
    server.watchReadable(bus.fileno(), [&bus] {
      // Asio waits edge-triggered: what is left behind a full batch would wait for the next message to arrive.
      constexpr int kBatch = 256;
      bus.markReadable();
      for (int round = 0; round < 4 && bus.handleReady(kBatch) == kBatch; ++round) {
      }
    });
    server.every(fps, [&node, &server](int64_t now) {
      node.tick(now);
      server.broadcast(node.frame(now));
    });
    spdlog::info("arm-view: serving {} ({} frames/s; {}) for the arm on {}ARM_STATE", server.url(), fps,
                 control ? "the page may send targets" : "watching only: start with --control to send targets",
                 config.lcm.channel_prefix);
    const int status = server.run(signals.fd());
    spdlog::info("arm-view: stopped");
    arm::flushLogging();
    return status;
  });
}
