#include "arm_runtime/key_ring.hpp"

#include <signal.h>
#include <sodium.h>
#include <spdlog/spdlog.h>
#include <sys/stat.h>

#include <chrono>
#include <tuple>
#include <utility>

#include "arm_runtime/config.hpp"
#include "arm_runtime/key_file.hpp"

namespace arm {

KeyRing::KeyRing(std::string key_file, std::string accept_key_file, Watch watch)
    : key_file_(std::move(key_file)), accept_key_file_(std::move(accept_key_file)) {
  if (sodium_init() < 0) throw ConfigError("security: libsodium could not start");
  if (std::string problem; !load(watched_, problem)) throw ConfigError(problem);
  if (watch == Watch::Thread) {
    // Every signal stays with the process's own threads: the watcher only reads files.
    sigset_t all;
    sigset_t before;
    sigfillset(&all);
    pthread_sigmask(SIG_SETMASK, &all, &before);
    watcher_ = std::thread([this] { this->watch(); });
    pthread_sigmask(SIG_SETMASK, &before, nullptr);
  }
}

KeyRing::~KeyRing() {
  {
    const std::lock_guard<std::mutex> lock(stop_mutex_);
    stopping_ = true;
  }
  stop_.notify_all();
  if (watcher_.joinable()) watcher_.join();
  for (KeySet* keys : {&watched_, &handoff_}) {  // an absorbed key is as good as the key
    sodium_memzero(&keys->key, sizeof keys->key);
    sodium_memzero(&keys->accept, sizeof keys->accept);
  }
}

KeyRing::FileStamp KeyRing::stampOf(const std::string& path) {
  struct stat info {};
  if (path.empty() || ::stat(path.c_str(), &info) != 0) return {};
  return {int64_t{info.st_mtim.tv_sec} * 1'000'000'000 + info.st_mtim.tv_nsec, int64_t{info.st_size},
          static_cast<uint64_t>(info.st_ino)};
}

bool KeyRing::load(KeySet& into, std::string& problem) {
  const FileStamp key_stamp = stampOf(key_file_);
  const FileStamp accept_stamp = stampOf(accept_key_file_);
  AuthKey key{};
  AuthKey accept{};
  // A second key that is absent or empty is none: a deployment adds it, and takes it away, while running.
  const bool has_accept = accept_stamp.size > 0;
  if (!readKeyFile(key_file_, key, problem) || (has_accept && !readKeyFile(accept_key_file_, accept, problem))) {
    return false;
  }
  crypto_auth_hmacsha512256_init(&into.key, key.data(), key.size());
  into.key_id = keyId(key);
  into.has_accept = has_accept;
  into.accept_id = has_accept ? keyId(accept) : "";
  if (has_accept) crypto_auth_hmacsha512256_init(&into.accept, accept.data(), accept.size());
  sodium_memzero(key.data(), key.size());
  sodium_memzero(accept.data(), accept.size());
  key_stamp_ = key_stamp;
  accept_stamp_ = accept_stamp;
  return true;
}

void KeyRing::retire(const KeyState& state, const std::string& id) {
  watched_.retired[1] = std::move(watched_.retired[0]);  // the older one goes
  watched_.retired[0] = {state, id, 0};
}

void KeyRing::checkFiles() {
  if (stampOf(key_file_) != key_stamp_ || stampOf(accept_key_file_) != accept_stamp_) {
    KeySet next = watched_;
    std::string problem;
    if (load(next, problem)) {
      const KeySet before = watched_;
      watched_ = std::move(next);
      for (const auto& [state, id, present] : {std::tuple{before.key, before.key_id, true},
                                               std::tuple{before.accept, before.accept_id, before.has_accept}}) {
        if (present && id != watched_.key_id && !(watched_.has_accept && id == watched_.accept_id)) retire(state, id);
      }
      ++watched_.reloads;
      watched_.error.clear();
      spdlog::info("security: key files read again: signing with key {}{}{}", watched_.key_id,
                   watched_.has_accept ? ", also accepting key " : "", watched_.accept_id);
    } else if (problem != watched_.error) {
      // The stamps stay as they were, so the files are read again at the next check: an editor may not be done.
      spdlog::error("{}; the keys before stay in use", problem);
      watched_.error = std::move(problem);
    } else {
      return;  // the same problem as at the last check
    }
    unsent_ = true;
  }
  if (unsent_ && !ready_.load(std::memory_order_acquire)) {
    handoff_ = watched_;
    unsent_ = false;
    ready_.store(true, std::memory_order_release);
  }
}

bool KeyRing::take(KeySet& keys, int64_t now_ns) noexcept {
  if (!ready_.load(std::memory_order_acquire)) return false;
  std::swap(keys, handoff_);  // moves: no allocation
  for (RetiredKey& retired : keys.retired) {
    if (retired.id.empty() || retired.until_ns != 0) continue;
    retired.until_ns = now_ns + kRetiredKeyGrace_ns;
    for (const RetiredKey& earlier : handoff_.retired) {  // retired before: its grace already runs
      if (earlier.id == retired.id && earlier.until_ns != 0) retired.until_ns = earlier.until_ns;
    }
  }
  ready_.store(false, std::memory_order_release);
  return true;
}

void KeyRing::watch() {
  std::unique_lock<std::mutex> lock(stop_mutex_);
  while (!stop_.wait_for(lock, std::chrono::nanoseconds(kCheckInterval_ns), [this] { return stopping_; })) {
    lock.unlock();
    try {
      checkFiles();
    } catch (const std::exception& e) {  // out of memory, say: the keys stay as they are
      spdlog::error("security: the key files could not be checked: {}", e.what());
    }
    lock.lock();
  }
}

}  // namespace arm
