#include "identify_plot.hpp"

#include <fmt/format.h>

#include <filesystem>
#include <fstream>
#include <stdexcept>

#include "gnuplot_png.hpp"

namespace arm::armctl {

int plotTorqueComparison(const TorqueComparison& c, const std::string& png_path, const std::string& title) {
  namespace fs = std::filesystem;
  const fs::path png = fs::absolute(png_path);
  const TempDir dir;
  const fs::path csv = dir.path() / "torque.csv";
  {
    std::ofstream out(csv);
    for (size_t k = 0; k < c.t_s.size(); ++k) {
      const JointVector& m = c.measured_Nm[k];
      const JointVector& p = c.predicted_Nm[k];
      out << fmt::format("{:.6f},{},{},{},{},{},{}\n", c.t_s[k] - c.t_s.front(), m[0], m[1], m[2], p[0], p[1], p[2]);
    }
    if (!out) throw std::runtime_error("cannot write " + csv.string());
  }
  std::string plots;
  for (int j = 0; j < 3; ++j) {
    plots += fmt::format(
        "set title 'joint {}: RMS {:.3g} N m, NRMS {:.2f} %'\n"
        "plot data using 1:{} with lines lc 1 lw 1.5 title 'measured', data using 1:{} with lines lc 2 lw 1 dt 2 "
        "title 'identified model'\n",
        j + 1, c.rms_Nm[j], c.nrms[j] * 100.0, j + 2, j + 5);
  }
  const fs::path script = dir.path() / "identify.gp";
  std::ofstream(script) << fmt::format(
      "set terminal pngcairo size 1200,1000 font 'Sans,10'\nset output {png}\nset datafile separator ','\n"
      "data = {csv}\nset multiplot layout 3,1 title {title}\nset grid\nset xlabel 't [s]'\nset ylabel 'torque [N m]'\n"
      "set key top right\n{plots}unset multiplot\n",
      fmt::arg("png", quoted(png.string())), fmt::arg("csv", quoted(csv.string())), fmt::arg("title", quoted(title)),
      fmt::arg("plots", plots));
  return drawPng(script, png, dir);
}

}  // namespace arm::armctl
