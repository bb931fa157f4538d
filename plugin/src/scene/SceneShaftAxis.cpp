// [[shafts]] axis: the orientation of a shaft frame S in Ground
// (calcShaftAxisRotation, SceneModel.h). Kept apart from SceneModel.cpp, which
// reads the key and places S at (R_GS, origin).
#include <cmath>
#include <stdexcept>

#include "flexmech/scene/SceneModel.h"

namespace flexmech::scene {

SimTK::Rotation calcShaftAxisRotation(const SimTK::Vec3& axis_G) {
  for (int i = 0; i < 3; ++i)
    if (!std::isfinite(axis_G[i])) throw std::invalid_argument("must be three finite numbers [ax, ay, az]");
  const double length = axis_G.norm();
  if (!(length > 0)) throw std::invalid_argument("must be a non-zero direction [ax, ay, az]");
  const SimTK::Vec3 a = axis_G / length;
  // Rodrigues' formula for the rotation taking x onto a: with v = x cross a and
  // c = x . a, R = I + [v]x + [v]x^2 / (1 + c). Near -x, 1 + c cancels; since
  // |v|^2 = 1 - c^2, 1/(1 + c) = (1 - c)/|v|^2 there, which keeps its digits down to
  // an axis along -x (|v|^2 below 1e-300), where the rotation is not unique and the half turn
  // about Ground z is used (the rule stated in SceneModel.h).
  const double c = a[0];
  const SimTK::Vec3 v(0, -a[2], a[1]);
  const double v2 = a[1] * a[1] + a[2] * a[2];
  if (c < 0 && v2 < 1e-300) return SimTK::Rotation(SimTK::Pi, SimTK::ZAxis);
  const double f = c >= 0 ? 1 / (1 + c) : (1 - c) / v2;
  const SimTK::Mat33 V = SimTK::crossMat(v);
  const SimTK::Mat33 R = SimTK::Mat33(1) + V + V * V * f;
  // R is orthonormal to rounding; Rotation(Mat33) re-orthonormalizes it.
  return SimTK::Rotation(R);
}

}  // namespace flexmech::scene
