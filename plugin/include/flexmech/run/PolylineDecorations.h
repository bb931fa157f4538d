#pragma once
/** @file
Decorations for Simbody's Visualizer: each BodyPolyline drawn as line segments
between its points, with a small sphere on every node body.

Deflections of FE bodies are millimetres on metre-long parts, invisible at true
scale, so the generator can magnify them by a stated factor. For a node body B
with parent P, the undeformed pose is the mobilizer at q = 0, X_PB0 = X_PF ~X_BM
(flexmech's node mobilizers are the identity at q = 0), and a point is drawn at

    p_GP' = X_GP ( p_P0 + F (p_P - p_P0) ),

where p_P and p_P0 are the point in P now and in the undeformed pose; a
polyline with a rigid reference (BodyPolyline::reference: the scene's node
shafts and rod) is drawn at p_GR + F (p_GP - p_GR) instead, the elastic
deflection from the body's rigid reference motion magnified and nothing else
(a node rod's root rocks on its pin: magnifying the root's mobilizer would
magnify the rocking). Only
polylines marked deformable are magnified; rigid links (the crank) are drawn as
they are, so with F != 1 the picture is not a true-scale configuration.
*/
#include <vector>

#include "flexmech/SimbodyHeaders.h"
#include "flexmech/run/BodyPolyline.h"

namespace flexmech {

class PolylineDecorations : public SimTK::DecorationGenerator {
 public:
  explicit PolylineDecorations(std::vector<BodyPolyline> lines, double magnification = 1.0);
  void generateDecorations(const SimTK::State& state, SimTK::Array_<SimTK::DecorativeGeometry>& geometry) override;
  /// Where point k of a polyline is drawn (Ground), state realized to Position:
  /// with the line's rigid reference (BodyPolyline::reference) p_GR + F (p_GP -
  /// p_GR), the gross motion true to scale; a modal body's elastic part
  /// magnified; otherwise as the overload below.
  SimTK::Vec3 calcDrawnPoint(const SimTK::State& state, const BodyPolyline& line, std::size_t k) const;
  /// Where a point is drawn (Ground), for the state realized to Position.
  SimTK::Vec3 calcDrawnPoint(const SimTK::State& state, const SimTK::MobilizedBody& body, const SimTK::Vec3& p_BP,
                             bool deformable) const;
  double getMagnification() const { return magnification_; }

 private:
  std::vector<BodyPolyline> lines_;
  double magnification_;
};

}  // namespace flexmech
