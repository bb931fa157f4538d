#include "flexmech/mechanism/FlexibleRod.h"

#include "../simbody/NodeBodies.h"

#include <cmath>
#include <sstream>
#include <stdexcept>

#include "flexmech/element/CrossSection.h"
#include "flexmech/element/Material.h"
#include "flexmech/element/TimoshenkoElement.h"

namespace flexmech {
namespace {

// M frame of the node mobilizers in F: M_x = F_z, M_y = -F_y, M_z = F_x.
const SimTK::Rotation& R_FM() { return detail::getNodeMobilizerRotation(); }
using detail::toMassProperties;
SimTK::Function* identity() { return detail::makeIdentityFunction(); }
SimTK::Function* zero() { return detail::makeZeroFunction(); }

constexpr int kAll[6] = {Ux, Uy, Uz, Rx, Ry, Rz};

class RodElasticImpl : public SimTK::Force::Custom::Implementation {
 public:
  RodElasticImpl(std::vector<NodeLink> links, std::vector<Matrix12> K, double betaK)
      : links_(std::move(links)), K_(std::move(K)), betaK_(betaK) {}

  Eigen::Matrix<double, 12, 1> elementVector(const SimTK::State& s, int e, bool rates) const {
    Eigen::Matrix<double, 12, 1> q = Eigen::Matrix<double, 12, 1>::Zero();
    for (int end = 0; end < 2; ++end)
      for (int dof : kAll)
        q(6 * end + dof) = rates ? links_[e + end].getU(s, dof) : links_[e + end].getQ(s, dof);
    return q;
  }
  void calcForce(const SimTK::State& s, SimTK::Vector_<SimTK::SpatialVec>&,
                 SimTK::Vector_<SimTK::Vec3>&, SimTK::Vector& mobilityForces) const override {
    for (size_t e = 0; e < K_.size(); ++e) {
      Eigen::Matrix<double, 12, 1> q = elementVector(s, static_cast<int>(e), false);
      if (betaK_ != 0) q += betaK_ * elementVector(s, static_cast<int>(e), true);
      const Eigen::Matrix<double, 12, 1> f = -(K_[e] * q);
      for (int end = 0; end < 2; ++end)
        for (int dof : kAll) links_[e + end].addForce(s, dof, f(6 * end + dof), mobilityForces);
    }
  }
  SimTK::Real calcPotentialEnergy(const SimTK::State& s) const override {
    double U = 0;
    for (size_t e = 0; e < K_.size(); ++e) {
      const auto q = elementVector(s, static_cast<int>(e), false);
      U += 0.5 * q.dot(K_[e] * q);
    }
    return U;
  }
  double dissipatedPower(const SimTK::State& s) const {
    double P = 0;
    for (size_t e = 0; e < K_.size(); ++e) {
      const auto qd = elementVector(s, static_cast<int>(e), true);
      P += betaK_ * qd.dot(K_[e] * qd);
    }
    return P;
  }
  bool dependsOnlyOnPositions() const override { return betaK_ == 0; }

  std::vector<NodeLink> links_;
  std::vector<Matrix12> K_;
  double betaK_;
};

std::string num(double v) {
  std::ostringstream o;
  o.precision(12);
  o << v;
  return o.str();
}

}  // namespace

RodDescription RodDescription::uniform(double length, int n, const BeamProperties& p, std::string name) {
  if (!(length > 0) || !std::isfinite(length))
    throw std::invalid_argument("rod '" + name + "': length must be positive and finite (got " + num(length) + ")");
  if (n < 1)
    throw std::invalid_argument("rod '" + name + "': at least one element is needed (got " + std::to_string(n) + ")");
  RodDescription d;
  d.name = std::move(name);
  for (int i = 0; i <= n; ++i) d.stations.push_back(length * i / n);
  d.elements.assign(static_cast<size_t>(n), p);
  return d;
}

BeamProperties RodDescription::paperRodProperties() {
  const double d = 0.05, A = d * d, I = 0.5208e-6;
  const Material m = Material::fromModuli(70e9, 80e9, 7.15 / A, "rod (paper)");
  // Torsion constant of a square, 0.1406 d^4 (not used: the rod carries no torsion).
  const CrossSection c = CrossSection::general(A, I, I, 0.1406 * d * d * d * d, 0.886, "rod (paper)");
  return BeamProperties::from(m, c, BeamTheory::Timoshenko);
}

RodDescription RodDescription::paper(int n) { return uniform(1.0, n, paperRodProperties(), "rod"); }

void RodDescription::validate() const {
  const std::string w = "rod '" + name + "'";
  if (stations.size() < 2) throw std::invalid_argument(w + ": at least two stations are needed");
  if (elements.size() + 1 != stations.size())
    throw std::invalid_argument(w + ": " + std::to_string(stations.size()) + " stations need " +
                                std::to_string(stations.size() - 1) + " element properties (got " +
                                std::to_string(elements.size()) + ")");
  if (stations[0] != 0)
    throw std::invalid_argument(w + ": the first station is the pivot A and must be 0 (got " + num(stations[0]) + ")");
  for (size_t i = 1; i < stations.size(); ++i)
    if (!(stations[i] > stations[i - 1]) || !std::isfinite(stations[i]))
      throw std::invalid_argument(w + ": stations must increase; station " + std::to_string(i) +
                                  " (" + num(stations[i]) + " m) is not beyond " + num(stations[i - 1]) + " m");
  if (mass == MassRepresentation::Consistent)
    throw std::invalid_argument(w + ": the consistent mass matrix cannot be held by node bodies");
  if (!(stiffnessDamping >= 0) || !std::isfinite(stiffnessDamping))
    throw std::invalid_argument(w + ": stiffness damping must be >= 0 (got " + num(stiffnessDamping) + ")");
}

BeamModel RodDescription::toBeamModel() const {
  validate();
  return BeamModel(stations, elements);
}

FlexibleRod::FlexibleRod(SimTK::SimbodyMatterSubsystem&, SimTK::GeneralForceSubsystem& forces,
                         const RodDescription& d, const SimTK::MobilizedBody& parentIn,
                         const SimTK::Transform& X_PA, RodRoot root)
    : description_(d), root_(root) {
  description_.validate();
  SimTK::MobilizedBody parent = parentIn;
  const int n = getNumNodes();
  inertias_.assign(static_cast<size_t>(n), NodeInertia());
  for (int e = 0; e + 1 < n; ++e) {
    const TimoshenkoElement el(description_.stations[e + 1] - description_.stations[e], description_.elements[e]);
    inertias_[e] += calcNodeInertia(el, 0, description_.mass);
    inertias_[e + 1] += calcNodeInertia(el, 1, description_.mass);
    stiffness_.push_back(el.calcStiffness());
  }
  for (int i = 0; i < n; ++i)  // Simbody would refuse these with an internal error
    if (const std::string why = describeNonRigidInertia(inertias_[i]); !why.empty())
      throw std::invalid_argument("rod '" + description_.name + "': node " + std::to_string(i) + " with mass '" +
                                  toString(description_.mass) + "': " + why +
                                  "; use 'rigid-half-elements' (always a rigid body's inertia) or fewer elements");
  for (int i = 1; i < n; ++i) {
    const NodeInertia& I = inertias_[i];
    if (!(I.mass > 0 && I.inertiaAboutNode(1, 1) > 0 && I.inertiaAboutNode(2, 2) > 0 &&
          (!description_.torsion || I.inertiaAboutNode(0, 0) > 0)))
      throw std::invalid_argument("rod '" + description_.name + "': node " + std::to_string(i) +
                                  " has no mass or no rotary inertia for its tilts; choose a mass "
                                  "representation with rotary inertia");
  }
  NodeLink rootLink;
  if (root == RodRoot::Pin)
    rootLink.body = SimTK::MobilizedBody::Pin(parent, X_PA, SimTK::Body::Rigid(toMassProperties(inertias_[0])),
                                              SimTK::Transform());
  else
    rootLink.body = SimTK::MobilizedBody::Weld(parent, X_PA, SimTK::Body::Rigid(toMassProperties(inertias_[0])),
                                               SimTK::Transform());
  links_.push_back(rootLink);
  SimTK::MobilizedBody rootBody = rootLink.body;
  const SimTK::Transform X_BM(R_FM());
  for (int i = 1; i < n; ++i) {
    NodeLink l;
    auto set = [&](int dof, int mobility, double sign) { l.mobility[dof] = mobility; l.sign[dof] = sign; };
    const SimTK::Transform X_PF(R_FM(), SimTK::Vec3(description_.stations[i], 0, 0));
    const SimTK::Body::Rigid body(toMassProperties(inertias_[i]));
    if (description_.torsion) {
      l.body = SimTK::MobilizedBody::Bushing(rootBody, X_PF, body, X_BM);
      set(Rz, 0, 1); set(Ry, 1, -1); set(Rx, 2, 1); set(Uz, 3, 1); set(Uy, 4, -1); set(Ux, 5, 1);
    } else {
      std::vector<const SimTK::Function*> f{identity(), identity(), zero(), identity(), identity(), identity()};
      std::vector<std::vector<int>> args{{0}, {1}, {}, {2}, {3}, {4}};
      l.body = SimTK::MobilizedBody::FunctionBased(rootBody, X_PF, body, X_BM, 5, f, args);
      set(Rz, 0, 1); set(Ry, 1, -1); set(Uz, 2, 1); set(Uy, 3, -1); set(Ux, 4, 1);
    }
    links_.push_back(l);
  }
  auto* impl = new RodElasticImpl(links_, stiffness_, description_.stiffnessDamping);
  elasticImpl_ = impl;
  elastic_ = SimTK::Force::Custom(forces, impl);
}

double FlexibleRod::getRootAngle(const SimTK::State& s) const {
  if (root_ != RodRoot::Pin) throw std::logic_error("FlexibleRod::getRootAngle: the root is welded");
  return links_[0].body.getOneQ(s, SimTK::MobilizerQIndex(0));
}
double FlexibleRod::getRootRate(const SimTK::State& s) const {
  if (root_ != RodRoot::Pin) throw std::logic_error("FlexibleRod::getRootRate: the root is welded");
  return links_[0].body.getOneU(s, SimTK::MobilizerUIndex(0));
}
void FlexibleRod::setRootAngle(SimTK::State& s, double a) const {
  if (root_ != RodRoot::Pin) throw std::logic_error("FlexibleRod::setRootAngle: the root is welded");
  links_[0].body.setOneQ(s, SimTK::MobilizerQIndex(0), a);
}
void FlexibleRod::setRootRate(SimTK::State& s, double r) const {
  if (root_ != RodRoot::Pin) throw std::logic_error("FlexibleRod::setRootRate: the root is welded");
  links_[0].body.setOneU(s, SimTK::MobilizerUIndex(0), r);
}

double FlexibleRod::getNodeDisplacement(const SimTK::State& s, int node, int dof) const {
  return links_.at(node).getQ(s, dof);
}
double FlexibleRod::getNodeVelocity(const SimTK::State& s, int node, int dof) const {
  return links_.at(node).getU(s, dof);
}
void FlexibleRod::setNodeDisplacement(SimTK::State& s, int node, int dof, double v) const {
  const NodeLink& l = links_.at(node);
  if (!l.carries(dof))
    throw std::invalid_argument("rod '" + description_.name + "': node " + std::to_string(node) +
                                " does not carry " + dofName(dof));
  l.body.setOneQ(s, SimTK::MobilizerQIndex(l.mobility[dof]), l.sign[dof] * v);
}
void FlexibleRod::setNodeVelocity(SimTK::State& s, int node, int dof, double v) const {
  const NodeLink& l = links_.at(node);
  if (!l.carries(dof))
    throw std::invalid_argument("rod '" + description_.name + "': node " + std::to_string(node) +
                                " does not carry " + dofName(dof));
  l.body.setOneU(s, SimTK::MobilizerUIndex(l.mobility[dof]), l.sign[dof] * v);
}

Eigen::MatrixXd FlexibleRod::getNodeDisplacements(const SimTK::State& s) const {
  Eigen::MatrixXd q = Eigen::MatrixXd::Zero(getNumNodes(), 6);
  for (int i = 0; i < getNumNodes(); ++i)
    for (int dof = 0; dof < 6; ++dof) q(i, dof) = links_[i].getQ(s, dof);
  return q;
}

double FlexibleRod::calcPotentialEnergy(const SimTK::State& s) const {
  return dynamic_cast<const RodElasticImpl&>(*elasticImpl_).calcPotentialEnergy(s);
}
double FlexibleRod::calcDissipatedPower(const SimTK::State& s) const {
  return dynamic_cast<const RodElasticImpl&>(*elasticImpl_).dissipatedPower(s);
}

}  // namespace flexmech
