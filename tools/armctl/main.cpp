// armctl: the operator's tool. Moves the arm, prints kinematics, and watches the live system.
#include <arm/motion_command_t.hpp>

#include "armctl.hpp"
#include "bench_command.hpp"
#include "identify_command.hpp"
#include "deployment_arm.hpp"
#include "arm_config/process_cli.hpp"
#include "arm_loop/logging.hpp"

namespace {

CLI::App* addTriple(CLI::App& parent, const char* name, const char* help, arm::armctl::Options& o,
                    const char* a, const char* b, const char* c) {
  CLI::App* sub = parent.add_subcommand(name, help);
  sub->add_option(a, o.values[0])->required();
  sub->add_option(b, o.values[1])->required();
  sub->add_option(c, o.values[2])->required();
  return sub;
}

}  // namespace

int main(int argc, char** argv) {
  CLI::App app{"armctl: the operator's tool for lcm-arm.\n"
               "Angles on the command line are in DEGREES unless --rad is given; lengths are in metres.\n"
               "JSON output (--json) is always in radians and metres.", "armctl"};
  arm::armctl::Options o;
  arm::addCommonOptions(app, o.common);
  app.add_flag("--rad", o.rad, "Read angles on the command line as radians (default: degrees)");
  app.add_option("--arm", o.arm, "An arm of the deployment file ([arms.NAME]): its channel prefix, key file and "
                 "config, and the deployment's LCM URL; flags given here win");
  app.add_option("--deployment", o.deployment_path, "The deployment file --arm reads (default: $ARM_DEPLOYMENT)")
      ->envname("ARM_DEPLOYMENT");
  app.require_subcommand(1);
  app.fallthrough();  // common flags may follow the subcommand

  auto* move = addTriple(app, "move", "Move the tool to a pose (x y alpha) through IK; exit 0 when reached, "
                         "1 when rejected, 3 on timeout, 4 when a reflex stops the arm", o, "X", "Y", "ALPHA");
  move->add_option("--elbow", o.elbow, "Elbow solution")->check(CLI::IsMember({"default", "up", "down", "nearest"}));
  move->add_option("--timeout", o.timeout_s, "Seconds to wait for the target to be reached")->check(CLI::PositiveNumber);
  move->add_flag("--detach", o.detach, "Ctrl-C leaves the arm moving (default: Ctrl-C stops it)");

  auto* move_joints = addTriple(app, "move-joints", "Move to joint angles (q1 q2 q3); exit 0 when reached, "
                                "1 when rejected, 3 on timeout, 4 when a reflex stops the arm", o, "Q1", "Q2", "Q3");
  move_joints->add_option("--timeout", o.timeout_s, "Seconds to wait")->check(CLI::PositiveNumber);
  move_joints->add_flag("--detach", o.detach, "Ctrl-C leaves the arm moving (default: Ctrl-C stops it)");

  auto* run = app.add_subcommand("run", "Run a program of moves (a TOML file: docs/programs.md) in the controller; "
                                 "print each move as it starts; exit 0 when it completes, 1 when rejected or stopped, 3 "
                                 "on timeout, 4 when a reflex stops the arm. Angles in the file are degrees unless it says angles = \"rad\"");
  run->add_option("PROGRAM", o.program_path, "Program file")->required()->check(CLI::ExistingFile);
  run->add_option("--timeout", o.run_timeout_s, "Seconds to wait for the program to complete (default 3600)")
      ->check(CLI::PositiveNumber);
  run->add_flag("--detach", o.detach, "Ctrl-C leaves the program running (default: Ctrl-C stops the arm)");

  // The operator's layer: ARM_MOTION, acknowledged in the controller's status.
  auto* stop = app.add_subcommand("stop", "Controlled stop: the arm brakes along its path, holds there, and the "
                                  "target is dropped; exit 0 when the controller took it, 3 if none answered");
  stop->add_flag("--wait", o.wait, "Also wait until the arm has braked to rest");
  auto* pause = app.add_subcommand("pause", "Brake along the path and keep the target; 'armctl resume' plays on");
  auto* resume = app.add_subcommand("resume", "Play on along the same path after a pause");
  auto* speed = app.add_subcommand("speed", "Speed override in percent (1 to 100) of the active move and every later "
                                   "one; it ramps in, without a jump; exit 1 if refused");
  speed->add_option("PERCENT", o.speed_percent, "1 to 100")->required()->check(CLI::Range(1.0, 100.0));
  auto* recover = app.add_subcommand("recover", "After a reflex (docs/safety.md): take targets again, holding where "
                                     "the arm is; exit 1 if refused (the arm still moving, or still in contact)");
  for (CLI::App* sub : {stop, pause, resume, speed, recover}) {
    sub->add_option("--timeout", o.motion_timeout_s, "Seconds to wait for the controller's answer (default 5)")
        ->check(CLI::PositiveNumber);
  }

  auto* ik = addTriple(app, "ik", "Inverse kinematics of a pose (x y alpha): both elbow solutions, or why there is none",
                       o, "X", "Y", "ALPHA");
  ik->add_flag("--json", o.json, "JSON output (radians)");
  auto* fk = addTriple(app, "fk", "Direct kinematics of joint angles (q1 q2 q3): the tool pose and joint positions",
                       o, "Q1", "Q2", "Q3");
  fk->add_flag("--json", o.json, "JSON output (radians)");
  auto* dynamics = addTriple(app, "dynamics", "The config's dynamic model at joint angles (q1 q2 q3): M(q), "
                             "C(q, w) w, g(q), friction and the acceleration under --torque", o, "Q1", "Q2", "Q3");
  dynamics->add_option("--velocity", o.velocity, "Joint velocities W1 W2 W3 (deg/s, rad/s with --rad; default 0)")
      ->expected(3);
  dynamics->add_option("--torque", o.torque, "Joint torques T1 T2 T3 in N m (default 0)")->expected(3);
  dynamics->add_flag("--json", o.json, "JSON output (SI: rad, rad/s, N m)");

  auto* watch = app.add_subcommand("watch", "Print live state and status, a line at a time");
  watch->add_option("--count", o.count, "Stop after this many lines (default: until Ctrl-C)")->check(CLI::NonNegativeNumber);
  watch->add_option("--interval", o.interval_s, "Seconds between lines (0.01 to 3600)")->check(CLI::Range(0.01, 3600.0));

  auto* doctor = app.add_subcommand("doctor", "Check this machine before a run (multicast route, buffers, an LCM "
                                    "self test, CAN, real-time limits); exit 1 if anything fails");
  doctor->add_flag("--json", o.json, "JSON output");
  doctor->add_flag("--can", o.can, "Also check the CAN interface (can.interface) for arm-bridge or arm-plant --can");

  auto* bridge = app.add_subcommand("bridge", "arm-bridge: 'arm' clears errors and re-arms every axis, 'disarm' "
                                    "sends every axis to IDLE, 'status' prints the bridge's status; exit 1 on fault. "
                                    "Bring-up steps, refused while armed: 'scan' lists the nodes on the bus, 'errors' "
                                    "reads each axis's errors, 'calibrate JOINT' runs ODrive's full calibration, "
                                    "'set-zero JOINT' sets an MIT joint's zero at its present position, 'jog JOINT "
                                    "--by ANGLE' arms the bridge, moves one joint slowly under a small torque limit "
                                    "with the others held, then disarms it (support the arm: it is unpowered then)");
  bridge->add_option("ACTION", o.action, "arm, disarm, status, scan, errors, calibrate, set-zero or jog")
      ->required()
      ->check(CLI::IsMember({"arm", "disarm", "status", "scan", "errors", "calibrate", "set-zero", "jog"}));
  bridge->add_option("JOINT", o.bridge_joint, "calibrate, set-zero, jog: the joint, 1 to 3")->check(CLI::Range(1, 3));
  bridge->add_option("--by", o.jog_by, "jog: the angle to move the joint by, in degrees (radians with --rad)");
  bridge->add_option("--speed", o.jog_speed, "jog: its speed, deg/s (rad/s with --rad); default 5 deg/s")
      ->check(CLI::PositiveNumber);
  bridge->add_option("--torque-limit", o.jog_torque_limit_Nm, "jog: the jogged joint's torque limit [N m]; default 0.5")
      ->check(CLI::PositiveNumber);
  bridge->add_flag("--rad", o.rad, "jog: --by and --speed in radians");
  bridge->add_flag("--json", o.json, "JSON output (status)");
  arm::armctl::BenchOptions bench;
  arm::armctl::addBenchCommands(app, bench);
  arm::armctl::IdentifyOptions identify;
  arm::armctl::addIdentifyCommand(app, identify);

  auto* log2csv = app.add_subcommand("log2csv", "Export an LCM log (lcm-logger) as CSV: one row per joint state, "
                                     "with the controller's q_ref, target and mode (docs/recording.md: columns)");
  log2csv->add_option("LOG", o.log_path, "LCM log file")->required()->check(CLI::ExistingFile);
  log2csv->add_option("-o,--output", o.output_path, "CSV file (default: stdout)");
  auto* plot = app.add_subcommand("plot", "Draw an LCM log as a PNG with gnuplot: joint angles and references, "
                                  "torques, the tool path with the targets, the controller's mode");
  plot->add_option("LOG", o.log_path, "LCM log file")->required()->check(CLI::ExistingFile);
  plot->add_option("-o,--output", o.output_path, "PNG file (default: LOG with the extension .png)");
  plot->add_option("--title", o.title, "Title of the picture");

  auto* keygen = app.add_subcommand("keygen", "Write a new random key for [security] key_file (32 bytes, mode 0600); "
                                    "never over an existing file");
  keygen->add_option("FILE", o.output_path, "The key file to create")->required();

  return arm::runProcess(app, argc, argv, [&] {
    arm::setupLogging("armctl", o.common.log_level);
    if (!o.arm.empty()) {
      if (o.deployment_path.empty()) {
        throw arm::ConfigError("--arm " + o.arm + ": name the deployment file with --deployment FILE (or ARM_DEPLOYMENT)");
      }
      arm::armctl::applyDeploymentArm(o.deployment_path, o.arm, o.common);
    }
    if (*keygen) return arm::armctl::keygen(o);
    if (*move) return arm::armctl::move(o);
    if (*move_joints) return arm::armctl::moveJoints(o);
    if (*run) return arm::armctl::runProgram(o);
    if (*stop) return arm::armctl::motionCommand(o, arm::motion_command_t::STOP);
    if (*pause) return arm::armctl::motionCommand(o, arm::motion_command_t::PAUSE);
    if (*resume) return arm::armctl::motionCommand(o, arm::motion_command_t::RESUME);
    if (*speed) return arm::armctl::motionCommand(o, arm::motion_command_t::SET_SPEED);
    if (*recover) return arm::armctl::motionCommand(o, arm::motion_command_t::RECOVER);
    if (*ik) return arm::armctl::ik(o);
    if (*fk) return arm::armctl::fk(o);
    if (*dynamics) return arm::armctl::dynamics(o);
    if (*doctor) return arm::armctl::doctor(o);
    if (*bridge) return o.action == "jog" ? arm::armctl::jog(o) : arm::armctl::bridge(o);
    if (*log2csv) return arm::armctl::log2csv(o);
    if (*plot) return arm::armctl::plot(o);
    if (const auto status = arm::armctl::runBenchCommands(o, bench)) return *status;
    if (const auto status = arm::armctl::runIdentifyCommand(o, identify)) return *status;
    return arm::armctl::watch(o);
  });
}
