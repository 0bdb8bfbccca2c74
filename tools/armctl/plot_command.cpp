// armctl plot: draws a recorded run with gnuplot: joint angles against their references, torques, the
// tool path in the x-y plane with the targets, and the controller's mode over time, in one PNG. A program's moves
// are marked where each starts.
#include <fmt/format.h>

#include <cmath>
#include <filesystem>
#include <fstream>
#include <stdexcept>

#include "armctl.hpp"
#include "gnuplot_png.hpp"
#include "run_log.hpp"

namespace arm::armctl {
namespace {

namespace fs = std::filesystem;

// A program's moves: a dotted line and a label in the time plots where each starts, and its number on the tool path.
struct MoveMarks {
  std::string in_time;
  std::string on_path;
};
MoveMarks moveMarks(const std::vector<MoveStart>& starts) {
  MoveMarks marks;
  int id = 100;  // gnuplot arrow and label tags of their own
  for (const MoveStart& m : starts) {
    marks.in_time += fmt::format("set arrow {} from {:.6f}, graph 0 to {:.6f}, graph 1 nohead lc rgb 'gray40' dt 3\n",
                                 id, m.t_s, m.t_s);
    marks.in_time += fmt::format("set label {} 'move {}' at {:.6f}, graph 0.98 rotate by 90 right offset 0.9,0 "
                                 "font 'Sans,9' textcolor rgb 'gray30'\n", id, m.move, m.t_s);
    marks.on_path += fmt::format("set label {} '{}' at {:.6f},{:.6f} offset 0.6,0.6 font 'Sans,10' point pt 7 ps 0.8 "
                                 "lc rgb 'gray30' textcolor rgb 'gray30'\n", id, m.move, m.tool.x, m.tool.y);
    ++id;
  }
  return marks;
}

std::string script(const fs::path& csv, const fs::path& png, const std::string& title, double reach_m,
                   const MoveMarks& marks) {
  // Columns of run_log.cpp's CSV: 1 t_s, 4-6 q, 7-9 q_ref, 10-12 torque, 13-14 tool x y, 16-17 target x y, 19 mode.
  return fmt::format(R"(set terminal pngcairo size 1600,1100 font 'Sans,11' linewidth 1.5
set output {png}
set datafile separator ','
data = {csv}
deg(r) = r * 180.0 / pi
mode_id(s) = s eq 'idle' ? 0 : s eq 'moving' ? 1 : s eq 'holding' ? 2 : s eq 'rejected' ? 3 : s eq 'fault' ? 4 : NaN
set grid
set key below horizontal
set multiplot layout 2,2 title {title} font 'Sans,14'

{moves_in_time}
set title 'Joint angles (solid) and their references q_{{ref}} (dashed)'
set xlabel 't [s]'
set ylabel 'angle [deg]'
plot data every ::1 using 1:(deg($4)) with lines lc 1 title 'q1', \
     data every ::1 using 1:(deg($7)) with lines lc 1 dt 2 title 'q1 ref', \
     data every ::1 using 1:(deg($5)) with lines lc 2 title 'q2', \
     data every ::1 using 1:(deg($8)) with lines lc 2 dt 2 title 'q2 ref', \
     data every ::1 using 1:(deg($6)) with lines lc 3 title 'q3', \
     data every ::1 using 1:(deg($9)) with lines lc 3 dt 2 title 'q3 ref'

set title 'Joint torques applied'
set ylabel 'torque [N m]'
plot data every ::1 using 1:10 with lines lc 1 title 'T1', \
     data every ::1 using 1:11 with lines lc 2 title 'T2', \
     data every ::1 using 1:12 with lines lc 3 title 'T3'

unset arrow
unset label
{moves_on_path}
set title 'Tool path in the x-y plane'
set xlabel 'x [m]'
set ylabel 'y [m]'
set size ratio -1
reach = {reach_m}
set xrange [-reach * 1.05:reach * 1.05]
set yrange [-reach * 1.05:reach * 1.05]
set object 1 circle at 0,0 size reach fillstyle empty border lc rgb 'gray50' dashtype 2
set label 1 'reach' at reach * 0.72, reach * 0.78 textcolor rgb 'gray50'
plot data every ::1 using 13:14 with lines lc 4 title 'tool path', \
     data every ::1 using 16:17 with points pt 9 ps 2.5 lc 7 title 'targets', \
     data every ::1::1 using (0):(0) with points pt 5 ps 2 lc 8 title 'base'
set size noratio
unset object 1
unset label
set autoscale xy
{moves_in_time}

set title 'Controller mode'
set xlabel 't [s]'
unset ylabel
set ytics ('idle' 0, 'moving' 1, 'holding' 2, 'rejected' 3, 'fault' 4)
set yrange [-0.5:4.5]
unset key
plot data every ::1 using 1:(mode_id(strcol(19))) with steps lc 6 lw 2

unset multiplot
)",
                     fmt::arg("png", quoted(png.string())), fmt::arg("csv", quoted(csv.string())),
                     fmt::arg("title", quoted(title)), fmt::arg("reach_m", reach_m),
                     fmt::arg("moves_in_time", marks.in_time), fmt::arg("moves_on_path", marks.on_path));
}

}  // namespace

int plot(const Options& options) {
  const SystemConfig config = resolveConfig(options.common);
  const RunLog run = readRunLogReporting(options.log_path, config);
  if (run.samples.empty()) return kExitNoData;

  fs::path png = options.output_path.empty() ? fs::path(options.log_path).replace_extension(".png")
                                             : fs::path(options.output_path);
  png = fs::absolute(png);
  const TempDir dir;
  const fs::path csv = dir.path() / "run.csv";
  {
    std::ofstream out(csv);
    writeCsv(out, run);
    if (!out) throw std::runtime_error("cannot write " + csv.string());
  }
  const double duration_s = static_cast<double>(run.samples.back().utime - run.samples.front().utime) * 1e-6;
  const std::string title = options.title.empty()
                                ? fmt::format("{}: {} joint states over {:.1f} s", fs::path(options.log_path).filename().string(),
                                              run.samples.size(), duration_s)
                                : options.title;
  const fs::path script_path = dir.path() / "plot.gp";
  const auto& g = config.geometry;
  const double reach_m = g.link_lengths_m[0] + g.link_lengths_m[1] + std::abs(g.tcp_offset_m);
  std::ofstream(script_path) << script(csv, png, title, reach_m, moveMarks(moveStarts(run)));

  return drawPng(script_path, png, dir);
}

}  // namespace arm::armctl
