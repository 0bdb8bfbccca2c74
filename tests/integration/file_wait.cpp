#include "file_wait.hpp"

#include <poll.h>
#include <sys/inotify.h>
#include <sys/syscall.h>
#include <unistd.h>

#include <array>
#include <cerrno>
#include <filesystem>
#include <system_error>

namespace arm::test {
namespace {

struct Fd {
  int fd;
  ~Fd() {
    if (fd >= 0) ::close(fd);
  }
};

// Reads the pending events; true if one is about the file `name` in the watched directory.
bool drainEvents(int fd, const std::string& name) {
  alignas(inotify_event) std::array<char, 4096> buffer{};
  bool about_it = false;
  for (;;) {
    const ssize_t n = ::read(fd, buffer.data(), buffer.size());
    if (n <= 0) return about_it;  // EAGAIN: all read
    for (ssize_t at = 0; at < n;) {
      const auto* event = reinterpret_cast<const inotify_event*>(buffer.data() + at);
      if (event->len > 0 && name == event->name) about_it = true;
      if (event->mask & IN_Q_OVERFLOW) about_it = true;  // some were lost: look again
      at += static_cast<ssize_t>(sizeof(inotify_event) + event->len);
    }
  }
}

}  // namespace

bool waitForFile(const std::string& path, const std::function<bool()>& done, std::chrono::milliseconds timeout,
                 pid_t pid) {
  const Fd events{::inotify_init1(IN_NONBLOCK | IN_CLOEXEC)};
  if (events.fd < 0) throw std::system_error(errno, std::generic_category(), "inotify_init1");
  // The directory is watched, so that a file that does not exist yet, or is made anew, is seen too.
  const std::filesystem::path file(path);
  const std::string dir = file.has_parent_path() ? file.parent_path().string() : ".";
  if (::inotify_add_watch(events.fd, dir.c_str(), IN_MODIFY | IN_CLOSE_WRITE | IN_CREATE | IN_MOVED_TO) < 0) {
    throw std::system_error(errno, std::generic_category(), "inotify_add_watch " + dir);
  }
  // Readable once the process has ended (it is not reaped here, so its pid cannot be reused meanwhile).
  const Fd ended{pid > 0 ? static_cast<int>(::syscall(SYS_pidfd_open, pid, 0)) : -1};
  const auto deadline = std::chrono::steady_clock::now() + timeout;
  const std::string name = file.filename().string();
  for (bool changed = true;; ) {
    if (changed && done()) return true;
    const auto left =
        std::chrono::duration_cast<std::chrono::milliseconds>(deadline - std::chrono::steady_clock::now());
    if (left.count() <= 0) return done();
    std::array<pollfd, 2> fds{pollfd{events.fd, POLLIN, 0}, pollfd{ended.fd, POLLIN, 0}};
    const int ready = ::poll(fds.data(), ended.fd >= 0 ? 2 : 1, static_cast<int>(left.count()) + 1);
    if (ready < 0 && errno != EINTR) throw std::system_error(errno, std::generic_category(), "poll");
    if (ended.fd >= 0 && (fds[1].revents & POLLIN) != 0) return done();
    changed = ready > 0 && drainEvents(events.fd, name);
  }
}

bool waitForLogText(ChildProcess& child, const std::string& log_path, const std::string& text,
                    std::chrono::milliseconds timeout) {
  const auto holds = [&] { return child.log().find(text) != std::string::npos; };
  waitForFile(log_path, holds, timeout, child.running() ? child.pid() : -1);
  return holds();
}

}  // namespace arm::test
