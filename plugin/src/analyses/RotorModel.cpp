#include "flexmech/analyses/RotorModel.h"

#include <cmath>
#include <map>
#include <sstream>
#include <stdexcept>
#include <string>

namespace flexmech {

int LinearizedRotor::indexOf(int shaft, int node, int dof) const {
  for (size_t i = 0; i < coordinates.size(); ++i)
    if (coordinates[i].shaft == shaft && coordinates[i].node == node && coordinates[i].dof == dof)
      return static_cast<int>(i);
  return -1;
}

RotorModel::RotorModel(const SimTK::MultibodySystem& system) : system_(system) {}

int RotorModel::addShaft(const FlexibleShaft& shaft, double ratio) {
  if (!std::isfinite(ratio))
    throw std::invalid_argument("RotorModel::addShaft: speed ratio of shaft '" + shaft.getName() +
                                "' must be finite (got " + std::to_string(ratio) + ")");
  shafts_.push_back({shaft, ratio});
  if (!shaft.isModal()) forces_.push_back([f = shaft.getElasticForce()]() { return f.calcLinearMatrices(); });
  return static_cast<int>(shafts_.size()) - 1;
}

void RotorModel::addBearing(const Bearing& b) {
  forces_.push_back([b]() { return b.calcLinearMatrices(); });
}

void RotorModel::addGearMesh(const GearMesh& g) {
  forces_.push_back([g]() { return g.calcLinearMatrices(); });
}

void RotorModel::addLinearForce(std::function<LinearForceMatrices()> m) {
  forces_.push_back(std::move(m));
}

void RotorModel::setDrive(const Drive& drive, double ratio) {
  if (!std::isfinite(ratio))
    throw std::invalid_argument("RotorModel::setDrive: speed ratio must be finite (got " +
                                std::to_string(ratio) + ")");
  drive_ = drive;
  driveRatio_ = ratio;
}

void RotorModel::setFiniteDifferenceSteps(double q, double u) {
  if (!(q > 0) || !(u > 0) || !std::isfinite(q) || !std::isfinite(u))
    throw std::invalid_argument("RotorModel::setFiniteDifferenceSteps: steps must be positive (got " +
                                std::to_string(q) + ", " + std::to_string(u) + ")");
  qStep_ = q;
  uStep_ = u;
}

SimTK::State RotorModel::calcSteadySpinState(double speed) const {
  if (!std::isfinite(speed))
    throw std::invalid_argument("RotorModel: speed must be finite (got " + std::to_string(speed) + ")");
  // Realized here, not at construction, so bodies and forces may be added
  // after the model was made.
  if (!system_.systemTopologyHasBeenRealized()) system_.realizeTopology();
  SimTK::State s = system_.getDefaultState();
  s.setTime(0);
  for (const ShaftEntry& e : shafts_) e.shaft.setSpinRate(s, e.ratio * speed);
  if (drive_.getKind() == Drive::Kind::PrescribedSpeed) drive_.setSpeed(s, driveRatio_ * speed);
  system_.realize(s, SimTK::Stage::Velocity);
  return s;
}

namespace {

SimTK::Vector residual(const SimTK::MultibodySystem& system, const SimTK::State& s) {
  system.realize(s, SimTK::Stage::Dynamics);
  SimTK::Vector r;
  system.getMatterSubsystem().calcResidualForceIgnoringConstraints(
      s, system.getMobilityForces(s, SimTK::Stage::Dynamics),
      system.getRigidBodyForces(s, SimTK::Stage::Dynamics), SimTK::Vector(s.getNU(), 0.0), r);
  return r;
}

}  // namespace

LinearizedRotor RotorModel::linearize(double speed, LinearizationMethod method) const {
  const SimTK::SimbodyMatterSubsystem& matter = system_.getMatterSubsystem();
  SimTK::State s = calcSteadySpinState(speed);

  // Constraints the model accounts for.
  std::map<std::pair<int, int>, bool> held;
  int known = 0;
  for (const ShaftEntry& e : shafts_)
    for (const MobilityRef& m : e.shaft.getLockedMobilities()) {
      held[{int(m.body), m.mobility}] = true;
      ++known;
    }
  for (const MobilityRef& m : drive_.getPrescribedMobilities()) {
    held[{int(m.body), m.mobility}] = true;
    ++known;
  }
  int enabled = 0;
  for (SimTK::ConstraintIndex c(0); c < matter.getNumConstraints(); ++c)
    if (!matter.getConstraint(c).isDisabled(s)) ++enabled;
  if (enabled != known)
    throw std::invalid_argument("RotorModel::linearize: the system has " + std::to_string(enabled) +
                                " enabled constraints but the model accounts for " +
                                std::to_string(known) +
                                " (locked axial coordinates and a prescribed-speed drive); "
                                "linearize a machine with its own constraints with "
                                "linearizeConstrained (flexmech/analyses/ConstrainedLinearization.h)");

  // Physical labels of shaft coordinates, keyed by (body, mobility).
  std::map<std::pair<int, int>, RotorCoordinate> label;
  for (int si = 0; si < getNumShafts(); ++si) {
    const FlexibleShaft& sh = shafts_[si].shaft;
    for (int node = 0; node < sh.getNumNodes(); ++node)
      for (int dof = 0; dof < kDofsPerNode; ++dof)
        if (sh.getNodeLink(node).isSingleCoordinate(dof)) {  // a modal shaft's carriers stay unlabelled
          RotorCoordinate c;
          c.shaft = si;
          c.node = node;
          c.dof = dof;
          c.mobility = sh.getMobility(node, dof);
          label[{int(c.mobility.body), c.mobility.mobility}] = c;
        }
  }

  // A modal shaft's carriers and reference body: labelled by the kind of motion.
  for (int si = 0; si < getNumShafts(); ++si) {
    const FlexibleShaft& sh = shafts_[si].shaft;
    if (!sh.isModal()) continue;
    const auto& blocks = sh.getModalBlocks();
    if (sh.getNodeLink(0).carries(Rx)) {  // the reference body: the rigid spin
      RotorCoordinate c;
      c.shaft = si;
      c.dof = Rx;
      c.mobility = {sh.getReferenceBody().getMobilizedBodyIndex(), 0, 1.0};
      label.emplace(std::pair{int(c.mobility.body), 0}, c);
    }
    for (size_t b = 0; b < blocks.size(); ++b)
      for (int k = 0; k < blocks[b].getNumCoordinates(); ++k) {
        RotorCoordinate c;
        c.shaft = si;
        c.dof = blocks[b].getBasis().getModelCoordinates().front().dof == Rx ? Rx : Uy;
        const CarrierCoordinate& carrier = blocks[b].getCoordinate(k);
        c.mobility = {carrier.body.getMobilizedBodyIndex(), carrier.mobility, 1.0};
        label.emplace(std::pair{int(c.mobility.body), carrier.mobility}, c);
      }
  }
  LinearizedRotor lin;
  lin.speed = speed;
  std::vector<int> qIndex;
  for (SimTK::MobilizedBodyIndex b(1); b < matter.getNumBodies(); ++b) {
    const SimTK::MobilizedBody& mb = matter.getMobilizedBody(b);
    if (mb.getNumQ(s) != mb.getNumU(s))
      throw std::invalid_argument("RotorModel::linearize: mobilized body " + std::to_string(int(b)) +
                                  " has " + std::to_string(mb.getNumQ(s)) + " q but " +
                                  std::to_string(mb.getNumU(s)) +
                                  " u (quaternions?); linearization needs qdot = u");
    for (int k = 0; k < mb.getNumU(s); ++k) {
      if (held.count({int(b), k})) continue;
      auto it = label.find({int(b), k});
      RotorCoordinate c;
      if (it != label.end()) {
        c = it->second;
      } else {
        if (method == LinearizationMethod::ForceElements)
          throw std::invalid_argument("RotorModel::linearize: mobility " + std::to_string(k) +
                                      " of body " + std::to_string(int(b)) +
                                      " is not a shaft coordinate; use FiniteDifference");
        c.mobility = {b, k, 1.0};
      }
      c.uIndex = int(mb.getFirstUIndex(s)) + k;
      qIndex.push_back(int(mb.getFirstQIndex(s)) + k);
      lin.coordinates.push_back(c);
    }
  }
  const int n = static_cast<int>(lin.coordinates.size());
  Eigen::VectorXd S(n);
  for (int i = 0; i < n; ++i) S(i) = lin.coordinates[i].mobility.sign;

  SimTK::Matrix Mfull;
  matter.calcM(s, Mfull);
  lin.M.resize(n, n);
  for (int i = 0; i < n; ++i)
    for (int j = 0; j < n; ++j)
      lin.M(i, j) = S(i) * S(j) * Mfull(lin.coordinates[i].uIndex, lin.coordinates[j].uIndex);

  lin.K = MatrixXd::Zero(n, n);
  lin.C = MatrixXd::Zero(n, n);
  if (method == LinearizationMethod::FiniteDifference) {
    double maxSpin = 1;
    for (const ShaftEntry& e : shafts_) maxSpin = std::max(maxSpin, std::abs(e.ratio * speed));
    const double hu = uStep_ * maxSpin;
    for (int j = 0; j < n; ++j) {
      for (int level = 0; level < 2; ++level) {
        const double h = level == 0 ? qStep_ : hu;
        SimTK::State sp = s, sm = s;
        if (level == 0) {
          sp.updQ()[qIndex[j]] += h;
          sm.updQ()[qIndex[j]] -= h;
        } else {
          sp.updU()[lin.coordinates[j].uIndex] += h;
          sm.updU()[lin.coordinates[j].uIndex] -= h;
        }
        const SimTK::Vector rp = residual(system_, sp), rm = residual(system_, sm);
        MatrixXd& A = level == 0 ? lin.K : lin.C;
        for (int i = 0; i < n; ++i)
          A(i, j) = S(i) * S(j) * (rp[lin.coordinates[i].uIndex] - rm[lin.coordinates[i].uIndex]) / (2 * h);
      }
    }
  } else {
    std::map<std::pair<int, int>, int> where;
    for (int i = 0; i < n; ++i)
      where[{int(lin.coordinates[i].mobility.body), lin.coordinates[i].mobility.mobility}] = i;
    auto assemble = [&](const LinearForceMatrices& f, double cScale, bool addK) {
      std::vector<int> idx;
      std::vector<double> sgn;
      for (const MobilityRef& m : f.dofs) {
        auto it = where.find({int(m.body), m.mobility});
        idx.push_back(it == where.end() ? -1 : it->second);
        sgn.push_back(it == where.end() ? 0.0 : m.sign * S(it->second));
      }
      for (size_t a = 0; a < idx.size(); ++a) {
        if (idx[a] < 0) continue;
        for (size_t b = 0; b < idx.size(); ++b) {
          if (idx[b] < 0) continue;
          if (addK) lin.K(idx[a], idx[b]) += sgn[a] * sgn[b] * f.K(a, b);
          lin.C(idx[a], idx[b]) += cScale * sgn[a] * sgn[b] * f.C(a, b);
        }
      }
    };
    for (const auto& f : forces_) assemble(f(), 1.0, true);
    for (const ShaftEntry& e : shafts_) assemble(e.shaft.calcGyroscopicMatrices(), e.ratio * speed, false);
  }

  // Modal shafts: the physical V, W of every node of the basis model (the same
  // nodes a full model of the shaft would classify) over the linearized coordinates.
  std::map<std::pair<int, int>, int> coordinateOfMobility;
  for (int i = 0; i < n; ++i)
    coordinateOfMobility[{int(lin.coordinates[i].mobility.body), lin.coordinates[i].mobility.mobility}] = i;
  std::vector<Eigen::RowVectorXd> rows;
  for (int si = 0; si < getNumShafts(); ++si) {
    const FlexibleShaft& sh = shafts_[si].shaft;
    if (!sh.isModal() || sh.getModalBlocks().empty() || !sh.carries(0, Uy)) continue;
    const ModalCarriers& lateral = sh.getModalBlocks().front();  // the lateral block comes first
    std::vector<int> nodes;
    for (const NodeDof& c : lateral.getBasis().getModelCoordinates())
      if (c.dof == Uy) nodes.push_back(c.node);
    for (int node : nodes) {
      for (int dof : {Uy, Uz}) {
        Eigen::RowVectorXd r = Eigen::RowVectorXd::Zero(n);
        for (const ModalTerm& t : lateral.calcTerms(node, dof)) {
          auto it = coordinateOfMobility.find({int(t.carrier.getMobilizedBodyIndex()), t.mobility});
          if (it != coordinateOfMobility.end()) r(it->second) += t.coefficient;
        }
        rows.push_back(r);
      }
      const int v = static_cast<int>(rows.size()) - 2;
      if (shafts_[si].ratio < 0) lin.physicalPairs.emplace_back(v + 1, v);
      else lin.physicalPairs.emplace_back(v, v + 1);
    }
  }
  lin.physicalLateral.resize(static_cast<Eigen::Index>(rows.size()), n);
  for (size_t r = 0; r < rows.size(); ++r) lin.physicalLateral.row(static_cast<Eigen::Index>(r)) = rows[r];

  for (int i = 0; i < n; ++i) {
    const RotorCoordinate& c = lin.coordinates[i];
    if (c.dof != Uy || c.node < 0) continue;
    const int w = lin.indexOf(c.shaft, c.node, Uz);
    if (w < 0) continue;
    if (shafts_[c.shaft].ratio < 0) lin.whirlPairs.emplace_back(w, i);
    else lin.whirlPairs.emplace_back(i, w);
  }
  return lin;
}

std::vector<ComplexMode> calcRotorModes(const LinearizedRotor& lin) {
  std::vector<ComplexMode> modes = calcStateSpaceModes(lin.M, lin.C, lin.K, lin.whirlPairs);
  if (lin.physicalLateral.rows() == 0) return modes;
  const Eigen::VectorXd weights = Eigen::VectorXd::Ones(lin.physicalLateral.rows());
  for (ComplexMode& m : modes)
    if (m.whirl == Whirl::None && m.dampedFrequency > 0)
      m.whirl = classifyWhirl(lin.physicalLateral * m.shape, lin.physicalPairs, weights);
  return modes;
}

std::vector<ComplexMode> RotorModel::calcModes(double speed, LinearizationMethod method) const {
  return calcRotorModes(linearize(speed, method));
}

}  // namespace flexmech
