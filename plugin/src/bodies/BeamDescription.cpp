#include "flexmech/bodies/BeamDescription.h"

#include "../element/Checks.h"

#include <cmath>
#include <stdexcept>
#include <string>

namespace flexmech {
namespace {
std::string fmt(double v) { return detail::formatValue(v); }
}  // namespace

void BeamDescription::assignUniform(const std::string& kind, double length, int n, const BeamProperties& p) {
  if (!(length > 0) || !std::isfinite(length))
    throw std::invalid_argument(describe(kind) + ": length must be positive and finite (got " + fmt(length) + " m)");
  if (n < 1)
    throw std::invalid_argument(describe(kind) + ": number of elements must be at least 1 (got " + std::to_string(n) +
                                ")");
  stations.clear();
  for (int i = 0; i <= n; ++i) stations.push_back(length * i / n);
  elements.assign(static_cast<size_t>(n), p);
}

void BeamDescription::validateBeam(const std::string& kind) const {
  const std::string where = describe(kind);
  if (stations.size() < 2)
    throw std::invalid_argument(where + ": at least two stations are needed (got " + std::to_string(stations.size()) +
                                ")");
  if (elements.size() + 1 != stations.size())
    throw std::invalid_argument(where + ": " + std::to_string(stations.size()) + " stations need " +
                                std::to_string(stations.size() - 1) + " element properties (got " +
                                std::to_string(elements.size()) + ")");
  for (size_t i = 0; i < stations.size(); ++i) {
    if (!std::isfinite(stations[i]))
      throw std::invalid_argument(where + ": station " + std::to_string(i) + " is not finite (got " + fmt(stations[i]) +
                                  ")");
    if (i > 0 && !(stations[i] > stations[i - 1]))
      throw std::invalid_argument(where + ": stations must increase; station " + std::to_string(i) + " (" +
                                  fmt(stations[i]) + " m) is not beyond station " + std::to_string(i - 1) + " (" +
                                  fmt(stations[i - 1]) + " m)");
  }
  // A zero, negative or NaN rigidity or mass would reach the element matrices and
  // come out as a singular mass matrix or NaN accelerations; say which element.
  for (size_t e = 0; e < elements.size(); ++e) {
    const BeamProperties& p = elements[e];
    const std::string at = where + ": element " + std::to_string(e);
    detail::requirePositive(p.EA, "EA [N]", at);
    detail::requirePositive(p.EIy, "EIy [N m^2]", at);
    detail::requirePositive(p.EIz, "EIz [N m^2]", at);
    detail::requirePositive(p.GJ, "GJ [N m^2]", at);
    detail::requirePositiveOrInfinite(p.kGAy, "kGAy [N]", at);  // +inf: shear-rigid theories
    detail::requirePositiveOrInfinite(p.kGAz, "kGAz [N]", at);
    detail::requirePositive(p.rhoA, "rhoA [kg/m]", at);
    detail::requireNonNegative(p.rhoIy, "rhoIy [kg m]", at);  // zero: Euler-Bernoulli
    detail::requireNonNegative(p.rhoIz, "rhoIz [kg m]", at);
    detail::requireNonNegative(p.rhoIp, "rhoIp [kg m]", at);
    detail::requireNonNegative(p.torsionalInertia, "torsional inertia [kg m]", at);
  }
  if (mass == MassRepresentation::Consistent && representation == BeamRepresentation::Nodes)
    throw std::invalid_argument(where +
                                ": the consistent mass matrix couples nodes and cannot be "
                                "held by node bodies; choose row-sum, hrz or rigid-half-elements (or the "
                                "modal representation, which is built on the consistent matrix)");
  if (representation == BeamRepresentation::Modal) modal.validate(where);
}

std::vector<NodeInertia> BeamDescription::calcNodeInertias(MassRepresentation representation) const {
  return calcBeamNodeInertias(stations, elements, representation);
}

void BeamDescription::requireRigidNodeInertia(const std::string& kind, int node, const NodeInertia& inertia) const {
  if (const std::string why = describeNonRigidInertia(inertia); !why.empty())
    throw std::invalid_argument(
        describe(kind) + ": node " + std::to_string(node) +
        (node >= 0 && node < getNumNodes() ? " (station " + fmt(stations[node]) + " m)" : std::string()) +
        " with mass '" + toString(mass) + "': " + why +
        "; use 'rigid-half-elements' (always a rigid body's inertia) or longer elements");
}

}  // namespace flexmech
