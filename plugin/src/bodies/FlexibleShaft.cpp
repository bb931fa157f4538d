#include "flexmech/bodies/FlexibleShaft.h"

#include "../element/Checks.h"
#include "NodeBodies.h"
#include "NodeMobilizer.h"
#include "flexmech/element/ModalSolver.h"
#include "flexmech/constraints/LinearCoordinateConstraint.h"

#include <Eigen/Cholesky>
#include <algorithm>
#include <array>
#include <cmath>
#include <sstream>
#include <stdexcept>
#include <string>

namespace flexmech {
namespace {

std::string fmt(double v) { return detail::formatValue(v); }

// F frame of every node mobilizer in S: F_x = S_z, F_y = -S_y, F_z = S_x
// (see the header). Symmetric and its own inverse.
const SimTK::Rotation& R_SF() { return detail::getNodeMobilizerRotation(); }
using detail::toMassProperties;
SimTK::Function* identity() { return detail::makeIdentityFunction(); }
SimTK::Function* zero() { return detail::makeZeroFunction(); }

}  // namespace

const char* toString(NodeCoordinates c) {
  switch (c) {
    case NodeCoordinates::LateralTorsion: return "lateral-torsion";
    case NodeCoordinates::Full6: return "full6";
    case NodeCoordinates::LateralOnly: return "lateral-only";
    case NodeCoordinates::TorsionOnly: return "torsion-only";
    case NodeCoordinates::Pinned: return "pinned";
  }
  return "?";
}

std::vector<int> carriedDofs(NodeCoordinates c) {
  switch (c) {
    case NodeCoordinates::LateralTorsion: return {Uy, Uz, Rx, Ry, Rz};
    case NodeCoordinates::Full6: return {Ux, Uy, Uz, Rx, Ry, Rz};
    case NodeCoordinates::LateralOnly: return {Uy, Uz, Ry, Rz};
    case NodeCoordinates::TorsionOnly: return {Rx};
    case NodeCoordinates::Pinned: return {Rx, Ry, Rz};
  }
  return {};
}

ShaftDescription ShaftDescription::uniform(double length, int n, const BeamProperties& p, std::string name) {
  ShaftDescription d;
  d.name = std::move(name);
  d.assignUniform("shaft", length, n, p);
  return d;
}

NodeCoordinates ShaftDescription::getNodeCoordinates(int node) const {
  NodeCoordinates c = coordinates;
  for (const auto& [n, nc] : nodeCoordinates)
    if (n == node) c = nc;
  return c;
}

void ShaftDescription::validate() const {
  validateBeam("shaft");
  const std::string where = describe("shaft");
  for (size_t e = 0; e < elements.size(); ++e) {
    const BeamProperties& p = elements[e];
    const double tol = 1e-12;
    if (std::abs(p.EIy - p.EIz) > tol * std::max(p.EIy, p.EIz) ||
        (std::isfinite(p.kGAy) && std::abs(p.kGAy - p.kGAz) > tol * std::max(p.kGAy, p.kGAz)) ||
        std::abs(p.rhoIy - p.rhoIz) > tol * std::max(p.rhoIy, p.rhoIz))
      throw std::invalid_argument(where + ": element " + std::to_string(e) +
                                  " is not axisymmetric (EIy = " + fmt(p.EIy) + ", EIz = " + fmt(p.EIz) +
                                  " N m^2, kGAy = " + fmt(p.kGAy) + ", kGAz = " + fmt(p.kGAz) +
                                  " N); a spinning shaft's stiffness in the non-rotating frame "
                                  "needs an axisymmetric section");
  }
  for (const ShaftDisk& d : disks) {
    if (d.node < 0 || d.node >= getNumNodes())
      throw std::out_of_range(where + ": disk at node " + std::to_string(d.node) + ", but the shaft has nodes 0.." +
                              std::to_string(getNumNodes() - 1));
    d.disk.validate();
  }
  for (const auto& [n, c] : nodeCoordinates)
    if (n < 0 || n >= getNumNodes())
      throw std::out_of_range(where + ": coordinates set for node " + std::to_string(n) +
                              ", but the shaft has nodes 0.." + std::to_string(getNumNodes() - 1) + " (" + toString(c) +
                              ")");
  if (representation == BeamRepresentation::Modal) {
    if (!nodeCoordinates.empty() || coordinates == NodeCoordinates::Full6 || coordinates == NodeCoordinates::Pinned)
      throw std::invalid_argument(where +
                                  ": a modal shaft carries lateral-torsion, lateral or torsion coordinates, the same "
                                  "at every node (got " +
                                  std::string(toString(coordinates)) +
                                  (nodeCoordinates.empty() ? "" : " with per-node overrides") + ")");
    for (const std::vector<int>* list : {&modalInterfaceNodes, &modalStationBodies, &modalMomentNodes})
      for (int n : *list)
        if (n < 0 || n >= getNumNodes())
          throw std::out_of_range(where + ": modal interface node " + std::to_string(n) + " does not exist (nodes 0.." +
                                  std::to_string(getNumNodes() - 1) + ")");
    if (modalSpinNode >= getNumNodes())
      throw std::out_of_range(where + ": modal spin node " + std::to_string(modalSpinNode) + " does not exist");
  }
}

BeamModel ShaftDescription::toBeamModel() const {
  validate();
  BeamModel m(stations, elements);
  for (const ShaftDisk& d : disks) m.addDisk(d.node, d.disk);
  return m;
}

FlexibleShaft::FlexibleShaft(SimTK::SimbodyMatterSubsystem& matter, SimTK::GeneralForceSubsystem& forces,
                             const ShaftDescription& d, const SimTK::MobilizedBody& parent,
                             const SimTK::Transform& X_PS)
    : FlexibleBeam("shaft", d.name, d.representation), description_(d), X_PS_(X_PS) {
  build(matter, forces, parent);
}

FlexibleShaft::FlexibleShaft(SimTK::SimbodyMatterSubsystem& matter, SimTK::GeneralForceSubsystem& forces,
                             const ShaftDescription& d, const SimTK::Transform& X_GS)
    : FlexibleBeam("shaft", d.name, d.representation), description_(d), X_PS_(X_GS) {
  build(matter, forces, matter.Ground());
}

void FlexibleShaft::build(SimTK::SimbodyMatterSubsystem& matter, SimTK::GeneralForceSubsystem& forces,
                          const SimTK::MobilizedBody& parentIn) {
  description_.validate();
  SimTK::MobilizedBody parent = parentIn;  // handle copy: the same body
  parentIndex_ = parent.getMobilizedBodyIndex();
  const int n = getNumNodes();
  const std::string where = "shaft '" + getName() + "'";

  // Node inertia: the element halves next to the node, then its disks (a
  // modal shaft uses it only for its station bodies' share).
  const MassRepresentation nodeMass = isModal() ? MassRepresentation::RigidHalfElements : description_.mass;
  inertias_ = description_.calcNodeInertias(nodeMass);
  for (const ShaftDisk& sd : description_.disks) {
    NodeInertia disk;
    disk.mass = sd.disk.mass;
    disk.inertiaAboutNode.diagonal() << sd.disk.polarInertia, sd.disk.diametralInertia, sd.disk.diametralInertia;
    inertias_[sd.node] += disk;
  }
  if (isModal()) {
    buildModal(matter, forces, parent);
    return;
  }

  const SimTK::Transform X_BM(R_SF());  // M frame on the node body
  for (int i = 0; i < n; ++i) {
    const NodeCoordinates c = description_.getNodeCoordinates(i);
    const NodeInertia& I = inertias_[i];
    // A carried coordinate without inertia would make Simbody's M singular.
    for (int dof : carriedDofs(c)) {
      const double inertia = dof <= Uz ? I.mass : I.inertiaAboutNode(dof - Rx, dof - Rx);
      if (!(inertia > 0))
        throw std::invalid_argument(where + ": node " + std::to_string(i) + " carries " + dofName(dof) +
                                    " but has no inertia for it (" + fmt(inertia) +
                                    "); choose a mass representation with rotary inertia, add a "
                                    "disk, or do not carry the dof");
    }
    // Simbody would refuse it with an internal error; say which node and why.
    description_.requireRigidNodeInertia("shaft", i, I);
    const SimTK::Body::Rigid body(toMassProperties(I));
    const SimTK::Transform X_PF = X_PS_ * SimTK::Transform(R_SF(), SimTK::Vec3(description_.stations[i], 0, 0));
    NodeLink link;
    auto set = [&](int dof, int mobility, double sign) {
      link.mobility[dof] = mobility;
      link.sign[dof] = sign;
    };
    switch (c) {
      case NodeCoordinates::Full6:
        link.body = SimTK::MobilizedBody::Bushing(parent, X_PF, body, X_BM);
        set(Rz, 0, 1);
        set(Ry, 1, -1);
        set(Rx, 2, 1);
        set(Uz, 3, 1);
        set(Uy, 4, -1);
        set(Ux, 5, 1);
        break;
      case NodeCoordinates::LateralTorsion:
        if (description_.lateralTorsionMobilizer == LateralTorsionMobilizer::BushingWithLockedAxial) {
          SimTK::MobilizedBody::Bushing b(parent, X_PF, body, X_BM);
          SimTK::Constraint::ConstantCoordinate(b, SimTK::MobilizerQIndex(5), 0.0);
          locked_.push_back({b.getMobilizedBodyIndex(), 5, 1});
          link.body = b;
        } else if (description_.lateralTorsionMobilizer == LateralTorsionMobilizer::FunctionBased) {
          std::vector<const SimTK::Function*> f{identity(), identity(), identity(), identity(), identity(), zero()};
          std::vector<std::vector<int>> args{{0}, {1}, {2}, {3}, {4}, {}};
          link.body = SimTK::MobilizedBody::FunctionBased(parent, X_PF, body, X_BM, 5, f, args);
        } else {
          link.body = detail::makeNodeMobilizer(parent, X_PF, body, X_BM, {true, true, true, true, true, false});
        }
        set(Rz, 0, 1);
        set(Ry, 1, -1);
        set(Rx, 2, 1);
        set(Uz, 3, 1);
        set(Uy, 4, -1);
        break;
      case NodeCoordinates::LateralOnly: {
        link.body = detail::makeNodeMobilizer(parent, X_PF, body, X_BM, {true, true, false, true, true, false});
        set(Rz, 0, 1);
        set(Ry, 1, -1);
        set(Uz, 2, 1);
        set(Uy, 3, -1);
        break;
      }
      case NodeCoordinates::TorsionOnly:
        link.body = SimTK::MobilizedBody::Pin(parent, X_PF, body, X_BM);  // about F_z = S_x
        set(Rx, 0, 1);
        break;
      case NodeCoordinates::Pinned:
        link.body = SimTK::MobilizedBody::Gimbal(parent, X_PF, body, X_BM);
        set(Rz, 0, 1);
        set(Ry, 1, -1);
        set(Rx, 2, 1);
        break;
    }
    links_.push_back(link);
  }

  std::vector<Matrix12> K;
  for (int e = 0; e + 1 < n; ++e)
    K.push_back(TimoshenkoElement(description_.stations[e + 1] - description_.stations[e], description_.elements[e])
                    .calcStiffness());
  elastic_ = BeamElasticForce(forces, links_, std::move(K), getName());
  (void)matter;
}

double FlexibleShaft::getStation(int node) const {
  if (node < 0 || node >= getNumNodes())
    throw std::out_of_range("shaft '" + getName() + "': node " + std::to_string(node) + " does not exist (nodes 0.." +
                            std::to_string(getNumNodes() - 1) + ")");
  return description_.stations[node];
}

const SimTK::MobilizedBody& FlexibleShaft::getNodeBody(int node) const {
  getStation(node);
  if (!isModal()) return links_[node].body;
  for (const auto& [n, body] : stationBodies_)
    if (n == node) return body;
  throw std::invalid_argument("shaft '" + getName() + "': node " + std::to_string(node) +
                              " of a modal shaft has no body of its own (list it among the station bodies to "
                              "weld something to it)");
}

SimTK::MobilizedBody& FlexibleShaft::updNodeBody(int node) {
  return const_cast<SimTK::MobilizedBody&>(getNodeBody(node));
}

const SimTK::MobilizedBody& FlexibleShaft::getReferenceBody() const {
  if (!isModal() || reference_.isEmptyHandle())
    throw std::logic_error("shaft '" + getName() + "': only a spinning modal shaft has a reference body");
  return reference_;
}

std::vector<SimTK::MobilizedBody> FlexibleShaft::getBodies() const {
  std::vector<SimTK::MobilizedBody> bodies;
  if (!isModal()) {
    for (const NodeLink& l : links_) bodies.push_back(l.body);
    return bodies;
  }
  if (!reference_.isEmptyHandle()) bodies.push_back(reference_);
  // The blocks share Ground carriers (ModalCarriers.h): list each body once.
  for (const ModalCarriers& b : blocks_)
    for (const SimTK::MobilizedBody& c : b.getCarrierBodies())
      if (std::none_of(bodies.begin(), bodies.end(), [&](const SimTK::MobilizedBody& listed) {
            return listed.getMobilizedBodyIndex() == c.getMobilizedBodyIndex();
          }))
        bodies.push_back(c);
  for (const auto& nb : stationBodies_) bodies.push_back(nb.second);
  return bodies;
}

NodeCoordinates FlexibleShaft::getNodeCoordinates(int node) const {
  getStation(node);
  return description_.getNodeCoordinates(node);
}

const NodeInertia& FlexibleShaft::getNodeInertia(int node) const {
  getStation(node);
  return inertias_[node];
}

MobilityRef FlexibleShaft::getMobility(int node, int dof) const {
  if (!carries(node, dof))
    throw std::invalid_argument("shaft '" + getName() + "': node " + std::to_string(node) + " (" +
                                toString(getNodeCoordinates(node)) + ") does not carry " + dofName(dof));
  if (!links_[node].isSingleCoordinate(dof))
    throw std::invalid_argument("shaft '" + getName() + "': " + dofName(dof) + " of node " + std::to_string(node) +
                                " of a modal shaft is a combination of modal coordinates, not one coordinate");
  const NodeLink& l = links_[node];
  return {l.body.getMobilizedBodyIndex(), l.mobility[dof], l.sign[dof]};
}

std::vector<MobilityRef> FlexibleShaft::getLockedMobilities() const { return locked_; }

void FlexibleShaft::setSpinRate(SimTK::State& s, double omega) const {
  if (!isModal()) {
    for (int i = 0; i < getNumNodes(); ++i)
      if (links_[i].carries(Rx)) setNodeVelocity(s, i, Rx, omega);
    return;
  }
  for (const ModalCarriers& b : blocks_) b.setU(s, Eigen::VectorXd::Zero(b.getNumCoordinates()));
  if (reference_.isEmptyHandle()) return;
  reference_.setOneU(s, SimTK::MobilizerUIndex(0), omega);
  for (const auto& nb : stationBodies_) {
    nb.second.setUToFitLinearVelocity(s, SimTK::Vec3(0));
    nb.second.setOneU(s, SimTK::MobilizerUIndex(2), omega);
  }
}

void FlexibleShaft::setSpinAngle(SimTK::State& s, double angle) const {
  if (!isModal()) {
    for (int i = 0; i < getNumNodes(); ++i)
      if (links_[i].carries(Rx)) setNodeDisplacement(s, i, Rx, angle);
    return;
  }
  for (const ModalCarriers& b : blocks_) b.setQ(s, Eigen::VectorXd::Zero(b.getNumCoordinates()));
  if (reference_.isEmptyHandle()) return;
  reference_.setOneQ(s, SimTK::MobilizerQIndex(0), angle);
  for (const auto& nb : stationBodies_) {
    for (int k = 0; k < 6; ++k) nb.second.setOneQ(s, SimTK::MobilizerQIndex(k), 0);
    nb.second.setOneQ(s, SimTK::MobilizerQIndex(2), angle);
  }
}

const BeamElasticForce& FlexibleShaft::getElasticForce() const {
  if (isModal())
    throw std::logic_error("shaft '" + getName() +
                           "': a modal shaft's elastic force acts on its modal coordinates "
                           "(no element force)");
  return elastic_;
}

const EnergyAccount& FlexibleShaft::getElasticEnergyAccount() const {
  if (isModal()) return modalForce_;
  return elastic_;
}

LinearForceMatrices FlexibleShaft::calcGyroscopicMatrices() const {
  if (isModal())
    throw std::invalid_argument("shaft '" + getName() +
                                "': a modal shaft's gyroscopic terms act on modal "
                                "coordinates; linearize it by finite differences");
  LinearForceMatrices m;
  std::vector<double> polar;
  for (int i = 0; i < getNumNodes(); ++i) {
    const NodeLink& l = links_[i];
    if (!(l.carries(Rx) && l.carries(Ry) && l.carries(Rz))) continue;
    m.dofs.push_back({l.body.getMobilizedBodyIndex(), l.mobility[Ry], l.sign[Ry]});
    m.dofs.push_back({l.body.getMobilizedBodyIndex(), l.mobility[Rz], l.sign[Rz]});
    polar.push_back(inertias_[i].inertiaAboutNode(0, 0));
  }
  const int size = static_cast<int>(m.dofs.size());
  m.K = Eigen::MatrixXd::Zero(size, size);
  m.C = Eigen::MatrixXd::Zero(size, size);
  for (size_t k = 0; k < polar.size(); ++k) {
    m.C(2 * k, 2 * k + 1) = polar[k];
    m.C(2 * k + 1, 2 * k) = -polar[k];
  }
  return m;
}

}  // namespace flexmech

namespace flexmech {

void FlexibleShaft::buildModal(SimTK::SimbodyMatterSubsystem& matter, SimTK::GeneralForceSubsystem& forces,
                               const SimTK::MobilizedBody& parentIn) {
  SimTK::MobilizedBody parent = parentIn;
  const std::string where = "shaft '" + getName() + "'";
  if (parentIndex_ != SimTK::GroundIndex)
    throw std::invalid_argument(where +
                                ": a modal shaft's frame must be fixed in Ground (its carriers and "
                                "modes are in the non-rotating frame S)");
  const ShaftDescription& d = description_;
  const bool lateral = d.coordinates != NodeCoordinates::TorsionOnly;
  const bool torsion = d.coordinates != NodeCoordinates::LateralOnly;
  const BasisMesh mesh = makeBasisMesh(d.stations, d.elements, d.modal.basisElements);
  BeamModel model = mesh.toBeamModel();
  for (const ShaftDisk& sd : d.disks) model.addDisk(mesh.nodeOf[sd.node], sd.disk);

  BeamModel lateralModel = model, torsionModel = model, freeTorsion = model;
  lateralModel.setCarriedDofs({Uy, Uz, Ry, Rz});
  torsionModel.setCarriedDofs({Rx});
  freeTorsion.setCarriedDofs({Rx});
  if (torsion && d.modalSpinNode >= 0) torsionModel.fix(mesh.nodeOf[d.modalSpinNode], Rx);
  SystemMatrices lat = lateralModel.assemble(MassRepresentation::Consistent);
  SystemMatrices tor = torsionModel.assemble(MassRepresentation::Consistent);
  SystemMatrices spin = freeTorsion.assemble(MassRepresentation::Consistent);

  // Station bodies take a share of their node's diagonal mass entries, which
  // the basis gives up (10 %, halved until the basis mass stays positive
  // definite), so the total inertia is unchanged.
  std::vector<std::array<double, 6>> stationShares;
  for (int node : d.modalStationBodies) {
    std::array<double, 6> take{};
    for (double fraction = 0.1;; fraction /= 2) {
      SystemMatrices l = lat, t = tor, f = spin;
      for (int dof : {Uy, Uz, Ry, Rz, Rx}) {
        SystemMatrices& sys = dof == Rx ? f : l;
        const int i = sys.indexOf(mesh.nodeOf[node], dof);
        take[dof] = i >= 0 ? fraction * sys.M(i, i) : 0.0;
        if (dof == Rx) take[dof] = std::min(take[dof], take[Ry] + take[Rz]);  // a valid rigid-body inertia
        if (i >= 0) sys.M(i, i) -= take[dof];
        const int j = t.indexOf(mesh.nodeOf[node], Rx);
        if (dof == Rx && j >= 0) t.M(j, j) -= take[dof];
      }
      if (Eigen::LLT<MatrixXd>(l.M).info() == Eigen::Success && Eigen::LLT<MatrixXd>(f.M).info() == Eigen::Success &&
          Eigen::LLT<MatrixXd>(t.M).info() == Eigen::Success) {
        lat = std::move(l);
        tor = std::move(t);
        spin = std::move(f);
        break;
      }
      if (fraction < 1e-6)
        throw std::logic_error(where + ": no inertia share for the station body at node " + std::to_string(node));
    }
    stationShares.push_back(take);
  }

  // How many modes each block carries (elastic ones; lateral rigid modes always).
  auto elastic = [](const SystemMatrices& sys) {
    const Eigen::VectorXd w = calcUndampedModes(sys.M, sys.K).omega;
    const double rigid = rigidModeThreshold(w.maxCoeff());
    int first = 0;
    while (first < w.size() && w(first) <= rigid) ++first;
    return Eigen::VectorXd(w.tail(w.size() - first));
  };
  std::vector<Eigen::VectorXd> frequencies{lateral ? elastic(lat) : Eigen::VectorXd(0),
                                           torsion ? elastic(tor) : Eigen::VectorXd(0)};
  const std::vector<int> counts = selectModeCounts(frequencies, d.modal, where);
  const double residualLimit = calcStaticCorrectionLimit(frequencies, counts, d.modal);
  ModalBasisOptions lo, to;
  lo.numModes = counts[0];
  to.numModes = counts[1];
  to.keepRigidModes = false;  // the reference body carries the rigid spin
  if (d.modal.staticCorrections) {
    std::vector<int> interface = d.modalInterfaceNodes;
    interface.insert(interface.end(), d.modalStationBodies.begin(), d.modalStationBodies.end());
    interface.insert(interface.end(), d.modalMomentNodes.begin(), d.modalMomentNodes.end());
    auto listed = [](const std::vector<int>& v, int n) { return std::find(v.begin(), v.end(), n) != v.end(); };
    std::sort(interface.begin(), interface.end());
    interface.erase(std::unique(interface.begin(), interface.end()), interface.end());
    for (int node : interface) {
      const int b = mesh.nodeOf[node];
      lo.staticCorrections.push_back({b, Uy});
      lo.staticCorrections.push_back({b, Uz});
      if (listed(d.modalStationBodies, node) || listed(d.modalMomentNodes, node)) {
        lo.staticCorrections.push_back({b, Ry});
        lo.staticCorrections.push_back({b, Rz});
      }
      if (node != d.modalSpinNode) to.staticCorrections.push_back({b, Rx});
    }
  }

  // The reference body: a Pin about S_x holding the shaft's polar inertia.
  if (torsion) {
    const Eigen::VectorXd ones = Eigen::VectorXd::Ones(spin.M.rows());
    const double J = ones.dot(spin.M * ones);
    double mass = 0;
    for (size_t e = 0; e < mesh.elements.size(); ++e)
      mass += mesh.elements[e].rhoA * (mesh.stations[e + 1] - mesh.stations[e]);
    for (const ShaftDisk& sd : d.disks) mass += sd.disk.mass;
    reference_ = SimTK::MobilizedBody::Pin(
        parent, X_PS_ * SimTK::Transform(R_SF()),
        SimTK::Body::Rigid(SimTK::MassProperties(mass, SimTK::Vec3(0), SimTK::Inertia(J, J, J))),
        SimTK::Transform(R_SF()));
  }
  // Both blocks draw from one pool of Ground carriers (ModalCarriers.h), so
  // only the shaft's last one or two coordinates need a body each.
  const bool torsionKept = torsion && (to.numModes > 0 || !to.staticCorrections.empty());
  ModalBasis lateralBasis = lateral ? ModalBasis(lat, lo) : ModalBasis();
  ModalBasis torsionBasis = torsionKept ? ModalBasis(tor, to) : ModalBasis();
  GroundCarrierPool pool(matter, lateralBasis.getNumCoordinates() + torsionBasis.getNumCoordinates());
  blocks_.reserve(2);
  int lateralBlock = -1, torsionBlock = -1;
  std::vector<const ModalCarriers*> forceBlocks;
  std::vector<bool> gyroscopic;
  if (lateral) {  // never empty: the four rigid modes
    lateralBlock = static_cast<int>(blocks_.size());
    blocks_.emplace_back(std::move(lateralBasis), pool, residualLimit);
    gyroscopic.push_back(torsion);
  }
  if (torsionKept) {
    torsionBlock = static_cast<int>(blocks_.size());
    blocks_.emplace_back(std::move(torsionBasis), pool, residualLimit);
    gyroscopic.push_back(false);
  }
  if (!pool.isFull()) throw std::logic_error(where + ": Ground carrier slots left free");
  for (const ModalCarriers& b : blocks_) forceBlocks.push_back(&b);
  modalForce_ = ModalElasticForce(forces, forceBlocks, gyroscopic, reference_, 0);

  for (int i = 0; i < getNumNodes(); ++i) {
    NodeLink link;
    link.body = torsion ? reference_ : parent;
    if (torsion) {
      link.mobility[Rx] = 0;
      link.sign[Rx] = 1;
      if (torsionBlock >= 0) link.modal[Rx] = blocks_[torsionBlock].calcTerms(mesh.nodeOf[i], Rx);
    }
    if (lateralBlock >= 0)
      for (int dof : {Uy, Uz, Ry, Rz}) link.modal[dof] = blocks_[lateralBlock].calcTerms(mesh.nodeOf[i], dof);
    links_.push_back(std::move(link));
  }

  // Station bodies: Full6 node bodies slaved to the node's dofs.
  for (size_t k = 0; k < d.modalStationBodies.size(); ++k) {
    const int node = d.modalStationBodies[k];
    const std::array<double, 6>& I = stationShares[k];
    const SimTK::Body::Rigid body(SimTK::MassProperties(I[Uy], SimTK::Vec3(0), SimTK::Inertia(I[Rx], I[Ry], I[Rz])));
    SimTK::MobilizedBody::Bushing b(parent, X_PS_ * SimTK::Transform(R_SF(), SimTK::Vec3(d.stations[node], 0, 0)), body,
                                    SimTK::Transform(R_SF()));
    const NodeLink& l = links_[node];
    // Bushing coordinates (the Full6 table above): q0 = Gamma, q1 = -B, q2 = phi, q3 = W, q4 = -V, q5 = u.
    const std::pair<int, double> table[6] = {{Rz, 1}, {Ry, -1}, {Rx, 1}, {Uz, 1}, {Uy, -1}, {Ux, 1}};
    std::vector<std::vector<LinearCoordinateConstraint::Term>> equations;
    for (int k = 0; k < 6; ++k) {
      const auto [dof, sign] = table[k];
      std::vector<LinearCoordinateConstraint::Term> eq{{b, k, sign}};  // sign * q_k - dof(modal) = 0
      if (l.mobility[dof] >= 0) eq.push_back({l.body, l.mobility[dof], -l.sign[dof]});
      for (const ModalTerm& t : l.modal[dof]) eq.push_back({t.carrier, t.mobility, -t.coefficient});
      equations.push_back(std::move(eq));
    }
    LinearCoordinateConstraint(matter, equations);
    stationBodies_.emplace_back(node, b);
  }
}

}  // namespace flexmech
