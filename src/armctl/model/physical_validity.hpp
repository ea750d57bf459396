#pragma once
/// @file
/// The physical-validity gate of a link's inertial parameters: finite numbers, positive mass, an
/// inertia about the centre of mass that is positive definite and whose principal moments satisfy
/// the triangle inequality (I1 + I2 >= I3 for every ordering), as a rigid body's must.
#include <optional>
#include <string>

#include "armctl/model/serial_chain_description.hpp"

namespace armctl::model {

/// Why pi is not a rigid body (with the numbers), or nothing when it is one.
std::optional<std::string> physical_violation(const Vector10d& pi);

}  // namespace armctl::model
