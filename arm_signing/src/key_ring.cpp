#include "arm_signing/key_ring.hpp"

#include <signal.h>
#include <sodium.h>
#include <spdlog/spdlog.h>
#include <sys/stat.h>

#include <chrono>
#include <utility>

#include "arm_config/config.hpp"
#include "arm_loop/thread_roles.hpp"
#include "arm_signing/key_file.hpp"

namespace arm {
namespace {

void wipe(KeySet& keys) {  // an absorbed key is as good as the key
  sodium_memzero(&keys.key, sizeof keys.key);
  sodium_memzero(&keys.accept, sizeof keys.accept);
  for (RetiredKey& retired : keys.retired) sodium_memzero(&retired.state, sizeof retired.state);
}

bool sameKeys(const KeySet& a, const KeySet& b) {
  return a.key_id == b.key_id && a.has_accept == b.has_accept && a.accept_id == b.accept_id;
}

}  // namespace

KeyRing::KeyRing(std::string key_file, std::string accept_key_file, Watch watch)
    : key_file_(std::move(key_file)), accept_key_file_(std::move(accept_key_file)) {
  if (sodium_init() < 0) throw ConfigError("security: libsodium could not start");
  if (std::string problem; !read(watched_, problem)) throw ConfigError(problem);
  first_ = watched_;  // before the thread starts: from then on watched_ is the thread's
  by_hand_ = watch == Watch::ByHand;
  if (!by_hand_) {
    // Every signal stays with the process's own threads: the watcher only reads files.
    sigset_t all;
    sigset_t before;
    sigfillset(&all);
    pthread_sigmask(SIG_SETMASK, &all, &before);
    try {
      watcher_ = std::thread([this] { this->watch(); });
    } catch (...) {
      pthread_sigmask(SIG_SETMASK, &before, nullptr);
      throw;
    }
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
  wipe(first_);
  wipe(watched_);
  for (KeySet& slot : slots_) wipe(slot);
}

bool KeyRing::read(KeySet& into, std::string& problem) {
  AuthKey key{};
  AuthKey accept{};
  // A second key that is absent or empty is none: a deployment adds it, and takes it away, while running.
  struct stat info {};
  const bool has_accept = !accept_key_file_.empty() && ::stat(accept_key_file_.c_str(), &info) == 0 && info.st_size > 0;
  const bool ok = readKeyFile(key_file_, key, problem) &&
                  (!has_accept || readKeyFile(accept_key_file_, accept, problem));
  if (ok) {
    crypto_auth_hmacsha512256_init(&into.key, key.data(), key.size());
    into.key_id = keyId(key);
    into.has_accept = has_accept;
    into.accept_id = has_accept ? keyId(accept) : "";
    if (has_accept) crypto_auth_hmacsha512256_init(&into.accept, accept.data(), accept.size());
  }
  sodium_memzero(key.data(), key.size());
  sodium_memzero(accept.data(), accept.size());
  return ok;
}

void KeyRing::checkFiles() {
  if (by_hand_) checkFilesNow();  // the thread's own watched_ is not to be touched from another thread
}

void KeyRing::checkFilesNow() {
  // Read every time, rather than trusting file times: a file replaced within the same tick of the kernel's coarse
  // clock, on a reused inode, would look unchanged.
  KeySet next = watched_;
  std::string problem;
  if (read(next, problem)) {
    if (sameKeys(next, watched_) && watched_.error.empty()) {
      wipe(next);
      return;
    }
    for (const auto* old : {&watched_.key, &watched_.accept}) {
      const std::string& id = old == &watched_.key ? watched_.key_id : watched_.accept_id;
      const bool present = old == &watched_.key || watched_.has_accept;
      if (!present || id == next.key_id || (next.has_accept && id == next.accept_id)) continue;
      next.retired[1] = std::move(next.retired[0]);  // the older one goes
      next.retired[0] = {*old, id, ++retirements_, 0};
    }
    if (!sameKeys(next, watched_)) {
      ++next.reloads;
      spdlog::info("security: key files read again: signing with key {}{}{}", next.key_id,
                   next.has_accept ? ", also accepting key " : "", next.accept_id);
    }
    next.error.clear();
  } else {
    wipe(next);
    if (problem == watched_.error) return;  // the same problem as at the last look: nothing new to hand over
    // The keys before stay; the files are read again at the next look: an editor may not be done.
    spdlog::error("{}; the keys before stay in use", problem);
    next = watched_;
    next.error = std::move(problem);
  }
  wipe(watched_);
  watched_ = std::move(next);
  slots_[back_] = watched_;
  back_ = middle_.exchange(back_ | kFresh, std::memory_order_acq_rel) & ~kFresh;
}

bool KeyRing::take(KeySet& keys, int64_t now_ns) noexcept {
  if ((middle_.load(std::memory_order_acquire) & kFresh) == 0) return false;
  front_ = middle_.exchange(front_, std::memory_order_acq_rel) & ~kFresh;
  KeySet& before = slots_[front_];
  std::swap(keys, before);  // moves: no allocation. `before` now holds the set the loop used until now
  for (RetiredKey& retired : keys.retired) {
    if (retired.id.empty() || retired.until_ns != 0) continue;
    retired.until_ns = now_ns + kRetiredKeyGrace_ns;
    for (const RetiredKey& earlier : before.retired) {  // this retirement was taken before: its grace already runs
      if (earlier.retirement == retired.retirement && earlier.until_ns != 0) retired.until_ns = earlier.until_ns;
    }
  }
  return true;
}

void KeyRing::watch() {
  becomeHelperThread("key-watch");  // it reads files now and then: never at the loop's priority
  std::unique_lock<std::mutex> lock(stop_mutex_);
  while (!stop_.wait_for(lock, std::chrono::nanoseconds(kCheckInterval_ns), [this] { return stopping_; })) {
    lock.unlock();
    try {
      checkFilesNow();
    } catch (const std::exception& e) {  // out of memory, say: the keys stay as they are
      spdlog::error("security: the key files could not be checked: {}", e.what());
    }
    lock.lock();
  }
}

}  // namespace arm
