#include "flexmech/run/PolylineDecorations.h"

#include <stdexcept>

#include "../element/Checks.h"

namespace flexmech {

PolylineDecorations::PolylineDecorations(std::vector<BodyPolyline> lines, double magnification)
    : lines_(std::move(lines)), magnification_(magnification) {
  if (!(magnification > 0) || !std::isfinite(magnification))
    throw std::invalid_argument("PolylineDecorations: magnification must be a positive number, got " +
                                detail::formatValue(magnification));
}

SimTK::Vec3 PolylineDecorations::calcDrawnPoint(const SimTK::State& state, const SimTK::MobilizedBody& body,
                                                const SimTK::Vec3& p_BP, bool deformable) const {
  const SimTK::Vec3 p_GP = body.findStationLocationInGround(state, p_BP);
  if (!deformable || magnification_ == 1.0 || body.isGround()) return p_GP;
  const SimTK::MobilizedBody& parent = body.getParentMobilizedBody();
  const SimTK::Transform& X_GP = parent.getBodyTransform(state);
  const SimTK::Transform X_PB0 = body.getInboardFrame(state) * ~body.getOutboardFrame(state);
  const SimTK::Vec3 p_P = ~X_GP * p_GP;   // the point in the parent frame, now
  const SimTK::Vec3 p_P0 = X_PB0 * p_BP;  // and in the undeformed pose
  return X_GP * (p_P0 + magnification_ * (p_P - p_P0));
}

SimTK::Vec3 PolylineDecorations::calcDrawnPoint(const SimTK::State& state, const BodyPolyline& line,
                                                std::size_t k) const {
  const auto& [body, p_BP] = line.points[k];
  if (line.elastic) return body.findStationLocationInGround(state, line.calcPointInBody(state, k, magnification_));
  if (line.reference) {  // the rigid reference true to scale, the elastic deflection magnified
    const SimTK::Vec3 p_GR = line.reference(state, k);
    return p_GR + magnification_ * (line.calcPointInGround(state, k) - p_GR);
  }
  return calcDrawnPoint(state, body, p_BP, line.deformable);
}

void PolylineDecorations::generateDecorations(const SimTK::State& state,
                                              SimTK::Array_<SimTK::DecorativeGeometry>& geometry) {
  static const SimTK::Vec3 palette[] = {SimTK::Blue,   SimTK::Red,    SimTK::Green,
                                        SimTK::Orange, SimTK::Purple, SimTK::Cyan};
  int colour = 0;
  for (const BodyPolyline& line : lines_) {
    const SimTK::Vec3 rgb = palette[colour++ % 6];
    SimTK::Vec3 previous;
    for (std::size_t k = 0; k < line.points.size(); ++k) {
      const auto& [body, p_BP] = line.points[k];
      const SimTK::Vec3 p = calcDrawnPoint(state, line, k);
      geometry.push_back(SimTK::DecorativeSphere(0.004).setTransform(p).setColor(rgb));
      if (k > 0) geometry.push_back(SimTK::DecorativeLine(previous, p).setColor(rgb).setLineThickness(3));
      previous = p;
    }
  }
}

}  // namespace flexmech
