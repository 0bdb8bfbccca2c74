#pragma once
// armctl's subcommands. Each returns the process exit status.
#include <array>
#include <cstdint>
#include <string>
#include <vector>

#include "arm_config/common_options.hpp"

namespace arm::armctl {

inline constexpr int kExitRejected = 1;
inline constexpr int kExitTimeout = 3;
inline constexpr int kExitReflex = 4;  // move, move-joints, run: a reflex stopped the arm (docs/safety.md)
inline constexpr int kExitNoData = 1;  // log2csv, plot: no joint state in the log

struct Options {
  CommonOptions common;
  bool json = false;
  bool rad = false;          // command-line angles in radians instead of degrees
  bool can = false;          // doctor: also check the CAN interface
  std::array<double, 3> values{};
  std::vector<double> velocity;  // dynamics: joint velocities (deg/s, rad/s with --rad); empty: zero
  std::vector<double> torque;    // dynamics: joint torques [N m]; empty: zero
  std::string elbow = "default";
  double timeout_s = 30.0;
  int count = 0;             // watch: lines to print, 0 = until Ctrl-C
  double interval_s = 0.2;   // watch: seconds between lines
  std::string action;        // bridge: arm, disarm, status, or a bring-up step (scan, errors, calibrate, set-zero)
  int bridge_joint = 0;      // bridge calibrate, set-zero, jog: the joint, 1 to 3
  double jog_by = 0.0;             // bridge jog: the angle to move the joint by (deg, rad with --rad)
  double jog_speed = 5.0;          // bridge jog: deg/s (rad/s with --rad)
  double jog_torque_limit_Nm = 0.5;
  std::string log_path;      // log2csv, plot: the LCM log to read
  std::string output_path;   // log2csv: CSV file ("" or "-": stdout); plot: PNG file ("": LOG with .png)
  std::string title;         // plot: title ("": the log's name, samples and duration)
  bool detach = false;       // move, move-joints: Ctrl-C leaves the arm moving instead of stopping it
  bool wait = false;         // stop: wait until the arm has braked to rest
  double speed_percent = 100.0;  // speed: the override, 1 to 100
  double motion_timeout_s = 5.0;  // stop, pause, resume, speed: for the controller's answer
  std::string program_path;       // run: the program file
  double run_timeout_s = 3600.0;  // run: for the program to complete
  std::string arm;                // --arm: an arm of the deployment file, for its prefix, key and config
  std::string deployment_path;    // --deployment: the file --arm reads (tools/launch.sh's)
};

int ik(const Options& options);
int fk(const Options& options);
int dynamics(const Options& options);  // the config's dynamic model at one state
int move(const Options& options);
int moveJoints(const Options& options);
// stop, pause, resume and speed: one ARM_MOTION command (motion_command_t's action) until acknowledged.
int motionCommand(const Options& options, int8_t action);
int runProgram(const Options& options);  // armctl run PROGRAM.toml
int watch(const Options& options);
int doctor(const Options& options);
int bridge(const Options& options);
int jog(const Options& options);  // armctl bridge jog
int log2csv(const Options& options);
int plot(const Options& options);
int keygen(const Options& options);  // armctl keygen FILE (output_path)

// Angle given on the command line, in radians.
double angleArg(const Options& options, double value);

}  // namespace arm::armctl
