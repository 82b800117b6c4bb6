#pragma once
// Model from a URDF file (urdfdom). The only code that sees urdfdom; runs at
// configuration time, never on the cycle path.
#include <string>

#include "dynamics/model.hpp"

namespace tandem::dynamics {

/// Builds a Model from the URDF at `path`. The root link's frame is the world
/// frame W. Supported joints: revolute, continuous, prismatic, fixed (merged).
/// A link without <inertial> is massless (virtual links of a P-P-R base).
/// @throws ModelError `path: element: reason` for a file that cannot be read or
///   parsed, a kinematic loop, an unsupported joint type, a zero or
///   non-positive-definite inertia, more than kMaxDof moving joints, or bad options.
[[nodiscard]] Model load_urdf_model(const std::string& path, const ModelOptions& options = {});

/// Same from a URDF string; `source` names it in messages.
[[nodiscard]] Model urdf_model_from_string(const std::string& xml, const std::string& source,
                                           const ModelOptions& options = {});

}  // namespace tandem::dynamics
