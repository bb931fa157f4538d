#pragma once
/** @file
A polyline through points fixed on mobilized bodies: the centreline of a
flexible shaft or rod through its node bodies, or a rigid link. Pictures of
motion (VtkSeriesWriter, PolylineDecorations) draw these.
*/
#include <cstddef>
#include <functional>
#include <string>
#include <utility>
#include <vector>

#include "flexmech/SimbodyHeaders.h"

namespace flexmech {

struct BodyPolyline {
  std::string name;
  std::vector<std::pair<SimTK::MobilizedBody, SimTK::Vec3>> points;  ///< body B and p_BP
  /// True when the bodies are FE node bodies whose mobilizer at q = 0 is the
  /// undeformed pose, so a picture may magnify their deflection (false for
  /// rigid links such as a crank, whose mobilizer angle is gross motion).
  bool deformable = true;
  /// A modal body's points: the elastic displacement of point k in its body's
  /// frame (the reference motion's frame), added to p_BP; pictures magnify it
  /// alone. Empty for node bodies, whose mobilizers carry the deflection.
  std::function<SimTK::Vec3(const SimTK::State&, std::size_t)> elastic;
  /// p_BP of point k plus its elastic displacement (magnified by m).
  SimTK::Vec3 calcPointInBody(const SimTK::State& state, std::size_t k, double m = 1.0) const {
    return elastic ? SimTK::Vec3(points[k].second + m * elastic(state, k)) : points[k].second;
  }
};

}  // namespace flexmech
