#pragma once
/** @file
A polyline through points fixed on mobilized bodies: the centreline of a
flexible shaft or rod through its node bodies, or a rigid link. Pictures of
motion (VtkSeriesWriter, PolylineDecorations) draw these.
*/
#include <string>
#include <utility>
#include <vector>

#include "SimTKsimbody.h"

namespace flexmech {

struct BodyPolyline {
  std::string name;
  std::vector<std::pair<SimTK::MobilizedBody, SimTK::Vec3>> points;  ///< body B and p_BP
  /// True when the bodies are FE node bodies whose mobilizer at q = 0 is the
  /// undeformed pose, so a picture may magnify their deflection (false for
  /// rigid links such as a crank, whose mobilizer angle is gross motion).
  bool deformable = true;
};

}  // namespace flexmech
