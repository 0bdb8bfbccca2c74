#include "arm_identify/physical_bounds.hpp"

#include <cmath>

namespace arm {

std::string describeBound(const BoundName& bound) {
  const std::string link = "link " + std::to_string(bound.index + 1) + "'s ";
  const std::string joint = "joint " + std::to_string(bound.index + 1) + "'s ";
  switch (bound.kind) {
    case BoundKind::LinkMass: return link + "mass is at its lower bound (a small fraction of the prior's)";
    case BoundKind::InertiaAboutCentreOfMass: return link + "inertia about its centre of mass is at its bound 0";
    case BoundKind::CentreOfMassAtJoint: return link + "centre of mass is at its bound cx = 0 (on its joint)";
    case BoundKind::CentreOfMassAtLinkEnd: return link + "centre of mass is at its bound cx = L (the link's end)";
    case BoundKind::CentreOfMassAcrossAhead: return link + "centre of mass is at its bound cy = L";
    case BoundKind::CentreOfMassAcrossBehind: return link + "centre of mass is at its bound cy = -L";
    case BoundKind::Armature: return joint + "armature is at its bound 0";
    case BoundKind::Viscous: return joint + "viscous friction is at its bound 0";
    case BoundKind::Coulomb: return joint + "Coulomb friction is at its bound 0";
  }
  return "?";
}

double PhysicalBound::value(const StandardParameters& pi) const {
  if (cone_link < 0) return linear.dot(pi) + offset;
  const int k = cone_link;
  return pi[linkParameter(k, kLinkMass)] * pi[linkParameter(k, kLinkInertiaAboutJoint)] - pi[linkParameter(k, kLinkFirstMomentX)] * pi[linkParameter(k, kLinkFirstMomentX)] -
         pi[linkParameter(k, kLinkFirstMomentY)] * pi[linkParameter(k, kLinkFirstMomentY)];
}

StandardParameters PhysicalBound::gradient(const StandardParameters& pi) const {
  if (cone_link < 0) return linear;
  const int k = cone_link;
  StandardParameters g = StandardParameters::Zero();
  g[linkParameter(k, kLinkMass)] = pi[linkParameter(k, kLinkInertiaAboutJoint)];
  g[linkParameter(k, kLinkInertiaAboutJoint)] = pi[linkParameter(k, kLinkMass)];
  g[linkParameter(k, kLinkFirstMomentX)] = -2.0 * pi[linkParameter(k, kLinkFirstMomentX)];
  g[linkParameter(k, kLinkFirstMomentY)] = -2.0 * pi[linkParameter(k, kLinkFirstMomentY)];
  return g;
}

void PhysicalBound::addHessian(double weight, StandardMatrix& hessian) const {
  if (cone_link < 0) return;
  const int k = cone_link, m = linkParameter(k, kLinkMass), i = linkParameter(k, kLinkInertiaAboutJoint);
  hessian(m, i) += weight;
  hessian(i, m) += weight;
  hessian(linkParameter(k, kLinkFirstMomentX), linkParameter(k, kLinkFirstMomentX)) -= 2.0 * weight;
  hessian(linkParameter(k, kLinkFirstMomentY), linkParameter(k, kLinkFirstMomentY)) -= 2.0 * weight;
}

std::vector<PhysicalBound> physicalBounds(const RigidBodyParams& prior, double min_mass_fraction) {
  std::vector<PhysicalBound> bounds;
  auto linear = [&bounds](BoundKind kind, int index, double scale) -> PhysicalBound& {
    PhysicalBound b;
    b.name = {kind, index};
    b.scale = scale;
    bounds.push_back(b);
    return bounds.back();
  };
  for (int k = 0; k < kNumJoints; ++k) {
    const double m = prior.links[static_cast<size_t>(k)].mass_kg, length = prior.link_lengths_m[static_cast<size_t>(k)];
    const int mass = linkParameter(k, kLinkMass), hx = linkParameter(k, kLinkFirstMomentX), hy = linkParameter(k, kLinkFirstMomentY);
    PhysicalBound& floor = linear(BoundKind::LinkMass, k, m);
    floor.linear[mass] = 1.0;
    floor.offset = -min_mass_fraction * m;
    linear(BoundKind::InertiaAboutCentreOfMass, k, m * m * length * length).cone_link = k;
    linear(BoundKind::CentreOfMassAtJoint, k, m * length).linear[hx] = 1.0;
    PhysicalBound& end = linear(BoundKind::CentreOfMassAtLinkEnd, k, m * length);  // L m - m cx
    end.linear[mass] = length;
    end.linear[hx] = -1.0;
    PhysicalBound& ahead = linear(BoundKind::CentreOfMassAcrossAhead, k, m * length);  // L m - m cy
    ahead.linear[mass] = length;
    ahead.linear[hy] = -1.0;
    PhysicalBound& behind = linear(BoundKind::CentreOfMassAcrossBehind, k, m * length);  // L m + m cy
    behind.linear[mass] = length;
    behind.linear[hy] = 1.0;
  }
  // Friction and armature: on the scale of the arm's inertia and of its gravity torque at 1 rad/s.
  double inertia = 0.0, moment = 0.0;
  for (int k = 0; k < kNumJoints; ++k) {
    const double m = prior.links[static_cast<size_t>(k)].mass_kg, length = prior.link_lengths_m[static_cast<size_t>(k)];
    inertia += m * length * length;
    moment += m * length;
  }
  const double torque = moment * std::max(prior.gravity_m_s2, 1.0);
  for (int j = 0; j < kNumJoints; ++j) {
    linear(BoundKind::Armature, j, inertia).linear[kArmature + j] = 1.0;
    linear(BoundKind::Viscous, j, torque).linear[kViscous + j] = 1.0;
    linear(BoundKind::Coulomb, j, torque).linear[kCoulomb + j] = 1.0;
  }
  return bounds;
}

}  // namespace arm
