#pragma once
// Standard parameters an arm can have, for the base parameters the torques showed: minimise
//   ||W (Y_b K pi - tau)||^2 + lambda ||N' S^-1 (pi - pi_prior)||^2   subject to the physical bounds,
// the data term from the base fit's information, N the null space of K (scaled by the prior's sizes S).
// The torques cannot see that null space (m1 alone, J1 against I1, how m2 and m3 split against the links before
// them): the prior fills it, and the regularisation acts on nothing else, so where no bound is met K pi is the
// base fit. Solved by a log-barrier interior-point Newton method (21 unknowns, 27 bounds): the barrier of the
// inertia's cone is -log(m I_O - (m cx)^2 - (m cy)^2).
#include <string>
#include <vector>

#include "arm_identify/base_fit.hpp"
#include "arm_identify/physical_bounds.hpp"

namespace arm {

struct ConsistentFitOptions {
  double min_mass_fraction = 1e-3;  // every mass at least this fraction of the prior's
  // lambda, against the data term scaled to 1: small, so that the prior only chooses among fits the torques cannot
  // tell apart, and never buys its way at the data's cost where a bound binds.
  double prior_weight = 1e-12;
  // A bound is reported as met when its slack is below this fraction of its scale.
  double active_tolerance = 1e-6;
};

enum class ConsistentFitError { None, BaseFitFailed, PriorNotPhysical, NotConverged };

struct ConsistentFit {
  ConsistentFitError error = ConsistentFitError::None;
  std::string reason;
  StandardParameters pi = StandardParameters::Zero();
  RigidBodyParams params;                  // fromStandard(pi), on the prior's lengths, gravity and smoothing
  BaseParameters base = BaseParameters::Zero();  // K pi, against the unconstrained base fit's beta
  std::vector<BoundName> active_bounds;    // empty when the base fit was physical as it was
  // sqrt of (this fit's weighted squared residual / the base fit's): 1 when no bound is met.
  double residual_ratio = 1.0;
  double largest_base_shift_std = 0.0;     // max |K pi - beta| / std(beta), over the base parameters
  int newton_steps = 0;

  bool ok() const { return error == ConsistentFitError::None; }
};

ConsistentFit fitConsistentParameters(const BaseFit& base, const DynamicsRegressor& regressor,
                                      const RigidBodyParams& prior, const ConsistentFitOptions& options = {});

}  // namespace arm
