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
  /// Node bodies of a flexible body: where point k would be in Ground if the
  /// body moved with its rigid reference motion only (a shaft's frame S, a rod's
  /// frame F on its rocking root body), p_GR. Pictures magnify p_GP - p_GR, the
  /// elastic deflection alone, never the gross motion. Empty for modal bodies
  /// (their `elastic` is that deflection already) and rigid links.
  std::function<SimTK::Vec3(const SimTK::State&, std::size_t)> reference;
  /// p_BP of point k plus its elastic displacement (magnified by m).
  SimTK::Vec3 calcPointInBody(const SimTK::State& state, std::size_t k, double m = 1.0) const {
    return elastic ? SimTK::Vec3(points[k].second + m * elastic(state, k)) : points[k].second;
  }
  /// Point k in Ground (state realized to Position).
  SimTK::Vec3 calcPointInGround(const SimTK::State& state, std::size_t k) const {
    return points[k].first.findStationLocationInGround(state, calcPointInBody(state, k));
  }
  /// Point k's elastic deflection in Ground: p_GP - p_GR with `reference`, the
  /// modal displacement (in Ground) with `elastic`, zero for a rigid link.
  /// hasElasticReference() is false for a deformable polyline with neither (a
  /// user's own): its deflection is then only known against an earlier state.
  bool hasElasticReference() const { return reference || elastic || !deformable; }
  SimTK::Vec3 calcElasticInGround(const SimTK::State& state, std::size_t k) const {
    if (reference) return calcPointInGround(state, k) - reference(state, k);
    if (elastic) return points[k].first.getBodyRotation(state) * elastic(state, k);
    return SimTK::Vec3(0);
  }
};

}  // namespace flexmech
