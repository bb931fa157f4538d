#include "flexmech/forces/GearMesh.h"

#include "../element/Checks.h"

#include <cmath>
#include <sstream>
#include <stdexcept>
#include <string>

namespace flexmech {
namespace {

std::string fmt(double v) { return detail::formatValue(v); }

void requirePositive(double v, const char* what) {
  if (!(v > 0) || !std::isfinite(v))
    throw std::invalid_argument(std::string("gear mesh: ") + what + " must be positive and finite (got " + fmt(v) +
                                ")");
}

const int kMeshDofs[3] = {Uy, Uz, Rx};

}  // namespace

void GearMeshParameters::validate() const {
  requirePositive(meshStiffness, "mesh stiffness k_h [N/m]");
  if (!(meshDamping >= 0) || !std::isfinite(meshDamping))
    throw std::invalid_argument("gear mesh: mesh damping c_h [N s/m] must be zero or positive (got " +
                                fmt(meshDamping) + ")");
  if (!(pressureAngle >= 0 && pressureAngle < M_PI / 2))
    throw std::invalid_argument("gear mesh: pressure angle must be in [0, pi/2) rad (got " + fmt(pressureAngle) +
                                " rad)");
  if (!std::isfinite(centreLineAngle))
    throw std::invalid_argument("gear mesh: centre-line angle must be finite (got " + fmt(centreLineAngle) + ")");
  requirePositive(baseRadius1, "base radius r1 [m]");
  requirePositive(baseRadius2, "base radius r2 [m]");
  if (teeth1 < 1 || teeth2 < 1)
    throw std::invalid_argument("gear mesh: tooth numbers must be at least 1 (got N1 = " + std::to_string(teeth1) +
                                ", N2 = " + std::to_string(teeth2) + ")");
  const double ratioR = baseRadius1 / baseRadius2, ratioN = double(teeth1) / teeth2;
  if (std::abs(ratioR - ratioN) > kGearRatioTolerance * ratioN)
    throw std::invalid_argument("gear mesh: base radii must be in the ratio of the tooth numbers to within " +
                                fmt(100 * kGearRatioTolerance) + " % (r1/r2 = " + fmt(ratioR) + ", N1/N2 = " +
                                fmt(ratioN) + ", off by " + fmt(100 * std::abs(ratioR - ratioN) / ratioN) + " %)");
  if (!std::isfinite(nominalSpeed1))
    throw std::invalid_argument("gear mesh: nominal speed of gear 1 must be finite (got " + fmt(nominalSpeed1) + ")");
  for (size_t k = 0; k < transmissionError.size(); ++k) {
    const TransmissionErrorHarmonic& h = transmissionError[k];
    if (!std::isfinite(h.order) || !std::isfinite(h.amplitude) || !std::isfinite(h.phase))
      throw std::invalid_argument("gear mesh: transmission-error harmonic " + std::to_string(k) +
                                  " has a non-finite value (order " + fmt(h.order) + ", amplitude " + fmt(h.amplitude) +
                                  ", phase " + fmt(h.phase) + ")");
  }
}

double GearMeshParameters::calcToothPassingFrequency() const { return teeth1 * std::abs(nominalSpeed1); }

Eigen::Vector2d GearMeshParameters::calcLineOfAction() const {
  return {std::sin(pressureAngle - centreLineAngle), std::cos(pressureAngle - centreLineAngle)};
}

Eigen::Matrix<double, 6, 1> GearMeshParameters::calcH() const {
  const Eigen::Vector2d n = calcLineOfAction();
  Eigen::Matrix<double, 6, 1> h;
  h << n(0), n(1), baseRadius1, -n(0), -n(1), baseRadius2;
  return h;
}

double GearMeshParameters::calcTransmissionError(double t) const {
  const double w = calcToothPassingFrequency();
  double e = 0;
  for (const auto& h : transmissionError) e += h.amplitude * std::sin(h.order * w * t + h.phase);
  return e;
}

double GearMeshParameters::calcTransmissionErrorRate(double t) const {
  const double w = calcToothPassingFrequency();
  double e = 0;
  for (const auto& h : transmissionError) e += h.amplitude * h.order * w * std::cos(h.order * w * t + h.phase);
  return e;
}

class GearMesh::Impl : public SimTK::Force::Custom::Implementation {
 public:
  Impl(NodeLink g1, NodeLink g2, GearMeshParameters p)
      : g1_(std::move(g1)), g2_(std::move(g2)), links_({g1_, g2_}), p_(std::move(p)), h_(p_.calcH()) {}
  void realizeTopology(SimTK::State& s) const override { links_.allocate(s); }

  Eigen::Matrix<double, 6, 1> q(const SimTK::State& s) const {
    Eigen::Matrix<double, 6, 1> x;
    const std::vector<ResolvedNodeLink>& g = links_.resolve(s);
    for (int i = 0; i < 3; ++i) {
      x(i) = g[0].getQ(s.getQ(), kMeshDofs[i]);
      x(3 + i) = g[1].getQ(s.getQ(), kMeshDofs[i]);
    }
    return x;
  }
  Eigen::Matrix<double, 6, 1> qdot(const SimTK::State& s) const {
    Eigen::Matrix<double, 6, 1> x;
    const std::vector<ResolvedNodeLink>& g = links_.resolve(s);
    for (int i = 0; i < 3; ++i) {
      x(i) = g[0].getU(s.getU(), kMeshDofs[i]);
      x(3 + i) = g[1].getU(s.getU(), kMeshDofs[i]);
    }
    return x;
  }
  double delta(const SimTK::State& s) const { return h_.dot(q(s)) + p_.calcTransmissionError(s.getTime()); }
  double deltaDot(const SimTK::State& s) const { return h_.dot(qdot(s)) + p_.calcTransmissionErrorRate(s.getTime()); }
  double force(const SimTK::State& s) const { return p_.meshStiffness * delta(s) + p_.meshDamping * deltaDot(s); }

  void calcForce(const SimTK::State& s, SimTK::Vector_<SimTK::SpatialVec>&, SimTK::Vector_<SimTK::Vec3>&,
                 SimTK::Vector& mobilityForces) const override {
    const double f = force(s);
    const std::vector<ResolvedNodeLink>& g = links_.resolve(s);
    for (int i = 0; i < 3; ++i) {
      g[0].addForce(kMeshDofs[i], -h_(i) * f, mobilityForces);
      g[1].addForce(kMeshDofs[i], -h_(3 + i) * f, mobilityForces);
    }
  }

  SimTK::Real calcPotentialEnergy(const SimTK::State& s) const override {
    const double d = delta(s);
    return 0.5 * p_.meshStiffness * d * d;
  }

  NodeLink g1_, g2_;
  NodeLinkSet links_;  // g1_, g2_ resolved per State
  GearMeshParameters p_;
  Eigen::Matrix<double, 6, 1> h_;
};

GearMesh::GearMesh(SimTK::GeneralForceSubsystem& forces, const FlexibleShaft& shaft1, int node1,
                   const FlexibleShaft& shaft2, int node2, const GearMeshParameters& p)
    : SimTK::Force::Custom(forces, [&]() -> Impl* {
        p.validate();
        const std::string where = "gear mesh between node " + std::to_string(node1) + " of '" + shaft1.getName() +
                                  "' and node " + std::to_string(node2) + " of '" + shaft2.getName() + "'";
        if (shaft1.getParentIndex() != shaft2.getParentIndex())
          throw std::invalid_argument(where +
                                      ": the two shafts must have the same parent body "
                                      "(parents " +
                                      std::to_string(int(shaft1.getParentIndex())) + " and " +
                                      std::to_string(int(shaft2.getParentIndex())) + ")");
        const double misalignment = (shaft1.getX_PS().R().asMat33() - shaft2.getX_PS().R().asMat33()).norm();
        if (misalignment > 1e-12)
          throw std::invalid_argument(where +
                                      ": the shaft frames must have the same orientation "
                                      "(parallel axes); rotation matrices differ by " +
                                      fmt(misalignment));
        bool any = false;
        for (int d : kMeshDofs) any = any || shaft1.carries(node1, d) || shaft2.carries(node2, d);
        if (!any) throw std::invalid_argument(where + ": the gear nodes carry none of V, W, phi");
        return new Impl(shaft1.getNodeLink(node1), shaft2.getNodeLink(node2), p);
      }()) {}

const GearMesh::Impl& GearMesh::getImpl() const { return dynamic_cast<const Impl&>(getImplementation()); }

const GearMeshParameters& GearMesh::getParameters() const { return getImpl().p_; }
Eigen::Matrix<double, 6, 1> GearMesh::getCoordinates(const SimTK::State& s) const { return getImpl().q(s); }
Eigen::Matrix<double, 6, 1> GearMesh::getCoordinateRates(const SimTK::State& s) const { return getImpl().qdot(s); }
double GearMesh::calcDeflection(const SimTK::State& s) const { return getImpl().delta(s); }
double GearMesh::calcDeflectionRate(const SimTK::State& s) const { return getImpl().deltaDot(s); }
double GearMesh::calcMeshForce(const SimTK::State& s) const { return getImpl().force(s); }
double GearMesh::calcPotentialEnergy(const SimTK::State& s) const { return getImpl().calcPotentialEnergy(s); }
double GearMesh::calcDissipatedPower(const SimTK::State& s) const {
  const double dd = getImpl().deltaDot(s);
  return getImpl().p_.meshDamping * dd * dd;
}
double GearMesh::calcExcitationPower(const SimTK::State& s) const {
  return getImpl().p_.calcTransmissionErrorRate(s.getTime()) * getImpl().force(s);
}

LinearForceMatrices GearMesh::calcLinearMatrices() const {
  const Impl& g = getImpl();
  LinearForceMatrices m;
  std::vector<int> keep;
  for (int i = 0; i < 6; ++i) {
    const NodeLink& l = i < 3 ? g.g1_ : g.g2_;
    const int dof = kMeshDofs[i % 3];
    if (!l.carries(dof)) continue;
    keep.push_back(i);
    m.dofs.push_back({l.body.getMobilizedBodyIndex(), l.mobility[dof], l.sign[dof]});
  }
  const int n = static_cast<int>(keep.size());
  m.K.resize(n, n);
  m.C.resize(n, n);
  for (int a = 0; a < n; ++a)
    for (int b = 0; b < n; ++b) {
      const double hh = g.h_(keep[a]) * g.h_(keep[b]);
      m.K(a, b) = g.p_.meshStiffness * hh;
      m.C(a, b) = g.p_.meshDamping * hh;
    }
  return m;
}

}  // namespace flexmech
