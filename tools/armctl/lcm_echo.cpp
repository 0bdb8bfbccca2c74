#include "lcm_echo.hpp"

#include <lcm/lcm.h>

#include <iostream>

#include "arm_runtime/realtime.hpp"
#include "bench_processes.hpp"

namespace arm::armctl::bench {
namespace {

struct Echo {
  lcm_t* lcm;
  const char* answer;
};

void answer(const lcm_recv_buf_t* rbuf, const char* /*channel*/, void* user) {
  const auto* echo = static_cast<const Echo*>(user);
  lcm_publish(echo->lcm, echo->answer, rbuf->data, rbuf->data_size);
}

}  // namespace

int lcmEcho(const Options& options, const EchoChannels& channels) {
  applyRealtime(resolveConfig(options.common).realtime);
  const std::string url = benchUrl(options);
  lcm_t* lcm = lcm_create(url.c_str());
  if (lcm == nullptr) {
    std::cerr << "armctl lcm-echo: LCM could not start on " << url << "\n";
    return 1;
  }
  Echo echo{lcm, channels.answer.c_str()};
  lcm_subscribe(lcm, channels.listen.c_str(), &answer, &echo);
  // SIGTERM's default action ends it: the bench stops it that way, and a bare loop has nothing to clean up.
  while (lcm_handle(lcm) == 0) {
  }
  std::cerr << "armctl lcm-echo: lcm_handle failed on " << url << "\n";
  lcm_destroy(lcm);
  return 1;
}

}  // namespace arm::armctl::bench
