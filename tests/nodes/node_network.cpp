#include "node_network.hpp"

#include <poll.h>

#include <stdexcept>

namespace arm::test {

NodeNetwork::Node& NodeNetwork::node(const std::string& name) {
  for (auto& n : nodes_) {
    if (n->name == name) return *n;
  }
  nodes_.push_back(std::make_unique<Node>(Node{name, std::make_unique<LcmBus>("memq://"), nullptr, false}));
  return *nodes_.back();
}

LcmBus& NodeNetwork::bus(const std::string& name) { return *node(name).bus; }

LcmBus& NodeNetwork::restart(const std::string& name) {
  Node& n = node(name);
  n.handle = nullptr;
  n.bus = std::make_unique<LcmBus>("memq://");
  for (size_t i = 0; i < links_.size(); ++i) {
    if (links_[i].from == name) subscribeRelay(i);
  }
  return *n.bus;
}

void NodeNetwork::subscribeRelay(size_t link_index) {
  const Link& l = links_[link_index];
  // Looked up per message: the receiving node may have been restarted since.
  bus(l.from).subscribe(l.channel, [this, link_index](const uint8_t* data, size_t size, int64_t) {
    const Link& link = links_[link_index];
    if (link.lost && link.lost(link.channel)) {
      ++lost_;
      return;
    }
    ++forwarded_;
    bus(link.to).publish(link.channel, data, size);
  }, LcmBus::Delivery::Each);
}

void NodeNetwork::link(const std::string& from, const std::string& to, const std::string& channel) {
  links_.push_back({from, to, channel, nullptr});
  subscribeRelay(links_.size() - 1);
}

void NodeNetwork::setLoss(const std::string& from, const std::string& to, LossFilter lost) {
  bool found = false;
  for (Link& l : links_) {
    if (l.from == from && l.to == to) {
      l.lost = lost;
      found = true;
    }
  }
  if (!found) throw std::invalid_argument("no link from " + from + " to " + to);
}

void NodeNetwork::onReady(const std::string& name, std::function<void()> handle) { node(name).handle = std::move(handle); }

void NodeNetwork::setStopped(const std::string& name, bool stopped) { node(name).stopped = stopped; }

void NodeNetwork::pump(const std::function<bool()>& until) {
  // Bounded: a relay loop would be a bug in the test's links, not a reason to hang.
  for (int round = 0; round < 10'000; ++round) {
    if (until && until()) return;
    bool moved = false;
    for (size_t i = 0; i < nodes_.size(); ++i) {  // by index: a handler may add a node
      Node& n = *nodes_[i];
      pollfd ready{n.bus->fileno(), POLLIN, 0};
      if (n.stopped || poll(&ready, 1, 0) <= 0) continue;  // memq's fd is readable while messages wait
      moved = true;
      if (n.handle) {
        n.handle();
      } else {
        n.bus->handleReady();
      }
    }
    if (!moved) return;
  }
  throw std::runtime_error("NodeNetwork::pump: messages still moving after 10000 rounds");
}

}  // namespace arm::test
