#pragma once
/// @file
/// A rigid payload carried by one link of an arm (a tool, a grasped object).
#include <Eigen/Core>

namespace armctl::model {

/// A rigid body fixed to a link. `com` is expressed in the link's frame (the frame the arm uses for
/// that link's inertial parameters); `inertia` is about the payload's own centre of mass, in the same
/// frame's orientation.
struct Payload {
  double mass = 0.0;                                  ///< kg
  Eigen::Vector3d com = Eigen::Vector3d::Zero();      ///< m, in the link frame
  Eigen::Matrix3d inertia = Eigen::Matrix3d::Zero();  ///< kg m^2, about the payload's COM
  int link = -1;  ///< 0-based moving link; -1 = the last (the tip)
};

}  // namespace armctl::model
