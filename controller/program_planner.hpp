#pragma once
// Plans moves into one timed path before any of it runs: a single target is a program of one move. Each move is
// a straight line in (x, y, alpha), a joint-space line, or an arc through a via point; a pose move that changes
// the elbow moves in joint space. The whole path, blends included, is checked against reach, the joint limits and
// the singularities; a program with one bad move is refused whole, naming the move and the reason.
#include <Eigen/Core>

#include <array>
#include <string>

#include "arm_math/composite_path.hpp"
#include "arm_math/kinematics.hpp"
#include "arm_math/motion_settings.hpp"

namespace arm {

inline constexpr int kMaxProgramMoves = 32;

// The path's pieces are tagged with their space; a pose piece with the elbow branch it is solved on.
enum class PathSpace { Pose, Joint };
inline constexpr int kTagPoseElbowUp = 0;
inline constexpr int kTagPoseElbowDown = 1;
inline constexpr int kTagJoint = 2;
inline PathSpace spaceOfTag(int tag) { return tag == kTagJoint ? PathSpace::Joint : PathSpace::Pose; }
inline Elbow elbowOfTag(int tag) { return tag == kTagPoseElbowDown ? Elbow::Down : Elbow::Up; }

struct ProgramMove {
  enum class Kind { Pose, Joint, Arc };
  Kind kind = Kind::Pose;
  Eigen::Vector3d target = Eigen::Vector3d::Zero();  // (x, y, alpha) or joint angles
  Eigen::Vector2d via = Eigen::Vector2d::Zero();     // an arc's: a point in x-y the tool passes through
  ElbowChoice elbow = ElbowChoice::Default;
  double speed = 1.0;         // a share, (0, 1], of the trajectory's max velocity
  double blend_radius = 0.0;  // of the corner at its end: m in (x, y, alpha), rad in joint space; 0 stops there
  double dwell_s = 0.0;       // at rest at its end
};

// A move as planned: where it ends, for the status while it runs.
struct PlannedMove {
  bool pose = true;  // a pose target (else joints)
  Pose2d pose_target;
  JointVector q_end = JointVector::Zero();
  Elbow elbow = Elbow::Up;
  PathSpace space = PathSpace::Pose;  // a pose move changing the elbow runs in joint space
};

struct ProgramPlan {
  CompositePath path;
  std::array<PlannedMove, kMaxProgramMoves> moves{};
  int count = 0;
};

// Plans moves[0, count) from the arm at q_start into `plan`. Returns false with the reason; for more than one move the
// reason starts with "move N: " (counted from 1). Allocates only for the reason.
bool planProgram(const MotionControllerConfig& config, const ProgramMove* moves, int count, const JointVector& q_start,
                 ProgramPlan& plan, std::string& reason);

// What the plan of one move does, in words: "straight line in (x, y, alpha), elbow up", for instance.
std::string describeMove(const ProgramMove& move, const PlannedMove& planned);

}  // namespace arm
