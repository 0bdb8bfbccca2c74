// armctl run PROGRAM.toml: sends the program; the controller runs it, so it goes on if armctl goes away. Prints
// each move as it starts and exits 0 when the program completes (follow_target.hpp has the rest).
#include <arm/program_t.hpp>
#include <fmt/format.h>

#include <iostream>

#include "arm_lcm/channels.hpp"
#include "arm_lcm/lcm_bus.hpp"
#include "arm_loop/clock.hpp"
#include "armctl.hpp"
#include "follow_target.hpp"
#include "program_file.hpp"

namespace arm::armctl {

int runProgram(const Options& options) {
  arm::program_t program;
  try {
    program = readProgramFile(options.program_path, options.rad);
  } catch (const ProgramFileError& e) {
    std::cerr << "armctl run: " << e.what() << "\n";
    return 2;
  }
  program.utime = wallUtime();
  std::cout << fmt::format("program {}{}: {} moves\n", options.program_path,
                           program.name.empty() ? "" : " (" + program.name + ")", program.num_moves);
  Options run = options;
  run.timeout_s = options.run_timeout_s;
  int shown = 0;
  return follow(
      run, program.utime,
      [&](LcmBus& bus, const Channels& channels) { Publisher<arm::program_t>(bus, channels.program).publish(program); },
      [&](const arm::controller_status_t& s) {
        if (s.program_move == shown || s.program_move <= 0) return;
        shown = s.program_move;
        std::cout << fmt::format("move {}/{}: progress {:.0f}%\n", s.program_move, s.program_moves,
                                 s.trajectory_progress * 100.0)
                  << std::flush;
      });
}

}  // namespace arm::armctl
