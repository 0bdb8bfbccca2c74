#pragma once
// What makes standard parameters pi an arm that can exist and that the config accepts, as inequalities
// c(pi) >= 0: per link a mass above a floor, an inertia about the centre of mass >= 0 (m I_O - (m cx)^2 - (m cy)^2,
// a rotated second-order cone: I_O is about the joint), and a centre of mass with 0 <= cx <= L and |cy| <= L
// (linear in pi once multiplied by m > 0); per joint armature, viscous and Coulomb friction >= 0.
#include <string>
#include <vector>

#include "arm_math/dynamics_regressor.hpp"

namespace arm {

// Where link k's (0-based) parameter `which` (kLinkMass...) sits in pi.
constexpr int linkParameter(int link, int which) { return 4 * link + which; }

enum class BoundKind {
  LinkMass,                  // m >= a fraction of the prior's
  InertiaAboutCentreOfMass,  // >= 0
  CentreOfMassAtJoint,       // cx >= 0
  CentreOfMassAtLinkEnd,     // cx <= L
  CentreOfMassAcrossAhead,   // cy <= L
  CentreOfMassAcrossBehind,  // cy >= -L
  Armature,                  // >= 0
  Viscous,                   // >= 0
  Coulomb,                   // >= 0
};

struct BoundName {
  BoundKind kind = BoundKind::LinkMass;
  int index = 0;  // the link or the joint, 0-based
};

// "link 3's inertia about its centre of mass is at its bound 0".
std::string describeBound(const BoundName& bound);

using StandardMatrix = Eigen::Matrix<double, kStandardParameters, kStandardParameters>;

struct PhysicalBound {
  BoundName name;
  StandardParameters linear = StandardParameters::Zero();  // c = linear' pi + offset, or the cone of cone_link
  double offset = 0.0;
  int cone_link = -1;
  double scale = 1.0;  // a typical size of c, to tell a bound that is met ("active") from one that is not

  double value(const StandardParameters& pi) const;
  StandardParameters gradient(const StandardParameters& pi) const;
  void addHessian(double weight, StandardMatrix& hessian) const;  // hessian += weight * d2c/dpi2
};

// The bounds, their floors and scales from the prior (its masses must be > 0) and its link lengths.
std::vector<PhysicalBound> physicalBounds(const RigidBodyParams& prior, double min_mass_fraction);

}  // namespace arm
