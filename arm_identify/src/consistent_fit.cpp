#include "arm_identify/consistent_fit.hpp"

#include <Eigen/Cholesky>
#include <Eigen/SVD>

#include <algorithm>
#include <cmath>
#include <limits>

namespace arm {

namespace {

constexpr int kNullSpace = kStandardParameters - kBaseParameters;

using Information = Eigen::Matrix<double, kBaseParameters, kStandardParameters>;
using NullSpace = Eigen::Matrix<double, kStandardParameters, kNullSpace>;

// f(pi) = scale ||data pi - target||^2 + weight ||null' (pi - prior)||^2, the data term of beta scaled to 1,
// kept as residuals (not expanded into a quadratic) so that f near its minimum keeps its digits; and the
// bounds' log barrier.
struct BarrierProblem {
  Information data;
  BaseParameters target;
  NullSpace null;
  StandardParameters prior;
  double weight = 0.0, scale = 1.0;
  StandardMatrix hessian;  // of f
  std::vector<PhysicalBound> bounds;

  double objective(const StandardParameters& pi) const {
    return scale * (data * pi - target).squaredNorm() + weight * (null.transpose() * (pi - prior)).squaredNorm();
  }
  StandardParameters objectiveGradient(const StandardParameters& pi) const {
    return 2.0 * (scale * data.transpose() * (data * pi - target) + weight * null * (null.transpose() * (pi - prior)));
  }
  // t f(pi) - sum log c_i(pi), or +inf outside the bounds.
  double barrier(const StandardParameters& pi, double t) const {
    double sum = t * objective(pi);
    for (const PhysicalBound& b : bounds) {
      const double c = b.value(pi);
      if (!(c > 0.0)) return std::numeric_limits<double>::infinity();
      sum -= std::log(c);
    }
    return sum;
  }
  // One Newton step on the barrier; returns its decrement squared.
  double newtonStep(StandardParameters& pi, double t) const {
    StandardParameters g = t * objectiveGradient(pi);
    StandardMatrix h = t * hessian;
    for (const PhysicalBound& b : bounds) {
      const double c = b.value(pi);
      const StandardParameters dc = b.gradient(pi);
      g -= dc / c;
      h += dc * dc.transpose() / (c * c);
      b.addHessian(-1.0 / c, h);
    }
    // Jacobi scaling: the unknowns span kg to kg m^2 and N m s/rad.
    const StandardParameters d = h.diagonal().cwiseMax(1e-300).cwiseSqrt().cwiseInverse();
    const StandardMatrix scaled = d.asDiagonal() * h * d.asDiagonal();
    const StandardParameters step = d.asDiagonal() * scaled.ldlt().solve(-(d.asDiagonal() * g));
    const double decrement_sq = -g.dot(step);
    if (!std::isfinite(decrement_sq) || decrement_sq <= 0.0) return 0.0;
    // Backtracking: inside the bounds first, then enough decrease (Armijo).
    const double now = barrier(pi, t);
    double s = 1.0;
    for (int halving = 0; halving < 60; ++halving, s *= 0.5) {
      const StandardParameters next = pi + s * step;
      if (barrier(next, t) <= now - 0.25 * s * decrement_sq) {
        pi = next;
        return decrement_sq;
      }
    }
    return 0.0;
  }
};

// A strictly feasible start near the prior: centres of mass inside their links, some inertia about them, and a
// little armature and friction.
StandardParameters interiorStart(const RigidBodyParams& prior) {
  RigidBodyParams p = prior;
  for (int k = 0; k < kNumJoints; ++k) {
    RigidLink& b = p.links[static_cast<size_t>(k)];
    const double length = p.link_lengths_m[static_cast<size_t>(k)];
    b.com_m = std::clamp(b.com_m, 0.05 * length, 0.95 * length);
    b.com_y_m = std::clamp(b.com_y_m, -0.5 * length, 0.5 * length);
    b.inertia_kg_m2 = std::max(b.inertia_kg_m2, 1e-2 * b.mass_kg * length * length);
  }
  p.armature_kg_m2 = p.armature_kg_m2.cwiseMax(1e-6);
  p.viscous_Nm_s_rad = p.viscous_Nm_s_rad.cwiseMax(1e-6);
  p.coulomb_Nm = p.coulomb_Nm.cwiseMax(1e-6);
  return standardParameters(p);
}

// The prior's size of each standard parameter: the regularisation's metric on K's null space.
StandardParameters priorScales(const RigidBodyParams& prior, const BaseFit& base) {
  const StandardParameters pi = standardParameters(prior);
  StandardParameters s;
  for (int k = 0; k < kNumJoints; ++k) {
    const double m = prior.links[static_cast<size_t>(k)].mass_kg, length = prior.link_lengths_m[static_cast<size_t>(k)];
    s[linkParameter(k, kLinkMass)] = m;
    s[linkParameter(k, kLinkFirstMomentX)] = s[linkParameter(k, kLinkFirstMomentY)] = m * length;
    s[linkParameter(k, kLinkInertiaAboutJoint)] = std::max(std::abs(pi[linkParameter(k, kLinkInertiaAboutJoint)]), m * length * length);
  }
  s[kArmature] = std::max(pi[kArmature], 1e-2 * std::abs(base.beta[kBaseInertia1]));
  s[kArmature + 1] = std::max(pi[kArmature + 1], std::abs(base.beta[kBaseArmature2]));
  s[kArmature + 2] = std::max(pi[kArmature + 2], std::abs(base.beta[kBaseArmature3]));
  for (int j = 0; j < kNumJoints; ++j) {
    s[kViscous + j] = std::max(pi[kViscous + j], std::abs(base.beta[kBaseViscous1 + j]));
    s[kCoulomb + j] = std::max(pi[kCoulomb + j], std::abs(base.beta[kBaseCoulomb1 + j]));
  }
  return s.cwiseMax(1e-9);
}

// The config's own inequalities, exactly: a bound met to rounding is put on it.
RigidBodyParams onTheBounds(RigidBodyParams p) {
  for (int k = 0; k < kNumJoints; ++k) {
    RigidLink& b = p.links[static_cast<size_t>(k)];
    const double length = p.link_lengths_m[static_cast<size_t>(k)];
    b.com_m = std::clamp(b.com_m, 0.0, length);
    b.com_y_m = std::clamp(b.com_y_m, -length, length);
    b.inertia_kg_m2 = std::max(b.inertia_kg_m2, 0.0);
  }
  p.armature_kg_m2 = p.armature_kg_m2.cwiseMax(0.0);
  p.viscous_Nm_s_rad = p.viscous_Nm_s_rad.cwiseMax(0.0);
  p.coulomb_Nm = p.coulomb_Nm.cwiseMax(0.0);
  return p;
}

}  // namespace

ConsistentFit fitConsistentParameters(const BaseFit& base, const DynamicsRegressor& regressor,
                                      const RigidBodyParams& prior, const ConsistentFitOptions& options) {
  ConsistentFit fit;
  if (!base.ok()) {
    fit.error = ConsistentFitError::BaseFitFailed;
    fit.reason = base.reason;
    return fit;
  }
  for (int k = 0; k < kNumJoints; ++k) {
    const double m = prior.links[static_cast<size_t>(k)].mass_kg;
    if (!(m > 0.0) || !std::isfinite(m)) {
      fit.error = ConsistentFitError::PriorNotPhysical;
      fit.reason = "the prior's link " + std::to_string(k + 1) + " has no positive mass: the fit needs one to start from";
      return fit;
    }
  }
  const BaseProjection& k = regressor.projection();
  BarrierProblem problem;
  problem.data = base.information * k;  // U K: the data term is ||U K pi - U beta||^2
  problem.target = base.information * base.beta;
  problem.scale = 1.0 / std::max(problem.target.squaredNorm(), 1e-300);
  // K's null space in the prior's scaled coordinates.
  const StandardParameters s = priorScales(prior, base);
  const Eigen::JacobiSVD<Information> svd(k * s.asDiagonal(), Eigen::ComputeFullV);
  problem.null = s.cwiseInverse().asDiagonal() * svd.matrixV().rightCols<kNullSpace>();
  problem.prior = standardParameters(prior);
  problem.weight = options.prior_weight;
  problem.hessian = 2.0 * (problem.scale * problem.data.transpose() * problem.data +
                           problem.weight * problem.null * problem.null.transpose());
  problem.bounds = physicalBounds(prior, options.min_mass_fraction);

  StandardParameters pi = interiorStart(prior);
  const double count = static_cast<double>(problem.bounds.size());
  double t = 1.0;
  bool converged = false;
  for (int outer = 0; outer < 40 && !converged; ++outer) {
    for (int inner = 0; inner < 200; ++inner) {
      ++fit.newton_steps;
      if (problem.newtonStep(pi, t) < 1e-10) break;  // the decrease left: the central path needs no more
    }
    // The gap to the constrained optimum (count / t) well below what the prior's term weighs.
    converged = count / t < 1e-6 * options.prior_weight;
    t *= 20.0;
  }
  if (!converged || !pi.allFinite()) {
    fit.error = ConsistentFitError::NotConverged;
    fit.reason = "the consistent fit did not converge";
    return fit;
  }
  fit.pi = pi;
  fit.base = k * pi;
  for (const PhysicalBound& b : problem.bounds) {
    if (b.value(pi) < options.active_tolerance * b.scale) fit.active_bounds.push_back(b.name);
  }
  const double shift_sq = (base.information * (fit.base - base.beta)).squaredNorm();
  fit.residual_ratio = std::sqrt((base.residual_sq + shift_sq) / std::max(base.residual_sq, 1e-300));
  fit.largest_base_shift_std = 0.0;
  for (int c = 0; c < kBaseParameters; ++c) {
    if (std::isnan(base.std_dev[c])) continue;  // kept at the prior's value, not measured
    fit.largest_base_shift_std =
        std::max(fit.largest_base_shift_std, std::abs(fit.base[c] - base.beta[c]) / std::max(base.std_dev[c], 1e-300));
  }
  fit.params = onTheBounds(fromStandard(pi, prior));
  return fit;
}

}  // namespace arm
