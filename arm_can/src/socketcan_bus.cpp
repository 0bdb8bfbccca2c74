#include "arm_can/socketcan_bus.hpp"

#include "arm_can/receive_time.hpp"

#include <linux/can.h>
#include <linux/can/error.h>
#include <linux/can/raw.h>
#include <net/if.h>
#include <sys/ioctl.h>
#include <sys/socket.h>
#include <unistd.h>

#include <time.h>

#include <cerrno>
#include <cstring>
#include <stdexcept>

namespace arm::can {
namespace {

int64_t nowNs(clockid_t clock) {
  timespec ts{};
  clock_gettime(clock, &ts);
  return int64_t{ts.tv_sec} * 1'000'000'000 + ts.tv_nsec;
}

[[noreturn]] void fail(int fd, const std::string& what) {
  const std::string reason = std::strerror(errno);
  if (fd >= 0) close(fd);
  throw std::runtime_error(what + ": " + reason);
}

}  // namespace

SocketCanBus::SocketCanBus(const std::string& interface, const std::vector<CanFilter>& filters)
    : interface_(interface) {
  fd_ = socket(PF_CAN, SOCK_RAW | SOCK_NONBLOCK | SOCK_CLOEXEC, CAN_RAW);
  if (fd_ < 0) {
    fail(-1, "CAN interface '" + interface + "': cannot open a raw CAN socket (does this kernel have CAN? "
                                             "modprobe can-raw)");
  }
  ifreq request{};
  if (interface.size() >= sizeof request.ifr_name) fail(fd_, "CAN interface name '" + interface + "' is too long");
  std::strncpy(request.ifr_name, interface.c_str(), sizeof request.ifr_name - 1);
  if (ioctl(fd_, SIOCGIFINDEX, &request) < 0) {
    fail(fd_, "CAN interface '" + interface + "' not found (for a virtual bus: tools/vcan.sh up " + interface + ")");
  }
  std::vector<can_filter> raw_filters;
  for (const CanFilter& f : filters) raw_filters.push_back({f.id, f.mask});
  if (!raw_filters.empty() && setsockopt(fd_, SOL_CAN_RAW, CAN_RAW_FILTER, raw_filters.data(),
                                         static_cast<socklen_t>(raw_filters.size() * sizeof(can_filter))) < 0) {
    fail(fd_, "CAN interface '" + interface + "': cannot set receive filters");
  }
  const can_err_mask_t all_errors = CAN_ERR_MASK;
  if (setsockopt(fd_, SOL_CAN_RAW, CAN_RAW_ERR_FILTER, &all_errors, sizeof all_errors) < 0) {
    fail(fd_, "CAN interface '" + interface + "': cannot enable error frames");
  }
  // Without stamps (an old kernel) every frame is kNoReceiveTime, and the bridge uses its wake-up time.
  const int on = 1;
  stamped_ = setsockopt(fd_, SOL_SOCKET, SO_TIMESTAMPNS, &on, sizeof on) == 0;
  sockaddr_can address{};
  address.can_family = AF_CAN;
  address.can_ifindex = request.ifr_ifindex;
  if (bind(fd_, reinterpret_cast<sockaddr*>(&address), sizeof address) < 0) {
    fail(fd_, "CAN interface '" + interface + "': cannot bind");
  }
}

SocketCanBus::~SocketCanBus() {
  if (fd_ >= 0) close(fd_);
}

bool SocketCanBus::send(const CanFrame& frame) {
  can_frame raw{};
  raw.can_id = (frame.id & CAN_SFF_MASK) | (frame.rtr ? CAN_RTR_FLAG : 0u);
  raw.len = frame.len > 8 ? 8 : frame.len;
  std::memcpy(raw.data, frame.data.data(), 8);
  if (write(fd_, &raw, sizeof raw) != static_cast<ssize_t>(sizeof raw)) {
    pending_error_ = errno;  // ENETDOWN while the interface is down, ENOBUFS when its queue is full
    return false;
  }
  return true;
}

bool SocketCanBus::receive(CanFrame& frame) {
  int64_t received_ns = 0;
  return receive(frame, received_ns);
}

bool SocketCanBus::receive(CanFrame& frame, int64_t& received_ns) {
  can_frame raw{};
  iovec data{&raw, sizeof raw};
  alignas(cmsghdr) char control[CMSG_SPACE(sizeof(timespec))];
  msghdr message{};
  message.msg_iov = &data;
  message.msg_iovlen = 1;
  message.msg_control = control;
  message.msg_controllen = sizeof control;
  const ssize_t n = recvmsg(fd_, &message, 0);
  if (n != static_cast<ssize_t>(sizeof raw)) {
    // the kernel reports the interface going down once, as ENETDOWN on the next read (and POLLERR)
    if (n < 0 && errno != EAGAIN && errno != EWOULDBLOCK && errno != EINTR) pending_error_ = errno;
    return false;
  }
  frame.error = (raw.can_id & CAN_ERR_FLAG) != 0;
  frame.rtr = (raw.can_id & CAN_RTR_FLAG) != 0;
  frame.id = frame.error ? (raw.can_id & CAN_ERR_MASK)
                         : (raw.can_id & CAN_EFF_FLAG ? raw.can_id & CAN_EFF_MASK : raw.can_id & CAN_SFF_MASK);
  frame.len = raw.len > 8 ? 8 : raw.len;
  std::memcpy(frame.data.data(), raw.data, 8);
  received_ns = kNoReceiveTime;
  for (cmsghdr* c = stamped_ ? CMSG_FIRSTHDR(&message) : nullptr; c != nullptr; c = CMSG_NXTHDR(&message, c)) {
    if (c->cmsg_level != SOL_SOCKET || c->cmsg_type != SCM_TIMESTAMPNS) continue;
    timespec stamp{};
    std::memcpy(&stamp, CMSG_DATA(c), sizeof stamp);
    // The stamp is CLOCK_REALTIME: read both clocks now, back to back, and carry the frame's age over.
    const int64_t realtime_now = nowNs(CLOCK_REALTIME);
    const int64_t monotonic_now = nowNs(CLOCK_MONOTONIC);
    received_ns = monotonicFromRealtimeStamp(int64_t{stamp.tv_sec} * 1'000'000'000 + stamp.tv_nsec, realtime_now,
                                             monotonic_now);
  }
  return true;
}

int SocketCanBus::takeError() {
  const int error = pending_error_;
  pending_error_ = 0;
  return error;
}

bool SocketCanBus::linkUp() const {
  ifreq request{};
  std::strncpy(request.ifr_name, interface_.c_str(), sizeof request.ifr_name - 1);
  if (ioctl(fd_, SIOCGIFFLAGS, &request) < 0) return false;  // gone (ENODEV): not up
  return (request.ifr_flags & IFF_UP) != 0 && (request.ifr_flags & IFF_RUNNING) != 0;
}

std::string describeBusError(int error) {
  const char* name = strerrorname_np(error);
  return std::string(name != nullptr ? name : "errno " + std::to_string(error)) + ": " + std::strerror(error);
}

}  // namespace arm::can
