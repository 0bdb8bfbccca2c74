#pragma once
// armctl identify --out: the config the user started from, with its [dynamics] tables replaced by the identified
// rigid body, ready for --config in every process. The rest of the file stays as the user wrote it, comments
// included; the new tables come last, under comments that say when and how well they were identified.
#include <string>
#include <vector>

#include "arm_math/rigid_body_model.hpp"

namespace arm::armctl {

// `original` is the config file's text ("" for the built-in defaults); `comments` are written as "# " lines above
// the new tables. `substeps` is the plant's RK4 substeps, kept from the original.
std::string identifiedConfigText(const std::string& original, const RigidBodyParams& identified, int substeps,
                                 const std::vector<std::string>& comments);

// The original's text without its [dynamics] and [dynamics.*] tables (and root-level dynamics.* keys).
std::string withoutDynamicsTables(const std::string& original);

}  // namespace arm::armctl
