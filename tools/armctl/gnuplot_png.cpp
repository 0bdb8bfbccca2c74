#include "gnuplot_png.hpp"

#include <chrono>
#include <cstdlib>
#include <fstream>
#include <iostream>
#include <optional>
#include <sstream>
#include <stdexcept>
#include <system_error>

#include "arm_subprocess/run_command.hpp"

namespace arm::armctl {
namespace {

namespace fs = std::filesystem;

// gnuplot's exit status (-1 when it hung and was killed), or nothing when gnuplot is not installed.
std::optional<int> runGnuplot(const fs::path& script_path, const fs::path& log) {
  constexpr auto kTimeout = std::chrono::minutes(2);  // a plot of a long run takes seconds
  try {
    return runCommand({"gnuplot", script_path.string()}, kTimeout, log.string()).exit_status;
  } catch (const std::system_error& e) {
    if (e.code() == std::errc::no_such_file_or_directory) return std::nullopt;
    throw;
  }
}

std::string readText(const fs::path& path) {
  std::ifstream in(path);
  std::stringstream text;
  text << in.rdbuf();
  return text.str();
}

}  // namespace

TempDir::TempDir() {
  const char* tmp = std::getenv("TMPDIR");
  std::string pattern = std::string(tmp != nullptr && *tmp != '\0' ? tmp : "/tmp") + "/armctl-plot-XXXXXX";
  if (mkdtemp(pattern.data()) == nullptr) throw std::runtime_error("cannot create a temporary directory: " + pattern);
  path_ = pattern;
}

TempDir::~TempDir() {
  std::error_code ignored;  // best effort: a left-over temp dir is no reason to fail the plot
  fs::remove_all(path_, ignored);
}

std::string quoted(const std::string& text) {
  std::string out = "'";
  for (const char c : text) out += c == '\'' ? std::string("''") : std::string(1, c);
  return out + "'";
}

int drawPng(const fs::path& script, const fs::path& png, const TempDir& dir) {
  std::error_code ec;
  fs::remove(png, ec);  // so that a stale picture never passes for this one
  const auto status = runGnuplot(script, dir.path() / "gnuplot.log");
  if (!status) {
    std::cerr << "armctl: gnuplot not found: install Debian's gnuplot-nox (tools/deps.sh does)\n";
    return 1;
  }
  if (*status != 0 || !fs::exists(png, ec) || fs::file_size(png, ec) == 0) {
    std::cerr << "armctl: gnuplot failed (status " << *status << "):\n" << readText(dir.path() / "gnuplot.log");
    return 1;
  }
  std::cout << "wrote " << png.string() << "\n";
  return 0;
}

}  // namespace arm::armctl
