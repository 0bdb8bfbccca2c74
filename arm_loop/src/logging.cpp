#include "arm_loop/logging.hpp"

#include <pthread.h>
#include <signal.h>
#include <spdlog/async.h>
#include <spdlog/sinks/stdout_color_sinks.h>
#include <spdlog/spdlog.h>

#include <stdexcept>

#include "arm_loop/thread_roles.hpp"

namespace arm {
namespace {

constexpr const char* kPattern = "%Y-%m-%d %H:%M:%S.%e %n %^%l%$: %v";

}  // namespace

void setupStartupLogging(const std::string& process_name) {
  auto logger = std::make_shared<spdlog::logger>(process_name, std::make_shared<spdlog::sinks::stderr_color_sink_mt>());
  logger->set_pattern(kPattern);
  spdlog::set_default_logger(logger);
}

void setupLogging(const std::string& process_name, const std::string& level) {
  const auto parsed = spdlog::level::from_str(level);
  if (parsed == spdlog::level::off && level != "off") {
    throw std::invalid_argument("--log-level '" + level + "': expected trace, debug, info, warn, error, critical or off");
  }
  // The logging thread must never take a signal meant for the loop's signalfd (SIGTERM would then kill
  // the process before it can stop cleanly): it is created with every signal blocked.
  sigset_t all;
  sigset_t previous;
  sigfillset(&all);
  pthread_sigmask(SIG_SETMASK, &all, &previous);
  spdlog::init_thread_pool(8192, 1, [] { becomeHelperThread("log-writer"); });  // a slow stderr never stalls the loop
  pthread_sigmask(SIG_SETMASK, &previous, nullptr);
  // Logs go to stderr, so stdout stays clean for a tool's output.
  spdlog::drop(process_name);  // the start-up logger of the same name
  auto logger = spdlog::create_async_nb<spdlog::sinks::stderr_color_sink_mt>(process_name);
  logger->set_pattern(kPattern);
  logger->set_level(parsed);
  logger->flush_on(spdlog::level::warn);
  spdlog::set_default_logger(logger);
}

void flushLogging() {
  // Drains the asynchronous queue and stops its thread: the last lines (the exit summary) are not lost.
  spdlog::shutdown();
}

}  // namespace arm
