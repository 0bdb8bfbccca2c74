// lossy_lcm_proxy: joins two LCM URLs and forwards every message both ways, dropping each with a
// seeded probability, so that tests can run the plant on one side and the controller on the other
// over a lossy link. On SIGTERM or SIGINT it prints, per direction and channel, what it forwarded
// and what it dropped:
//   lossy_lcm_proxy: A->B ARM_STATE forwarded 9012 dropped 1003
#include <lcm/lcm.h>
#include <poll.h>

#include <CLI/CLI.hpp>
#include <cstdio>
#include <functional>
#include <map>
#include <random>
#include <string>
#include <string_view>
#include <unordered_map>

#include "arm_loop/signals.hpp"

namespace {

struct Counts {
  int64_t forwarded = 0;
  int64_t dropped = 0;
};

class Side;

struct Proxy {
  std::mt19937_64 rng;
  std::bernoulli_distribution drop;
  Proxy(uint64_t seed, double p) : rng(seed), drop(p) {}
};

// One LCM URL. What it hears goes to the other side, except the copies of what the proxy itself
// published here: LCM's multicast delivers those back to it.
class Side {
 public:
  Side(std::string name, const std::string& url, Proxy& proxy) : name_(std::move(name)), proxy_(proxy) {
    lcm_ = lcm_create(url.c_str());
    if (lcm_ == nullptr) throw std::runtime_error("cannot start LCM on " + url);
    subscription_ = lcm_subscribe(lcm_, ".*", &Side::onMessage, this);
    lcm_subscription_set_queue_capacity(subscription_, 100000);
  }
  ~Side() {
    lcm_unsubscribe(lcm_, subscription_);
    lcm_destroy(lcm_);
  }
  Side(const Side&) = delete;
  Side& operator=(const Side&) = delete;

  void connect(Side& other) { other_ = &other; }
  int fileno() const { return lcm_get_fileno(lcm_); }
  void handle() { lcm_handle_timeout(lcm_, 0); }
  const std::string& name() const { return name_; }
  const std::map<std::string, Counts>& counts() const { return counts_; }

  void publishEcho(const char* channel, const void* data, unsigned size) {
    ++own_copies_[key(channel, data, size)];
    // A copy that never comes back (the kernel dropped it) must not stay forever.
    if (own_copies_.size() > 100000) own_copies_.clear();
    lcm_publish(lcm_, channel, data, size);
  }

 private:
  static size_t key(const char* channel, const void* data, unsigned size) {
    const size_t h = std::hash<std::string_view>{}(std::string_view(static_cast<const char*>(data), size));
    return h ^ (std::hash<std::string_view>{}(channel) * 0x9E3779B97F4A7C15ull);
  }

  static void onMessage(const lcm_recv_buf_t* rbuf, const char* channel, void* user) {
    auto* self = static_cast<Side*>(user);
    const auto own = self->own_copies_.find(key(channel, rbuf->data, rbuf->data_size));
    if (own != self->own_copies_.end()) {
      if (--own->second == 0) self->own_copies_.erase(own);
      return;
    }
    Counts& counts = self->counts_[channel];
    if (self->proxy_.drop(self->proxy_.rng)) {
      ++counts.dropped;
      return;
    }
    ++counts.forwarded;
    self->other_->publishEcho(channel, rbuf->data, rbuf->data_size);
  }

  std::string name_;
  Proxy& proxy_;
  lcm_t* lcm_ = nullptr;
  lcm_subscription_t* subscription_ = nullptr;
  Side* other_ = nullptr;
  std::map<std::string, Counts> counts_;  // of messages heard on this side, by channel
  std::unordered_map<size_t, int> own_copies_;
};

void printCounts(const Side& from, const Side& to) {
  for (const auto& [channel, c] : from.counts()) {
    std::printf("lossy_lcm_proxy: %s->%s %s forwarded %lld dropped %lld\n", from.name().c_str(), to.name().c_str(),
                channel.c_str(), static_cast<long long>(c.forwarded), static_cast<long long>(c.dropped));
  }
}

}  // namespace

int main(int argc, char** argv) {
  CLI::App app{"lossy_lcm_proxy: forwards every LCM message between two URLs both ways, dropping some", "lossy_lcm_proxy"};
  std::string url_a, url_b;
  double drop = 0.1;
  uint64_t seed = 1;
  app.add_option("--a", url_a, "LCM URL of side A")->required();
  app.add_option("--b", url_b, "LCM URL of side B")->required();
  app.add_option("--drop", drop, "Probability that a message is dropped")->check(CLI::Range(0.0, 1.0));
  app.add_option("--seed", seed, "Seed of the drop decisions");
  CLI11_PARSE(app, argc, argv);
  try {
    arm::StopSignals signals;  // before LCM starts its threads
    Proxy proxy(seed, drop);
    Side a("A", url_a, proxy);
    Side b("B", url_b, proxy);
    a.connect(b);
    b.connect(a);
    std::printf("lossy_lcm_proxy: forwarding between %s (A) and %s (B), dropping %.3f, seed %llu\n", url_a.c_str(),
                url_b.c_str(), drop, static_cast<unsigned long long>(seed));
    std::fflush(stdout);
    pollfd fds[3] = {{signals.fd(), POLLIN, 0}, {a.fileno(), POLLIN, 0}, {b.fileno(), POLLIN, 0}};
    while (true) {
      if (poll(fds, 3, -1) < 0) continue;  // EINTR
      if (fds[0].revents != 0) break;
      if (fds[1].revents != 0) a.handle();
      if (fds[2].revents != 0) b.handle();
    }
    printCounts(a, b);
    printCounts(b, a);
    std::fflush(stdout);
  } catch (const std::exception& e) {
    std::fprintf(stderr, "lossy_lcm_proxy: %s\n", e.what());
    return 1;
  }
  return 0;
}
