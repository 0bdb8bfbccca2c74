#pragma once
// A program file for armctl run (TOML): its moves as an ARM_PROGRAM message. Angles are in degrees unless the file
// says `angles = "rad"` (or --rad is given); lengths in metres. docs/programs.md describes the format.
#include <arm/program_t.hpp>

#include <stdexcept>
#include <string>

namespace arm::armctl {

// A file that cannot be a program: its message names the file, the key (move 3's "pose", say) and the value.
class ProgramFileError : public std::runtime_error {
 public:
  using std::runtime_error::runtime_error;
};

// Reads a program; `rad` (armctl --rad) reads its angles as radians, unless the file says `angles = "deg"`, which is
// then an error. Throws ProgramFileError.
arm::program_t readProgramFile(const std::string& path, bool rad);
arm::program_t parseProgram(const std::string& text, const std::string& source, bool rad);

}  // namespace arm::armctl
