#pragma once
// Nodes in one process, each on its own LCM ("memq://": in-memory, no sockets), joined by relays the test
// controls: which channels go from which node to which, and which messages a lossy link drops. A node that
// is killed and started again gets a new LCM; the relays into and out of it follow.
#include <cstdint>
#include <functional>
#include <memory>
#include <string>
#include <vector>

#include "arm_lcm/lcm_bus.hpp"

namespace arm::test {

class NodeNetwork {
 public:
  // Decides, per message on a link, whether it is lost.
  using LossFilter = std::function<bool(const std::string& channel)>;

  // A node's LCM, by name; created on first use.
  LcmBus& bus(const std::string& node);
  // The node's LCM is closed and opened anew: what was queued for it is gone, as with a killed process.
  LcmBus& restart(const std::string& node);
  // Every message `from` publishes on `channel` reaches `to` (unless the link loses it).
  void link(const std::string& from, const std::string& to, const std::string& channel);
  void setLoss(const std::string& from, const std::string& to, LossFilter lost);

  // How a node takes its messages in: its own handleLcm(now), for a node under test. By default the LCM's
  // handlers run directly (the test's own listeners, the relays).
  void onReady(const std::string& node, std::function<void()> handle);
  // A stopped process (SIGSTOP): its messages wait in its queue until it runs again.
  void setStopped(const std::string& node, bool stopped);
  // Lets every running node take in what is queued for it, until no running node has a message waiting, or
  // until `until` holds (checked before each round).
  void pump(const std::function<bool()>& until = nullptr);

  int64_t forwarded() const { return forwarded_; }
  int64_t lost() const { return lost_; }

 private:
  struct Node {
    std::string name;
    std::unique_ptr<LcmBus> bus;
    std::function<void()> handle;
    bool stopped = false;
  };
  struct Link {
    std::string from, to, channel;
    LossFilter lost;
  };
  Node& node(const std::string& name);
  void subscribeRelay(size_t link_index);

  std::vector<std::unique_ptr<Node>> nodes_;
  std::vector<Link> links_;
  int64_t forwarded_ = 0;
  int64_t lost_ = 0;
};

}  // namespace arm::test
