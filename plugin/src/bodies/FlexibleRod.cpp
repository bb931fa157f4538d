#include "flexmech/bodies/FlexibleRod.h"

#include "../bodies/NodeBodies.h"
#include "../bodies/NodeMobilizer.h"

#include <cmath>
#include <sstream>
#include <stdexcept>

#include "flexmech/element/ModalSolver.h"
#include "flexmech/element/TimoshenkoElement.h"

namespace flexmech {
namespace {

// M frame of the node mobilizers in F: M_x = F_z, M_y = -F_y, M_z = F_x.
const SimTK::Rotation& R_FM() { return detail::getNodeMobilizerRotation(); }
using detail::toMassProperties;

constexpr int kAll[6] = {Ux, Uy, Uz, Rx, Ry, Rz};

std::string num(double v) {
  std::ostringstream o;
  o.precision(12);
  o << v;
  return o.str();
}

}  // namespace

RodDescription RodDescription::uniform(double length, int n, const BeamProperties& p, std::string name) {
  RodDescription d;
  d.name = std::move(name);
  d.assignUniform("rod", length, n, p);
  return d;
}

void RodDescription::validate() const {
  validateBeam("rod");
  const std::string w = describe("rod");
  if (stations[0] != 0)
    throw std::invalid_argument(w + ": the first station is the pivot A and must be 0 (got " + num(stations[0]) + ")");
  if (representation == BeamRepresentation::Modal) {
    if (torsion) throw std::invalid_argument(w + ": a modal rod carries no torsion (torsion = true needs node bodies)");
    if (!(modalSupportStation >= 0 && modalSupportStation < stations.back()))
      throw std::invalid_argument(w + ": the modal basis support station must lie on the rod (got " +
                                  num(modalSupportStation) + " m)");
  }
  if (!(stiffnessDamping >= 0) || !std::isfinite(stiffnessDamping))
    throw std::invalid_argument(w + ": stiffness damping must be >= 0 (got " + num(stiffnessDamping) + ")");
}

BeamModel RodDescription::toBeamModel() const {
  validate();
  return BeamModel(stations, elements);
}

FlexibleRod::FlexibleRod(SimTK::SimbodyMatterSubsystem& matter, SimTK::GeneralForceSubsystem& forces,
                         const RodDescription& d, const SimTK::MobilizedBody& parent, const SimTK::Transform& X_PA,
                         RodRoot root)
    : FlexibleBeam("rod", d.name, d.representation), description_(d), root_(root) {
  description_.validate();
  if (isModal())
    buildModal(matter, forces, parent, X_PA);
  else
    buildNodes(forces, parent, X_PA);
}

namespace {
SimTK::MobilizedBody makeRoot(SimTK::MobilizedBody& parent, const SimTK::Transform& X_PA,
                              const SimTK::MassProperties& mass, RodRoot root) {
  if (root == RodRoot::Pin)
    return SimTK::MobilizedBody::Pin(parent, X_PA, SimTK::Body::Rigid(mass), SimTK::Transform());
  return SimTK::MobilizedBody::Weld(parent, X_PA, SimTK::Body::Rigid(mass), SimTK::Transform());
}
}  // namespace

void FlexibleRod::buildNodes(SimTK::GeneralForceSubsystem& forces, const SimTK::MobilizedBody& parentIn,
                             const SimTK::Transform& X_PA) {
  SimTK::MobilizedBody parent = parentIn;
  nodeStations_ = description_.stations;
  nodeElements_ = description_.elements;
  const int n = getNumNodes();
  inertias_ = description_.calcNodeInertias();
  for (int e = 0; e + 1 < n; ++e)
    stiffness_.push_back(
        TimoshenkoElement(description_.stations[e + 1] - description_.stations[e], description_.elements[e])
            .calcStiffness());
  // Simbody would refuse these with an internal error.
  for (int i = 0; i < n; ++i) description_.requireRigidNodeInertia("rod", i, inertias_[i]);
  for (int i = 1; i < n; ++i) {
    const NodeInertia& I = inertias_[i];
    if (!(I.mass > 0 && I.inertiaAboutNode(1, 1) > 0 && I.inertiaAboutNode(2, 2) > 0 &&
          (!description_.torsion || I.inertiaAboutNode(0, 0) > 0)))
      throw std::invalid_argument("rod '" + description_.name + "': node " + std::to_string(i) +
                                  " has no mass or no rotary inertia for its tilts; choose a mass "
                                  "representation with rotary inertia");
  }
  NodeLink rootLink;
  rootLink.body = makeRoot(parent, X_PA, toMassProperties(inertias_[0]), root_);
  links_.push_back(rootLink);
  SimTK::MobilizedBody rootBody = rootLink.body;
  const SimTK::Transform X_BM(R_FM());
  for (int i = 1; i < n; ++i) {
    NodeLink l;
    auto set = [&](int dof, int mobility, double sign) {
      l.mobility[dof] = mobility;
      l.sign[dof] = sign;
    };
    const SimTK::Transform X_PF(R_FM(), SimTK::Vec3(description_.stations[i], 0, 0));
    const SimTK::Body::Rigid body(toMassProperties(inertias_[i]));
    if (description_.torsion) {
      l.body = SimTK::MobilizedBody::Bushing(rootBody, X_PF, body, X_BM);
      set(Rz, 0, 1);
      set(Ry, 1, -1);
      set(Rx, 2, 1);
      set(Uz, 3, 1);
      set(Uy, 4, -1);
      set(Ux, 5, 1);
    } else {
      l.body = detail::makeNodeMobilizer(rootBody, X_PF, body, X_BM, {true, true, false, true, true, true});
      set(Rz, 0, 1);
      set(Ry, 1, -1);
      set(Uz, 2, 1);
      set(Uy, 3, -1);
      set(Ux, 4, 1);
    }
    links_.push_back(l);
  }
  elastic_ = BeamElasticForce(forces, links_, stiffness_, description_.name, description_.stiffnessDamping);
}

void FlexibleRod::buildModal(SimTK::SimbodyMatterSubsystem& matter, SimTK::GeneralForceSubsystem& forces,
                             const SimTK::MobilizedBody& parentIn, const SimTK::Transform& X_PA) {
  SimTK::MobilizedBody parent = parentIn;
  const std::string where = "rod '" + description_.name + "'";
  const ModalOptions& o = description_.modal;
  const double support =
      description_.modalSupportStation > 0 ? description_.modalSupportStation : 0.5 * description_.getLength();
  // Out of plane the joint clamps w and beta at the pin's station, which slides
  // over [l_g - l_c, l_g + l_c]; static shapes at l_g alone are exact only there,
  // so K > 1 spreads their stations evenly over that range (ends included).
  const int K = description_.outOfPlaneCorrectionStations;
  const double l_c = description_.modalPinRange;
  const std::string key = "out_of_plane_corrections";
  if (K < 1)
    throw ModalOptionError(key,
                           where + ": out-of-plane correction stations must be >= 1 (got " + std::to_string(K) + ")");
  if (K > o.basisElements)  // checked before the stations are made: each needs a node of the basis mesh
    throw ModalOptionError(key, where + ": " + std::to_string(K) + " out-of-plane correction stations need a node " +
                                    "each on the basis mesh of " + std::to_string(o.basisElements) +
                                    " elements; use fewer or refine basis_elements");
  if (!(l_c >= 0) || !std::isfinite(l_c))
    throw std::invalid_argument(where + ": the modal pin range must be finite and >= 0 (got " + num(l_c) + " m)");
  std::vector<double> corrections{support};
  if (K > 1) {
    if (!o.staticCorrections)
      throw ModalOptionError(
          key, where + ": " + std::to_string(K) + " out-of-plane correction stations need static_corrections = true");
    if (!(l_c > 0))
      throw ModalOptionError(key, where + ": " + std::to_string(K) +
                                      " out-of-plane correction stations need the joint's range (modalPinRange, the "
                                      "crank length l_c; got 0)");
    if (!(support - l_c > 0 && support + l_c < description_.getLength()))
      throw ModalOptionError(key, where + ": the joint's range [" + num(support - l_c) + ", " + num(support + l_c) +
                                      "] m does not lie within the rod (0, " + num(description_.getLength()) + ") m");
    corrections.clear();
    for (int k = 0; k < K; ++k) corrections.push_back(support - l_c + 2 * l_c * k / (K - 1));
  }
  std::vector<double> extra = corrections;
  extra.push_back(support);
  BasisMesh mesh;
  try {
    mesh = makeBasisMesh(description_.stations, description_.elements, o.basisElements, extra);
  } catch (const ModalOptionError& e) {
    if (K == 1) throw;
    throw ModalOptionError(key, where + ": " + std::to_string(K) + " out-of-plane correction stations need a node " +
                                    "each on the basis mesh, which cannot hold them: " + e.what());
  }
  nodeStations_ = mesh.stations;
  nodeElements_ = mesh.elements;
  const int sup = mesh.findNode(support);

  // In plane: hinged at A (the rigid rotation r) and, for the basis, supported at l_g.
  BeamModel hinged = mesh.toBeamModel();
  hinged.setCarriedDofs({Uy, Rz});
  hinged.fix(0, Uy);
  BeamModel chord = hinged;
  chord.fix(sup, Uy);
  // Out of plane: clamped at A.
  BeamModel clamped = mesh.toBeamModel();
  clamped.setCarriedDofs({Uz, Ry});
  clamped.fix(0, {Uz, Ry});
  SystemMatrices inPlane = chord.assemble(MassRepresentation::Consistent);
  SystemMatrices outOfPlane = clamped.assemble(MassRepresentation::Consistent);
  inPlane.C = description_.stiffnessDamping * inPlane.K;
  outOfPlane.C = description_.stiffnessDamping * outOfPlane.K;

  const std::vector<Eigen::VectorXd> frequencies{calcUndampedModes(inPlane.M, inPlane.K).omega,
                                                 calcUndampedModes(outOfPlane.M, outOfPlane.K).omega};
  // Stations very close together make elements so short that the out-of-plane
  // model (clamped at A: no rigid mode) has modes below the rigid-mode threshold
  // (1e-6 of its highest; ModalBasis would take them for rigid ones). Measured on
  // the paper's rod: 1e-4 m apart passes (K = 17 over its l_c = 6 mm: 7.5e-4 m), 1e-5 m not.
  if (K > 1 && frequencies[1](0) <= rigidModeThreshold(frequencies[1].maxCoeff()))
    throw ModalOptionError(key, where + ": " + std::to_string(K) + " out-of-plane correction stations " +
                                    num(2 * l_c / (K - 1)) + " m apart make basis elements so short that the " +
                                    "model's modes cannot be told from rigid ones (highest " +
                                    num(frequencies[1].maxCoeff()) + " rad/s); use fewer stations");
  const std::vector<int> counts = selectModeCounts(frequencies, o, where);
  const double residualLimit = calcStaticCorrectionLimit(frequencies, counts, o);
  ModalBasisOptions ip, op;
  ip.numModes = counts[0];
  op.numModes = counts[1];
  if (o.staticCorrections)
    for (double x : corrections)
      for (int dof : {Uz, Ry}) op.staticCorrections.push_back({mesh.findNode(x), dof});
  // Shapes at stations 2 l_c / (K - 1) apart are nearly dependent in displacement
  // (ModalBasis.h); K = 1 keeps the default test (its two shapes pass either).
  op.energyIndependence = K > 1;

  // Rocker: the rod's inertia about A less what the in-plane carriers hold.
  const SystemMatrices h = hinged.assemble(MassRepresentation::Consistent);
  Eigen::VectorXd r(h.M.rows());
  for (Eigen::Index i = 0; i < r.size(); ++i)
    r(i) = h.coordinates[i].dof == Uy ? mesh.stations[h.coordinates[i].node] : 1.0;
  const double J_A = r.dot(h.M * r);
  double rodMass = 0;
  for (size_t e = 0; e < mesh.elements.size(); ++e)
    rodMass += mesh.elements[e].rhoA * (mesh.stations[e + 1] - mesh.stations[e]);

  std::vector<double> L;
  double Jcarriers = 0;
  ModalBasis inPlaneBasis;
  if (ip.numModes > 0) {
    inPlaneBasis = ModalBasis(inPlane, ip);
    const ModalBasis& basis = inPlaneBasis;
    for (int k = 0; k < basis.getNumCoordinates(); ++k) {
      Eigen::VectorXd phi = Eigen::VectorXd::Zero(r.size());
      for (Eigen::Index i = 0; i < r.size(); ++i) {
        const int j = inPlane.indexOf(h.coordinates[i].node, h.coordinates[i].dof);
        if (j >= 0) phi(i) = basis.getShapes()(j, k);
      }
      L.push_back(r.dot(h.M * phi));
      Jcarriers += L.back() * L.back();
    }
  }
  const double Jrocker = J_A - Jcarriers;
  if (!(Jrocker > 1e-9 * J_A))
    throw std::logic_error(where +
                           ": the modal carriers hold all of the rod's inertia about A (Bessel's "
                           "inequality violated: " +
                           num(J_A) + " kg m^2 against " + num(Jcarriers) + ")");
  NodeLink rootLink;
  rootLink.body =
      makeRoot(parent, X_PA,
               SimTK::MassProperties(rodMass, SimTK::Vec3(0), SimTK::Inertia(1e-6 * Jrocker, Jrocker, Jrocker)), root_);
  SimTK::MobilizedBody rocker = rootLink.body;

  blocks_.reserve(2);
  const SimTK::Rotation alongY(SimTK::Pi / 2, SimTK::ZAxis), alongZ(-SimTK::Pi / 2, SimTK::YAxis);
  std::vector<const ModalCarriers*> forceBlocks;
  if (ip.numModes > 0) {
    blocks_.emplace_back(matter, std::move(inPlaneBasis), rocker,
                         [&](int k) { return SimTK::Transform(alongY, SimTK::Vec3(L[k], 0, 0)); });
  }
  const int inPlaneBlock = ip.numModes > 0 ? 0 : -1;
  int outOfPlaneBlock = -1;
  if (op.numModes > 0 || !op.staticCorrections.empty()) {
    outOfPlaneBlock = static_cast<int>(blocks_.size());
    ModalBasis basis(outOfPlane, op);
    if (parent.getMobilizedBodyIndex() == SimTK::GroundIndex) {
      // Out of plane the shapes have no part along the rigid rotation (L_k = 0) and
      // their carriers slide along the pin's axis F_z through A, which a rocker pinned
      // (or welded) to Ground keeps fixed in Ground: they do not see its motion, so,
      // as a shaft's, they are abstract coordinates on pooled Ground bodies
      // (ModalCarriers.h): the paper's rod, 8 modes (4 + 4) and K = 1 (2 shapes):
      // 6 bodies of Sliders on the rocker become 2 Translations.
      GroundCarrierPool pool(matter, basis.getNumCoordinates());
      blocks_.emplace_back(std::move(basis), pool, residualLimit);
      if (!pool.isFull()) throw std::logic_error(where + ": out-of-plane carrier slots left unused");
    } else {
      blocks_.emplace_back(
          matter, std::move(basis), rocker, [&](int) { return SimTK::Transform(alongZ); }, residualLimit);
    }
  }
  for (const ModalCarriers& b : blocks_) forceBlocks.push_back(&b);

  for (int i = 0; i < getNumNodes(); ++i) {
    NodeLink link;
    link.body = rocker;
    if (inPlaneBlock >= 0)
      for (int dof : {Uy, Rz}) link.modal[dof] = blocks_[inPlaneBlock].calcTerms(i, dof);
    if (outOfPlaneBlock >= 0)
      for (int dof : {Uz, Ry}) link.modal[dof] = blocks_[outOfPlaneBlock].calcTerms(i, dof);
    links_.push_back(std::move(link));
  }
  links_[0].body = rocker;
  modalForce_ =
      ModalElasticForce(forces, forceBlocks, std::vector<bool>(forceBlocks.size(), false), SimTK::MobilizedBody(), 0);
}

// Every node accessor goes through FlexibleBeam::getNodeLink, whose range check
// names the rod (one node link per entry of nodeStations_, either representation).
double FlexibleRod::getStation(int node) const {
  getNodeLink(node);
  return nodeStations_[node];
}

const SimTK::MobilizedBody& FlexibleRod::getNodeBody(int node) const {
  const NodeLink& link = getNodeLink(node);
  if (isModal())
    throw std::invalid_argument("rod '" + description_.name +
                                "': a modal rod has no node bodies (its bodies are "
                                "the rocker and the modal carriers; see getBodies)");
  return link.body;
}

const NodeInertia& FlexibleRod::getNodeInertia(int node) const {
  getNodeLink(node);
  if (isModal()) throw std::invalid_argument("rod '" + description_.name + "': a modal rod has no node inertia");
  return inertias_[node];
}

std::vector<SimTK::MobilizedBody> FlexibleRod::getBodies() const {
  std::vector<SimTK::MobilizedBody> bodies;
  if (!isModal()) {
    for (const NodeLink& l : links_) bodies.push_back(l.body);
    return bodies;
  }
  bodies.push_back(links_[0].body);
  for (const ModalCarriers& b : blocks_)
    for (const SimTK::MobilizedBody& c : b.getCarrierBodies()) bodies.push_back(c);
  return bodies;
}

void FlexibleRod::setUndeformed(SimTK::State& s) const {
  if (isModal()) {
    for (const ModalCarriers& b : blocks_) {
      b.setQ(s, Eigen::VectorXd::Zero(b.getNumCoordinates()));
      b.setU(s, Eigen::VectorXd::Zero(b.getNumCoordinates()));
    }
    return;
  }
  for (int i = 1; i < getNumNodes(); ++i)
    for (int dof : kAll) {
      if (!links_[i].carries(dof)) continue;
      setNodeDisplacement(s, i, dof, 0);
      setNodeVelocity(s, i, dof, 0);
    }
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

double FlexibleRod::calcPotentialEnergy(const SimTK::State& s) const {
  if (isModal()) return modalForce_.calcPotentialEnergy(s);
  return elastic_.calcPotentialEnergy(s);
}
double FlexibleRod::calcDissipatedPower(const SimTK::State& s) const {
  if (isModal()) return modalForce_.calcDissipatedPower(s);
  return elastic_.calcDissipatedPower(s);
}

const BeamElasticForce& FlexibleRod::getElasticForce() const {
  if (isModal())
    throw std::logic_error("rod '" + description_.name +
                           "': a modal rod's elastic force acts on its modal coordinates (no element force)");
  return elastic_;
}

}  // namespace flexmech
