#pragma once
// What FlexibleShaft and FlexibleRod share in building node bodies (private to
// the library): the rotated mobilizer frame, node inertia as Simbody mass
// properties, and the trivial functions of FunctionBased mobilizers.
#include "flexmech/SimbodyHeaders.h"
#include "flexmech/element/NodeMass.h"

namespace flexmech::detail {

// The node mobilizers' frame in the beam frame: M_x = B_z, M_y = -B_y, M_z = B_x,
// so that Bushing/FunctionBased angles are Gamma, then -B, then the spin on the
// last axis (symmetric, its own inverse).
inline const SimTK::Rotation& getNodeMobilizerRotation() {
  static const SimTK::Rotation R(SimTK::Mat33(0, 0, 1, 0, -1, 0, 1, 0, 0), true);
  return R;
}

inline SimTK::MassProperties toMassProperties(const NodeInertia& n) {
  const Eigen::Matrix3d& I = n.inertiaAboutNode;
  return SimTK::MassProperties(n.mass, SimTK::Vec3(n.centroid.x(), n.centroid.y(), n.centroid.z()),
                               SimTK::Inertia(I(0, 0), I(1, 1), I(2, 2), I(0, 1), I(0, 2), I(1, 2)));
}

inline SimTK::Function* makeIdentityFunction() { return new SimTK::Function::Linear(SimTK::Vector(SimTK::Vec2(1, 0))); }
inline SimTK::Function* makeZeroFunction() { return new SimTK::Function::Constant(0.0, 0); }

}  // namespace flexmech::detail
