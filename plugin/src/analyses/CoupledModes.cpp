#include "flexmech/analyses/CoupledModes.h"

#include <cmath>
#include <sstream>
#include <stdexcept>

namespace flexmech {

const char* toString(ModeLocation l) { return l == ModeLocation::Rod ? "rod" : "rotor"; }

CoupledModalAnalysis::CoupledModalAnalysis(const RotorModel& rotor, const QuickReturnMechanism& mechanism)
    : system_(rotor.getSystem()), rotor_(&rotor), mechanism_(mechanism) {
  if (mechanism.getCrank().isDriven())
    throw std::invalid_argument(
        "CoupledModalAnalysis: the crank is driven, not welded to the rotor "
        "(use the constructor without a rotor)");
}

CoupledModalAnalysis::CoupledModalAnalysis(const SimTK::MultibodySystem& system, const QuickReturnMechanism& mechanism)
    : system_(system), mechanism_(mechanism) {
  if (!mechanism.getCrank().isDriven())
    throw std::invalid_argument(
        "CoupledModalAnalysis: the crank is welded to a body; pass the RotorModel "
        "that holds it");
}

void CoupledModalAnalysis::findCoordinates() const {
  if (found_) return;
  if (!system_.systemTopologyHasBeenRealized()) system_.realizeTopology();
  const SimTK::State& s = system_.getDefaultState();
  const FlexibleRod& rod = mechanism_.getRod();
  rod_.clear();
  for (const SimTK::MobilizedBody& b : rod.getBodies()) {
    for (int k = 0; k < b.getNumU(s); ++k) rod_.push_back(int(b.getFirstUIndex(s)) + k);
  }
  physicalRows_.clear();
  physicalPairs_.clear();
  lateralMobilities_.clear();
  if (rotor_) {
    // Each shaft node's physical V and W as a row over u: one signed mobility
    // (node bodies) or a combination of carriers (modal shafts, NodeLink.h).
    const SimTK::SimbodyMatterSubsystem& matter = system_.getMatterSubsystem();
    auto uIndex = [&](const SimTK::MobilizedBody& b, int mobility) {
      return int(matter.getMobilizedBody(b.getMobilizedBodyIndex()).getFirstUIndex(s)) + mobility;
    };
    for (int i = 0; i < rotor_->getNumShafts(); ++i) {
      const FlexibleShaft& shaft = rotor_->getShaft(i);
      for (int n = 0; n < shaft.getNumNodes(); ++n) {
        if (!shaft.carries(n, Uy) || !shaft.carries(n, Uz)) continue;
        const NodeLink& link = shaft.getNodeLink(n);
        for (int dof : {Uy, Uz}) {
          std::vector<std::pair<int, double>> row;
          if (link.mobility[dof] >= 0) row.emplace_back(uIndex(link.body, link.mobility[dof]), link.sign[dof]);
          for (const ModalTerm& t : link.modal[dof]) row.emplace_back(uIndex(t.carrier, t.mobility), t.coefficient);
          for (const auto& [u, c] : row) lateralMobilities_.insert(u);
          physicalRows_.push_back(std::move(row));
        }
        const int v = static_cast<int>(physicalRows_.size()) - 2;
        if (rotor_->getSpeedRatio(i) < 0)
          physicalPairs_.emplace_back(v + 1, v);
        else
          physicalPairs_.emplace_back(v, v + 1);
      }
    }
  }
  found_ = true;
}

const std::vector<int>& CoupledModalAnalysis::getRodMobilities() const {
  findCoordinates();
  return rod_;
}

SimTK::State CoupledModalAnalysis::calcOperatingPoint(double phi0, double speed) const {
  if (!std::isfinite(phi0) || !std::isfinite(speed)) {
    std::ostringstream o;
    o << "CoupledModalAnalysis: the crank angle and the speed must be finite (got " << phi0 << " rad, " << speed
      << " rad/s)";
    throw std::invalid_argument(o.str());
  }
  findCoordinates();
  const Crank& crank = mechanism_.getCrank();
  const FlexibleRod& rod = mechanism_.getRod();
  SimTK::State s;
  if (rotor_) {
    s = rotor_->calcSteadySpinState(speed);
    // Spin angles ratio_s * Theta keep the mesh undeflected; the crank angle is
    // affine in Theta (slope +-ratio of the crank's shaft), found from two trials.
    auto crankAngleAt = [&](double theta) {
      for (int i = 0; i < rotor_->getNumShafts(); ++i) {
        const FlexibleShaft& shaft = rotor_->getShaft(i);
        if (shaft.isModal()) {  // the reference body carries the spin; the modes stay at rest
          if (shaft.carries(0, Rx)) shaft.setSpinAngle(s, rotor_->getSpeedRatio(i) * theta);
          continue;
        }
        for (int n = 0; n < shaft.getNumNodes(); ++n)
          if (shaft.carries(n, Rx)) shaft.setNodeDisplacement(s, n, Rx, rotor_->getSpeedRatio(i) * theta);
      }
      system_.realize(s, SimTK::Stage::Position);
      return mechanism_.calcCrankAngle(s);
    };
    const double a0 = crankAngleAt(0), a1 = crankAngleAt(0.1);
    const double slope = std::remainder(a1 - a0, 2 * M_PI) / 0.1;
    if (!(std::abs(slope) > 1e-6))
      throw std::invalid_argument(
          "CoupledModalAnalysis: the crank does not turn with the rotor's spin (is it "
          "welded to a node that carries the spin?)");
    const double a = crankAngleAt(std::remainder(phi0 - a0, 2 * M_PI) / slope);
    if (std::abs(std::remainder(a - phi0, 2 * M_PI)) > 1e-9)
      throw std::logic_error("CoupledModalAnalysis: could not set the crank angle");
  } else {
    s = system_.getDefaultState();
    crank.setAngle(s, phi0);
    crank.setSpeed(s, speed);
    system_.realize(s, SimTK::Stage::Position);
  }
  rod.setUndeformed(s);
  // Rod on the line A -> J: the angle from the pin's zero position to J - A about
  // the pin axis z, and the rate z . (d x ddot) / |d|^2 (d projected normal to z).
  const SimTK::MobilizedBody& root = rod.getRootBody();
  rod.setRootAngle(s, 0);
  system_.realize(s, SimTK::Stage::Position);
  const SimTK::Vec3 x0 = root.getBodyRotation(s).x(), z = root.getBodyRotation(s).z();
  const SimTK::Vec3 A = root.getBodyOriginLocation(s);
  SimTK::Vec3 d = mechanism_.getJoint().calcPinFrame(s) * crank.getPinStation() - A;
  d -= (~d * z) * z;
  rod.setRootAngle(s, std::atan2(~(x0 % d) * z, ~x0 * d));
  rod.setRootRate(s, 0);
  system_.realize(s, SimTK::Stage::Velocity);
  const SimTK::Vec3 dDot = mechanism_.getJoint().calcPinVelocity(s);
  rod.setRootRate(s, ~(d % dDot) * z / d.normSqr());
  system_.realize(s, SimTK::Stage::Velocity);
  double worst = 0;
  for (int i = 0; i < s.getNQErr(); ++i) worst = std::max(worst, std::abs(s.getQErr()[i]));
  for (int i = 0; i < s.getNUErr(); ++i)
    worst = std::max(worst, std::abs(s.getUErr()[i]) / std::max(1.0, std::abs(speed)));
  if (worst > 1e-9) {
    std::ostringstream o;
    o << "CoupledModalAnalysis: the operating point violates the constraints by " << worst;
    throw std::logic_error(o.str());
  }
  return s;
}

ConstrainedLinearization CoupledModalAnalysis::linearize(double phi0, double speed) const {
  return linearizeConstrained(system_, calcOperatingPoint(phi0, speed), options_);
}

std::vector<CoupledMode> CoupledModalAnalysis::calcModes(double phi0, double speed) const {
  return calcModes(linearize(phi0, speed));
}

std::vector<CoupledMode> CoupledModalAnalysis::calcModes(const ConstrainedLinearization& L) const {
  findCoordinates();
  if (L.M.rows() == 0 || L.N.rows() != L.M.rows())
    throw std::invalid_argument("CoupledModalAnalysis::calcModes: not a linearization of this system");
  const Eigen::VectorXd massDiagonal = L.M.diagonal().cwiseAbs();
  std::vector<bool> isRod(L.M.rows(), false);
  for (int i : rod_) isRod.at(i) = true;
  std::vector<CoupledMode> out;
  for (const ComplexMode& m : calcStateSpaceModes(L.Mr, L.Cr, L.Kr)) {
    CoupledMode c;
    static_cast<ComplexMode&>(c) = m;
    Eigen::VectorXcd x = L.N * m.shape;
    Eigen::Index imax = 0;
    x.cwiseAbs().maxCoeff(&imax);
    if (std::abs(x(imax)) > 0) x /= x(imax);
    const Eigen::VectorXcd Mx = L.M * x;
    double rodEnergy = 0, energy = 0;
    for (Eigen::Index i = 0; i < x.size(); ++i) {
      const double e = (std::conj(x(i)) * Mx(i)).real();
      energy += e;
      if (isRod[i]) rodEnergy += e;
    }
    c.rodEnergyShare = energy > 0 ? std::clamp(rodEnergy / energy, 0.0, 1.0) : 0.0;
    c.location = c.rodEnergyShare > 0.5 ? ModeLocation::Rod : ModeLocation::Rotor;
    // Whirl from the shafts' physical (V, W), for modes whose lateral
    // coordinates hold more than a trace of the kinetic energy.
    Eigen::VectorXcd physical = Eigen::VectorXcd::Zero(static_cast<Eigen::Index>(physicalRows_.size()));
    for (size_t r = 0; r < physicalRows_.size(); ++r)
      for (const auto& [u, coefficient] : physicalRows_[r])
        physical(static_cast<Eigen::Index>(r)) += coefficient * x(u);
    double lateralEnergy = 0;
    for (int u : lateralMobilities_) lateralEnergy += massDiagonal(u) * std::norm(x(u));
    double totalEnergy = 0;
    for (Eigen::Index i = 0; i < x.size(); ++i) totalEnergy += massDiagonal(i) * std::norm(x(i));
    c.whirl = m.dampedFrequency > 0 && lateralEnergy > 1e-6 * totalEnergy
                  ? classifyWhirl(physical, physicalPairs_, Eigen::VectorXd::Ones(physical.size()))
                  : Whirl::None;
    c.coordinates = x;
    out.push_back(std::move(c));
  }
  return out;
}

}  // namespace flexmech
