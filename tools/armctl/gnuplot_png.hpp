#pragma once
// What armctl's pictures share (plot, identify --plot): a private directory for the data and the script, gnuplot's
// quoting, and running gnuplot on a script that draws one PNG, with a clear error when it is missing or fails.
#include <filesystem>
#include <string>

namespace arm::armctl {

// A private directory, removed when it goes out of scope.
class TempDir {
 public:
  TempDir();  // throws std::runtime_error
  ~TempDir();
  TempDir(const TempDir&) = delete;
  TempDir& operator=(const TempDir&) = delete;
  const std::filesystem::path& path() const { return path_; }

 private:
  std::filesystem::path path_;
};

// A gnuplot single-quoted string: only the quote itself needs escaping, by doubling it.
std::string quoted(const std::string& text);

// Runs gnuplot on the script (in `dir`), which writes `png`. Returns 0 and says "wrote PNG", or 1 having said why
// not (gnuplot missing, failed, or no picture).
int drawPng(const std::filesystem::path& script, const std::filesystem::path& png, const TempDir& dir);

}  // namespace arm::armctl
