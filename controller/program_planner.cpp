#include "program_planner.hpp"

#include <algorithm>
#include <cmath>
#include <cstdio>
#include <optional>

#include "arm_math/angles.hpp"

namespace arm {
namespace {

// Within this |q2| of the stretched arm both elbow branches start from the current configuration.
constexpr double kBranchTolerance_rad = 0.05;
// A sampled path whose joint angles jump more than this between samples passes through a singularity (the wrist
// over the base) and is refused.
constexpr double kMaxJointStepPerSample_rad = 0.5;
constexpr int kBlendPartCheckSamples = 16;

std::string format(const char* fmt, double a, double b = 0.0, double c = 0.0, double d = 0.0) {
  char text[256];
  std::snprintf(text, sizeof text, fmt, a, b, c, d);
  return text;
}

std::string describeLimitViolation(const JointLimits& limits, const JointVector& q, int joint) {
  return format("joint %.0f at %.4f rad is outside its limits [%.4f, %.4f] rad", joint + 1, q[joint],
                limits.min_rad[joint], limits.max_rad[joint]);
}

class Planner {
 public:
  Planner(const MotionControllerConfig& config, ProgramPlan& plan, std::string& reason)
      : config_(config), plan_(plan), reason_(reason) {}

  bool plan(const ProgramMove* moves, int count, const JointVector& q_start);

 private:
  bool fail(std::string why) {
    reason_ = (count_ > 1 ? "move " + std::to_string(move_ + 1) + ": " : std::string()) + why;
    return false;
  }
  bool planJoint(const ProgramMove& m, PlannedPiece& piece, PlannedMove& out);
  bool planPose(const ProgramMove& m, PlannedPiece& piece, PlannedMove& out);
  bool planArc(const ProgramMove& m, PlannedPiece& piece, PlannedMove& out);
  // Walks a pose piece in `samples` steps from q_ (left at its end): reach, limits and singularities.
  bool walkPose(const PathPiece& piece, Elbow elbow, int samples, const char* what);
  bool checkJointPiece(const PathPiece& piece, int samples);
  PieceRun runOf(const ProgramMove& m, int tag) const;

  const MotionControllerConfig& config_;
  ProgramPlan& plan_;
  std::string& reason_;
  int count_ = 0;
  int move_ = 0;
  JointVector q_ = JointVector::Zero();  // the arm at the end of the moves planned so far
};

PieceRun Planner::runOf(const ProgramMove& m, int tag) const {
  PieceRun run;
  run.limits = tag == kTagJoint ? config_.motion.joint_trajectory : config_.motion.pose_trajectory;
  run.limits.max_velocity *= m.speed;
  run.tag = tag;
  run.move = move_;
  run.dwell_after_s = m.dwell_s;
  return run;
}

bool Planner::walkPose(const PathPiece& piece, Elbow elbow, int samples, const char* what) {
  JointVector previous = q_;
  for (int i = 1; i <= samples; ++i) {
    const double fraction = static_cast<double>(i) / samples;
    const Pose2d point = Pose2d::fromVector(piece.point(piece.length() * fraction));
    JointVector q;
    if (!solveNear(config_.geometry, point, elbow, previous, q)) {
      const IkResult ik = inverseKinematics(config_.geometry, point, previous[0]);
      return fail(std::string("the ") + what +
                  format(" leaves the workspace at %.0f%% of the way (x %.4f, y %.4f): ", 100.0 * fraction, point.x,
                         point.y) +
                  describe(config_.geometry, ik));
    }
    if (const auto joint = config_.limits.firstViolation(q)) {
      return fail(std::string("the ") + what + format(" crosses a joint limit at %.0f%% of the way: ", 100.0 * fraction) +
                  describeLimitViolation(config_.limits, q, *joint));
    }
    if (i > 1 && (q - previous).cwiseAbs().maxCoeff() > kMaxJointStepPerSample_rad) {
      return fail(std::string("the ") + what +
                  format(" passes through a singularity at %.0f%% of the way (x %.4f, y %.4f): the joint angles would jump",
                         100.0 * fraction, point.x, point.y));
    }
    previous = q;
  }
  q_ = previous;
  return true;
}

bool Planner::checkJointPiece(const PathPiece& piece, int samples) {
  for (int i = 0; i <= samples; ++i) {
    const JointVector q = piece.point(piece.length() * i / samples);
    if (const auto joint = config_.limits.firstViolation(q)) {
      return fail("the joint-space path crosses a joint limit: " + describeLimitViolation(config_.limits, q, *joint));
    }
  }
  q_ = piece.end();
  return true;
}

bool Planner::planJoint(const ProgramMove& m, PlannedPiece& piece, PlannedMove& out) {
  const JointVector target = m.target;
  if (!target.allFinite()) return fail("joint target is not finite (NaN or Inf)");
  if (const auto joint = config_.limits.firstViolation(target)) {
    return fail("joint target outside the limits: " + describeLimitViolation(config_.limits, target, *joint));
  }
  piece = {PathPiece::line(q_, target), runOf(m, kTagJoint), m.blend_radius};
  out = {false, forwardKinematics(config_.geometry, target), target, elbowOf(target), PathSpace::Joint};
  q_ = target;
  return true;
}

bool Planner::planPose(const ProgramMove& m, PlannedPiece& piece, PlannedMove& out) {
  const Pose2d from = forwardKinematics(config_.geometry, q_);
  const Pose2d pose_in = Pose2d::fromVector(m.target);
  const IkResult ik = inverseKinematics(config_.geometry, pose_in, q_[0]);
  if (!ik.ok()) return fail(describe(config_.geometry, ik));
  // The same orientation, taken the short way round from where the tool points at the start of the move.
  const Pose2d pose{pose_in.x, pose_in.y, unwrapNear(pose_in.alpha, from.alpha)};

  ElbowChoice choice = m.elbow == ElbowChoice::Default ? config_.motion.default_elbow : m.elbow;
  Elbow elbow = choice == ElbowChoice::Down ? Elbow::Down : Elbow::Up;
  // Each branch's end configuration, fitted into the joint limits as close to the arm as possible.
  std::optional<JointVector> fitted[2];
  for (const Elbow e : {Elbow::Up, Elbow::Down}) fitted[e == Elbow::Up ? 0 : 1] = config_.limits.fitIntoLimits(ik.solution(e).q, q_);
  if (choice == ElbowChoice::Nearest) {
    if (!fitted[0] && !fitted[1]) {
      const JointVector& up = ik.solution(Elbow::Up).q;
      return fail("both IK solutions are outside the joint limits: elbow up needs " +
                  describeLimitViolation(config_.limits, up, *config_.limits.firstViolation(up)));
    }
    const double up = fitted[0] ? (*fitted[0] - q_).norm() : INFINITY;
    const double down = fitted[1] ? (*fitted[1] - q_).norm() : INFINITY;
    elbow = up <= down ? Elbow::Up : Elbow::Down;
  }
  const int index = elbow == Elbow::Up ? 0 : 1;
  if (!fitted[index]) {
    const JointVector& q = ik.solution(elbow).q;
    return fail(std::string("the elbow-") + toString(elbow) + " IK solution is outside the joint limits: " +
                describeLimitViolation(config_.limits, q, config_.limits.firstViolation(q).value_or(0)));
  }
  const bool same_branch = std::abs(q_[1]) < kBranchTolerance_rad || elbowOf(q_) == elbow;
  if (!same_branch) {
    // A line in the task space cannot change the elbow without passing the stretched singularity. Its corners stop:
    // the move's blend radius is in metres, and this is a line in joint space.
    const JointVector goal = *fitted[index];
    piece = {PathPiece::line(q_, goal), runOf(m, kTagJoint), 0.0};
    out = {true, pose, goal, elbow, PathSpace::Joint};
    q_ = goal;
    return true;
  }
  const int tag = elbow == Elbow::Up ? kTagPoseElbowUp : kTagPoseElbowDown;
  piece = {PathPiece::line(from.asVector(), pose.asVector()), runOf(m, tag), m.blend_radius};
  if (!walkPose(piece.piece, elbow, config_.motion.path_check_samples, "straight line to the target")) return false;
  out = {true, pose, q_, elbow, PathSpace::Pose};
  return true;
}

bool Planner::planArc(const ProgramMove& m, PlannedPiece& piece, PlannedMove& out) {
  const Pose2d from = forwardKinematics(config_.geometry, q_);
  const Pose2d pose{m.target[0], m.target[1], unwrapNear(m.target[2], from.alpha)};
  const auto arc = PathPiece::arc(from.asVector(), m.via, pose.asVector());
  if (!arc) {
    return fail(format("no circle passes through the start (x %.4f, y %.4f), the via point and the target: they are "
                       "on one line, or two of them coincide",
                       from.x, from.y));
  }
  // An arc stays on the branch the arm is on: near the stretched arm, the one asked for.
  Elbow elbow = elbowOf(q_);
  if (std::abs(q_[1]) < kBranchTolerance_rad) {
    const ElbowChoice choice = m.elbow == ElbowChoice::Default ? config_.motion.default_elbow : m.elbow;
    elbow = choice == ElbowChoice::Down ? Elbow::Down : Elbow::Up;
  } else if ((m.elbow == ElbowChoice::Up && elbow != Elbow::Up) || (m.elbow == ElbowChoice::Down && elbow != Elbow::Down)) {
    return fail(std::string("an arc cannot change the elbow: the arm is elbow ") + toString(elbow) +
                "; change it with a move before the arc");
  }
  const int tag = elbow == Elbow::Up ? kTagPoseElbowUp : kTagPoseElbowDown;
  piece = {*arc, runOf(m, tag), m.blend_radius};
  if (!walkPose(piece.piece, elbow, 2 * config_.motion.path_check_samples, "arc to the target")) return false;
  out = {true, pose, q_, elbow, PathSpace::Pose};
  return true;
}

bool Planner::plan(const ProgramMove* moves, int count, const JointVector& q_start) {
  count_ = count;
  plan_.count = 0;
  if (count < 1 || count > kMaxProgramMoves) {
    return fail("a program has 1 to " + std::to_string(kMaxProgramMoves) + " moves, not " + std::to_string(count));
  }
  std::array<PlannedPiece, kMaxProgramMoves> pieces;
  q_ = q_start;
  for (move_ = 0; move_ < count; ++move_) {
    const ProgramMove& m = moves[move_];
    if (!(m.speed > 0.0 && m.speed <= 1.0)) return fail(format("speed %.4g is outside (0, 1]", m.speed));
    if (!(m.blend_radius >= 0.0 && m.blend_radius <= 1.0)) {
      return fail(format("blend radius %.4g is outside [0, 1]", m.blend_radius));
    }
    if (!(m.dwell_s >= 0.0 && m.dwell_s <= 3600.0)) return fail(format("dwell %.4g s is outside [0, 3600] s", m.dwell_s));
    if (!m.target.allFinite() || !m.via.allFinite()) return fail("a coordinate is not finite (NaN or Inf)");
    PlannedPiece& piece = pieces[static_cast<size_t>(move_)];
    PlannedMove& out = plan_.moves[static_cast<size_t>(move_)];
    const bool ok = m.kind == ProgramMove::Kind::Joint ? planJoint(m, piece, out)
                    : m.kind == ProgramMove::Kind::Arc ? planArc(m, piece, out)
                                                       : planPose(m, piece, out);
    if (!ok) return false;
  }
  pieces[static_cast<size_t>(count - 1)].blend_radius = 0.0;  // the program ends at rest on its last target
  if (!buildPath(pieces.data(), count, plan_.path)) {
    move_ = count - 1;
    return fail("the program has more pieces than a path can hold");
  }
  // The blends are new pieces, each within its radius of a corner whose configuration is known: walk each from there.
  for (int i = 0; i < plan_.path.pieceCount(); ++i) {
    const PathPiece& p = plan_.path.piece(i);
    if (p.kind() != PathPiece::Kind::Blend) continue;
    const PieceRun& run = plan_.path.run(i);
    move_ = run.move;
    q_ = plan_.moves[static_cast<size_t>(run.move - 1)].q_end;  // the corner this blend rounds
    if (run.tag != kTagJoint) {
      JointVector q;
      if (!solveNear(config_.geometry, Pose2d::fromVector(p.start()), elbowOfTag(run.tag), q_, q)) {
        return fail("the blend into this move leaves the workspace");
      }
      q_ = q;
    }
    const bool ok = run.tag == kTagJoint ? checkJointPiece(p, kBlendPartCheckSamples)
                                         : walkPose(p, elbowOfTag(run.tag), kBlendPartCheckSamples, "blend into this move");
    if (!ok) return false;
  }
  plan_.count = count;
  return true;
}

}  // namespace

bool planProgram(const MotionControllerConfig& config, const ProgramMove* moves, int count, const JointVector& q_start,
                 ProgramPlan& plan, std::string& reason) {
  return Planner(config, plan, reason).plan(moves, count, q_start);
}

std::string describeMove(const ProgramMove& move, const PlannedMove& planned) {
  if (move.kind == ProgramMove::Kind::Joint) return "straight line in joint space";
  if (planned.space == PathSpace::Joint) return std::string("elbow change to ") + toString(planned.elbow) + ": moving in joint space";
  if (move.kind == ProgramMove::Kind::Arc) return std::string("arc in (x, y, alpha), elbow ") + toString(planned.elbow);
  return std::string("straight line in (x, y, alpha), elbow ") + toString(planned.elbow);
}

}  // namespace arm
