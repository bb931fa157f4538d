#include "flexmech/analyses/RotorModel.h"

#include <Eigen/LU>
#include <Eigen/QR>
#include <algorithm>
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

int LinearizedRotor::indexOfMobility(SimTK::MobilizedBodyIndex body, int mobility) const {
  for (size_t i = 0; i < coordinates.size(); ++i)
    if (coordinates[i].mobility.body == body && coordinates[i].mobility.mobility == mobility)
      return static_cast<int>(i);
  return -1;
}

RotorModel::RotorModel(const SimTK::MultibodySystem& system) : system_(system) {}

RotorModel::ForceKey RotorModel::keyOf(const SimTK::Force& force) {
  return {int(force.getForceSubsystem().getMySubsystemIndex()), int(force.getForceIndex())};
}

int RotorModel::addShaft(const FlexibleShaft& shaft, double ratio) {
  if (!std::isfinite(ratio))
    throw std::invalid_argument("RotorModel::addShaft: speed ratio of shaft '" + shaft.getName() +
                                "' must be finite (got " + std::to_string(ratio) + ")");
  shafts_.push_back({shaft, ratio});
  if (!shaft.isModal()) {
    forces_.push_back([f = shaft.getElasticForce()]() { return f.calcLinearMatrices(); });
    knownForces_.push_back(keyOf(shaft.getElasticForce()));
  }
  return static_cast<int>(shafts_.size()) - 1;
}

void RotorModel::addBearing(const Bearing& b) {
  forces_.push_back([b]() { return b.calcLinearMatrices(); });
  knownForces_.push_back(keyOf(b));
}

void RotorModel::addGearMesh(const GearMesh& g) {
  forces_.push_back([g]() { return g.calcLinearMatrices(); });
  knownForces_.push_back(keyOf(g));
}

void RotorModel::addLinearForce(std::function<LinearForceMatrices()> m) { forces_.push_back(std::move(m)); }

void RotorModel::addLinearForce(const SimTK::Force& force, std::function<LinearForceMatrices()> m) {
  forces_.push_back(std::move(m));
  knownForces_.push_back(keyOf(force));
}

void RotorModel::addDifferencedForce(const SimTK::Force& force) {
  differenced_.push_back(force);
  knownForces_.push_back(keyOf(force));
}

void RotorModel::addExcitation(const SimTK::Force& force) { excitations_.push_back(keyOf(force)); }

void RotorModel::addRotatingBody(const SimTK::MobilizedBody& body, int mobility, double ratio) {
  if (!std::isfinite(ratio))
    throw std::invalid_argument("RotorModel::addRotatingBody: speed ratio must be finite (got " +
                                std::to_string(ratio) + ")");
  if (body.getMobilizedBodyIndex() == 0)
    throw std::invalid_argument("RotorModel::addRotatingBody: Ground does not rotate");
  if (mobility < 0)
    throw std::invalid_argument("RotorModel::addRotatingBody: mobility " + std::to_string(mobility) + " of body " +
                                std::to_string(int(body.getMobilizedBodyIndex())) + " does not exist");
  rotating_.push_back({body.getMobilizedBodyIndex(), mobility, ratio});
}

void RotorModel::setDrive(const Drive& drive, double ratio) {
  if (!std::isfinite(ratio))
    throw std::invalid_argument("RotorModel::setDrive: speed ratio must be finite (got " + std::to_string(ratio) + ")");
  drive_ = drive;
  driveRatio_ = ratio;
}

void RotorModel::addDrive(const Drive& drive, double ratio) {
  if (!std::isfinite(ratio))
    throw std::invalid_argument("RotorModel::addDrive: speed ratio must be finite (got " + std::to_string(ratio) + ")");
  moreDrives_.push_back({drive, ratio});
  if (!drive.getForce().isEmptyHandle()) addDifferencedForce(drive.getForce());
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
  for (const auto& [drive, ratio] : moreDrives_)
    if (drive.getKind() == Drive::Kind::PrescribedSpeed) drive.setSpeed(s, ratio * speed);
  const SimTK::SimbodyMatterSubsystem& matter = system_.getMatterSubsystem();
  for (const RotatingBody& r : rotating_) {
    const SimTK::MobilizedBody& mb = matter.getMobilizedBody(r.body);
    if (r.mobility >= mb.getNumU(s))
      throw std::invalid_argument("RotorModel::addRotatingBody: body " + std::to_string(int(r.body)) + " has " +
                                  std::to_string(mb.getNumU(s)) + " mobilities, no mobility " +
                                  std::to_string(r.mobility));
    mb.setOneU(s, SimTK::MobilizerUIndex(r.mobility), r.ratio * speed);
  }
  system_.realize(s, SimTK::Stage::Velocity);
  return s;
}

namespace {

SimTK::Vector residual(const SimTK::MultibodySystem& system, const SimTK::State& s) {
  system.realize(s, SimTK::Stage::Dynamics);
  SimTK::Vector r;
  system.getMatterSubsystem().calcResidualForceIgnoringConstraints(
      s, system.getMobilityForces(s, SimTK::Stage::Dynamics), system.getRigidBodyForces(s, SimTK::Stage::Dynamics),
      SimTK::Vector(s.getNU(), 0.0), r);
  return r;
}

// One force's generalized forces on all mobilities (its mobility forces plus J^T
// of its body forces), at a state realized here to Stage::Dynamics.
SimTK::Vector forceOf(const SimTK::MultibodySystem& system, const SimTK::Force& force, const SimTK::State& s) {
  system.realize(s, SimTK::Stage::Dynamics);
  SimTK::Vector_<SimTK::SpatialVec> bodyForces;
  SimTK::Vector_<SimTK::Vec3> particleForces;
  SimTK::Vector mobilityForces, f;
  force.calcForceContribution(s, bodyForces, particleForces, mobilityForces);
  system.getMatterSubsystem().multiplyBySystemJacobianTranspose(s, bodyForces, f);
  return f + mobilityForces;
}

// What a Simbody force is, for messages.
std::string describe(const SimTK::Force& f) {
  std::string kind = "a force";
  if (SimTK::Force::Gravity::isInstanceOf(f))
    kind = "Force::Gravity";
  else if (SimTK::Force::UniformGravity::isInstanceOf(f))
    kind = "Force::UniformGravity";
  else if (SimTK::Force::LinearBushing::isInstanceOf(f))
    kind = "Force::LinearBushing";
  else if (SimTK::Force::MobilityLinearSpring::isInstanceOf(f))
    kind = "Force::MobilityLinearSpring";
  else if (SimTK::Force::MobilityLinearDamper::isInstanceOf(f))
    kind = "Force::MobilityLinearDamper";
  else if (SimTK::Force::MobilityConstantForce::isInstanceOf(f))
    kind = "Force::MobilityConstantForce";
  else if (SimTK::Force::TwoPointLinearSpring::isInstanceOf(f))
    kind = "Force::TwoPointLinearSpring";
  else if (SimTK::Force::TwoPointLinearDamper::isInstanceOf(f))
    kind = "Force::TwoPointLinearDamper";
  else if (SimTK::Force::Custom::isInstanceOf(f))
    kind = "a Force::Custom";
  return "force " + std::to_string(int(f.getForceIndex())) + " (" + kind + ") of force subsystem " +
         std::to_string(int(f.getForceSubsystem().getMySubsystemIndex()));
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
  for (const auto& entry : moreDrives_)
    for (const MobilityRef& m : entry.first.getPrescribedMobilities()) {
      held[{int(m.body), m.mobility}] = true;
      ++known;
    }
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
      throw std::invalid_argument("RotorModel::linearize: mobilized body " + std::to_string(int(b)) + " has " +
                                  std::to_string(mb.getNumQ(s)) + " q but " + std::to_string(mb.getNumU(s)) +
                                  " u (quaternions?); linearization needs qdot = u");
    for (int k = 0; k < mb.getNumU(s); ++k) {
      if (held.count({int(b), k})) continue;
      auto it = label.find({int(b), k});
      RotorCoordinate c;
      if (it != label.end()) {
        c = it->second;
      } else {
        if (method == LinearizationMethod::ForceElements)
          throw std::invalid_argument("RotorModel::linearize: mobility " + std::to_string(k) + " of body " +
                                      std::to_string(int(b)) + " is not a shaft coordinate; use FiniteDifference");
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
    for (int j = 0; j < n; ++j) lin.M(i, j) = S(i) * S(j) * Mfull(lin.coordinates[i].uIndex, lin.coordinates[j].uIndex);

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

    // Every other force of the system: differenced on its own generalized forces;
    // added when asked for (addDifferencedForce), otherwise refused if it acts on the
    // free coordinates, never ignored.
    double maxSpin = 1;
    for (const ShaftEntry& e : shafts_) maxSpin = std::max(maxSpin, std::abs(e.ratio * speed));
    const double hu = uStep_ * maxSpin;
    auto difference = [&](const SimTK::Force& force, MatrixXd& Kf, MatrixXd& Cf) {
      Kf = MatrixXd::Zero(n, n);
      Cf = MatrixXd::Zero(n, n);
      for (int j = 0; j < n; ++j)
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
          const SimTK::Vector fp = forceOf(system_, force, sp), fm = forceOf(system_, force, sm);
          MatrixXd& A = level == 0 ? Kf : Cf;
          for (int i = 0; i < n; ++i)  // f = -K x - C x.
            A(i, j) = -S(i) * S(j) * (fp[lin.coordinates[i].uIndex] - fm[lin.coordinates[i].uIndex]) / (2 * h);
        }
    };
    const double kScale = std::max(lin.K.cwiseAbs().maxCoeff(), 1e-300);
    const double mScale = std::max(lin.M.diagonal().cwiseAbs().maxCoeff(), 1e-300);
    const double omegaScale = std::sqrt(kScale / mScale);  // [rad/s]: C omega compares with K
    std::vector<std::string> refused;
    for (SimTK::SubsystemIndex sub(0); sub < system_.getNumSubsystems(); ++sub) {
      const SimTK::Subsystem& subsystem = system_.getSubsystem(sub);
      if (!SimTK::ForceSubsystem::isInstanceOf(subsystem)) continue;
      const SimTK::ForceSubsystem& anyForces = SimTK::ForceSubsystem::downcast(subsystem);
      if (!SimTK::GeneralForceSubsystem::isInstanceOf(anyForces))
        throw std::invalid_argument("RotorModel::linearize (ForceElements): subsystem " + std::to_string(int(sub)) +
                                    " is a force subsystem other than a GeneralForceSubsystem, whose forces the model "
                                    "cannot enumerate; use FiniteDifference");
      const auto& forceSubsystem = SimTK::GeneralForceSubsystem::downcast(anyForces);
      for (SimTK::ForceIndex fi(0); fi < forceSubsystem.getNumForces(); ++fi) {
        const SimTK::Force& force = forceSubsystem.getForce(fi);
        if (force.isDisabled(s)) continue;
        const ForceKey key = keyOf(force);
        const bool asked = std::any_of(differenced_.begin(), differenced_.end(),
                                       [&](const SimTK::Force& f) { return keyOf(f) == key; });
        if (!asked && (std::count(knownForces_.begin(), knownForces_.end(), key) ||
                       std::count(excitations_.begin(), excitations_.end(), key)))
          continue;
        MatrixXd Kf, Cf;
        difference(force, Kf, Cf);
        if (asked) {
          lin.K += Kf;
          lin.C += Cf;
        } else if (Kf.cwiseAbs().maxCoeff() > 1e-9 * kScale || Cf.cwiseAbs().maxCoeff() * omegaScale > 1e-9 * kScale) {
          refused.push_back(describe(force));
        }
      }
    }
    if (!refused.empty()) {
      std::string list;
      for (const std::string& r : refused) list += (list.empty() ? "" : "; ") + r;
      throw std::invalid_argument(
          "RotorModel::linearize (ForceElements): " + std::to_string(refused.size()) +
          " force(s) act on the free coordinates but the model has no matrices for them: " + list +
          ". Give them with addLinearForce(force, matrices), have them differenced with addDifferencedForce(force), "
          "declare an excitation with addExcitation(force), or use FiniteDifference");
    }
  }

  // The user's constraints: the null space of their Jacobian on the free speeds.
  int enabled = 0;
  for (SimTK::ConstraintIndex c(0); c < matter.getNumConstraints(); ++c)
    if (!matter.getConstraint(c).isDisabled(s)) ++enabled;
  if (enabled > known) {
    SimTK::Matrix Gfull;
    matter.calcG(s, Gfull);
    MatrixXd G(Gfull.nrow(), n);
    for (int r = 0; r < Gfull.nrow(); ++r)
      for (int j = 0; j < n; ++j) G(r, j) = Gfull(r, lin.coordinates[j].uIndex) * S(j);
    Eigen::FullPivLU<MatrixXd> lu(G);
    lu.setThreshold(1e-10);
    if (lu.rank() > 0) {
      const MatrixXd kernel = lu.kernel();
      Eigen::HouseholderQR<MatrixXd> qr(kernel);
      lin.basis = qr.householderQ() * MatrixXd::Identity(n, kernel.cols());
    }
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
      if (shafts_[si].ratio < 0)
        lin.physicalPairs.emplace_back(v + 1, v);
      else
        lin.physicalPairs.emplace_back(v, v + 1);
    }
  }
  lin.physicalLateral.resize(static_cast<Eigen::Index>(rows.size()), n);
  for (size_t r = 0; r < rows.size(); ++r) lin.physicalLateral.row(static_cast<Eigen::Index>(r)) = rows[r];

  for (int i = 0; i < n; ++i) {
    const RotorCoordinate& c = lin.coordinates[i];
    if (c.dof != Uy || c.node < 0) continue;
    const int w = lin.indexOf(c.shaft, c.node, Uz);
    if (w < 0) continue;
    if (shafts_[c.shaft].ratio < 0)
      lin.whirlPairs.emplace_back(w, i);
    else
      lin.whirlPairs.emplace_back(i, w);
  }
  return lin;
}

std::vector<ComplexMode> calcRotorModes(const LinearizedRotor& lin) {
  std::vector<ComplexMode> modes;
  if (lin.basis.size() == 0) {
    modes = calcStateSpaceModes(lin.M, lin.C, lin.K, lin.whirlPairs);
  } else {
    const MatrixXd& N = lin.basis;
    MatrixXd Mr = N.transpose() * lin.M * N;
    Mr = 0.5 * (Mr + Mr.transpose());
    modes = calcStateSpaceModes(Mr, N.transpose() * lin.C * N, N.transpose() * lin.K * N);
    const Eigen::VectorXd massDiagonal = lin.M.diagonal().cwiseAbs();
    for (ComplexMode& m : modes) {
      Eigen::VectorXcd x = N * m.shape;
      Eigen::Index imax = 0;
      x.cwiseAbs().maxCoeff(&imax);
      if (std::abs(x(imax)) > 0) x /= x(imax);
      m.shape = x;
      if (m.dampedFrequency > 0) m.whirl = classifyWhirl(x, lin.whirlPairs, massDiagonal);
    }
  }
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
