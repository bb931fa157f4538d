#include "flexmech/forces/Drive.h"

#include <cmath>
#include <sstream>
#include <stdexcept>
#include <string>

namespace flexmech {
namespace {

std::string where(const FlexibleShaft& shaft, int node) {
  return "drive at node " + std::to_string(node) + " of shaft '" + shaft.getName() + "'";
}

void requireFinite(double v, const char* what, const std::string& w) {
  if (!std::isfinite(v)) {
    std::ostringstream o;
    o << w << ": " << what << " must be finite (got " << v << ")";
    throw std::invalid_argument(o.str());
  }
}

// phi. = sign * u = Omega(t) on one mobility: verr = u - sign Omega(t), and its
// exact time derivative udot - sign dOmega/dt (the profile's slope, right-sided
// at its rows, so the acceleration-level error is that of the segment the step is in).
class SpeedProfileImpl : public SimTK::Constraint::Custom::Implementation {
 public:
  SpeedProfileImpl(SimTK::SimbodyMatterSubsystem& matter, const SimTK::MobilizedBody& body, int mobility, double sign,
                   PiecewiseLinear profile)
      : Implementation(matter, 0, 1, 0), mobility_(mobility), sign_(sign), profile_(std::move(profile)) {
    addConstrainedMobilizer(body);
  }
  Implementation* clone() const override { return new SpeedProfileImpl(*this); }
  void calcVelocityErrors(const SimTK::State& s, const SimTK::Array_<SimTK::SpatialVec, SimTK::ConstrainedBodyIndex>&,
                          const SimTK::Array_<SimTK::Real, SimTK::ConstrainedUIndex>& constrainedU,
                          SimTK::Array_<SimTK::Real>& verr) const override {
    verr[0] = getOneU(s, constrainedU, SimTK::ConstrainedMobilizerIndex(0), SimTK::MobilizerUIndex(mobility_)) -
              sign_ * profile_.calcValue(s.getTime());
  }
  void calcVelocityDotErrors(const SimTK::State& s,
                             const SimTK::Array_<SimTK::SpatialVec, SimTK::ConstrainedBodyIndex>&,
                             const SimTK::Array_<SimTK::Real, SimTK::ConstrainedUIndex>& constrainedUDot,
                             SimTK::Array_<SimTK::Real>& vaerr) const override {
    vaerr[0] = getOneUDot(s, constrainedUDot, SimTK::ConstrainedMobilizerIndex(0), SimTK::MobilizerUIndex(mobility_)) -
               sign_ * profile_.calcSlope(s.getTime());
  }
  // G = d verr / du = 1 on the mobility: Simbody applies -G^T lambda (as for its ConstantSpeed).
  void addInVelocityConstraintForces(
      const SimTK::State& s, const SimTK::Array_<SimTK::Real>& multipliers,
      SimTK::Array_<SimTK::SpatialVec, SimTK::ConstrainedBodyIndex>&,
      SimTK::Array_<SimTK::Real, SimTK::ConstrainedUIndex>& mobilityForces) const override {
    addInOneMobilityForce(s, SimTK::ConstrainedMobilizerIndex(0), SimTK::MobilizerUIndex(mobility_), multipliers[0],
                          mobilityForces);
  }

 private:
  int mobility_;
  double sign_;
  PiecewiseLinear profile_;
};

// T(phi.) on a node's spin (NodeLink: also a modal shaft's node, whose spin
// includes its torsional modes).
class TorqueSpeedImpl : public SimTK::Force::Custom::Implementation {
 public:
  TorqueSpeedImpl(NodeLink node, PiecewiseLinear curve) : node_(std::move(node)), curve_(std::move(curve)) {}
  void calcForce(const SimTK::State& s, SimTK::Vector_<SimTK::SpatialVec>&, SimTK::Vector_<SimTK::Vec3>&,
                 SimTK::Vector& mobilityForces) const override {
    node_.addForce(s, Rx, curve_.calcValue(node_.getU(s, Rx)), mobilityForces);
  }
  SimTK::Real calcPotentialEnergy(const SimTK::State&) const override { return 0; }
  bool dependsOnlyOnPositions() const override { return false; }

 private:
  NodeLink node_;
  PiecewiseLinear curve_;
};

// A body's joint coordinate as the driven "spin": the NodeLink's Rx slot holds it
// (one coordinate, sign +1), so that calcTorque and calcPower read it as they read
// a node's spin.
void linkBody(const SimTK::MobilizedBody& body, int mobility, const std::string& what, MobilityRef& spin,
              NodeLink& link) {
  if (mobility < 0 || mobility > 5)
    throw std::invalid_argument(what + ": no mobility " + std::to_string(mobility) + " (a joint has 0 to 5)");
  spin = {body.getMobilizedBodyIndex(), mobility, 1.0};
  link = NodeLink();
  link.body = body;
  link.mobility[Rx] = mobility;
}

}  // namespace

Drive Drive::prescribedSpeed(SimTK::SimbodyMatterSubsystem&, const SimTK::MobilizedBody& body, int mobility,
                             double speed, const std::string& what) {
  requireFinite(speed, "speed", what);
  Drive d;
  d.kind_ = Kind::PrescribedSpeed;
  d.value_ = speed;
  linkBody(body, mobility, what, d.spin_, d.node_);
  // A constraint, not a Motion: a Motion would prescribe every mobility of the body.
  SimTK::MobilizedBody handle = body;  // Simbody's constructor takes a non-const handle
  d.constraint_ = SimTK::Constraint::ConstantSpeed(handle, SimTK::MobilizerUIndex(mobility), speed);
  return d;
}

Drive Drive::speedProfile(SimTK::SimbodyMatterSubsystem& matter, const SimTK::MobilizedBody& body, int mobility,
                          const PiecewiseLinear& profile, const std::string& what) {
  if (profile.getNumRows() < 2) throw std::invalid_argument(what + ": the speed profile is empty");
  Drive d;
  d.kind_ = Kind::SpeedProfile;
  d.value_ = profile.calcValue(0);
  d.table_ = profile;
  linkBody(body, mobility, what, d.spin_, d.node_);
  d.profileConstraint_ = SimTK::Constraint::Custom(new SpeedProfileImpl(matter, body, mobility, 1.0, profile));
  return d;
}

Drive Drive::constantTorque(SimTK::GeneralForceSubsystem& forces, const SimTK::MobilizedBody& body, int mobility,
                            double torque, const std::string& what) {
  requireFinite(torque, "torque", what);
  Drive d;
  d.kind_ = Kind::ConstantTorque;
  d.value_ = torque;
  linkBody(body, mobility, what, d.spin_, d.node_);
  d.force_ = SimTK::Force::MobilityConstantForce(forces, body, SimTK::MobilizerUIndex(mobility), torque);
  return d;
}

Drive Drive::torqueSpeed(SimTK::GeneralForceSubsystem& forces, const SimTK::MobilizedBody& body, int mobility,
                         const PiecewiseLinear& curve, const std::string& what) {
  if (curve.getNumRows() < 2) throw std::invalid_argument(what + ": the torque-speed curve is empty");
  Drive d;
  d.kind_ = Kind::TorqueSpeed;
  d.value_ = curve.calcValue(0);
  d.table_ = curve;
  linkBody(body, mobility, what, d.spin_, d.node_);
  d.force_ = SimTK::Force::Custom(forces, new TorqueSpeedImpl(d.node_, curve));
  return d;
}

Drive Drive::speedProfile(SimTK::SimbodyMatterSubsystem& matter, const FlexibleShaft& shaft, int node,
                          const PiecewiseLinear& profile) {
  if (profile.getNumRows() < 2) throw std::invalid_argument(where(shaft, node) + ": the speed profile is empty");
  Drive d;
  d.kind_ = Kind::SpeedProfile;
  d.value_ = profile.calcValue(0);
  d.table_ = profile;
  d.spin_ = shaft.getMobility(node, Rx);  // throws if the node does not spin
  d.node_ = shaft.getNodeLink(node);
  d.profileConstraint_ =
      SimTK::Constraint::Custom(new SpeedProfileImpl(matter, d.node_.body, d.spin_.mobility, d.spin_.sign, profile));
  return d;
}

Drive Drive::torqueSpeed(SimTK::GeneralForceSubsystem& forces, const FlexibleShaft& shaft, int node,
                         const PiecewiseLinear& curve) {
  if (curve.getNumRows() < 2) throw std::invalid_argument(where(shaft, node) + ": the torque-speed curve is empty");
  Drive d;
  d.kind_ = Kind::TorqueSpeed;
  d.value_ = curve.calcValue(0);
  d.table_ = curve;
  if (!shaft.carries(node, Rx)) throw std::invalid_argument(where(shaft, node) + ": the node does not carry the spin");
  // The force acts through the node's link (on a modal shaft also a node whose spin
  // is a combination of modal coordinates); spin_ names a single coordinate only.
  if (shaft.getNodeLink(node).isSingleCoordinate(Rx)) d.spin_ = shaft.getMobility(node, Rx);
  d.node_ = shaft.getNodeLink(node);
  d.force_ = SimTK::Force::Custom(forces, new TorqueSpeedImpl(d.node_, curve));
  return d;
}

Drive Drive::prescribedSpeed(SimTK::SimbodyMatterSubsystem&, const FlexibleShaft& shaft, int node, double speed) {
  requireFinite(speed, "speed [rad/s]", where(shaft, node));
  Drive d;
  d.kind_ = Kind::PrescribedSpeed;
  d.value_ = speed;
  d.spin_ = shaft.getMobility(node, Rx);  // throws if the node does not spin
  d.node_ = shaft.getNodeLink(node);
  SimTK::MobilizedBody body = d.node_.body;
  if (shaft.isModal())  // the spin body is the reference Pin: its only mobility is the spin
    d.motion_ = SimTK::Motion::Steady(body, d.spin_.sign * speed);
  else
    d.constraint_ =
        SimTK::Constraint::ConstantSpeed(body, SimTK::MobilizerUIndex(d.spin_.mobility), d.spin_.sign * speed);
  return d;
}

Drive Drive::constantTorque(SimTK::GeneralForceSubsystem& forces, const FlexibleShaft& shaft, int node, double torque) {
  requireFinite(torque, "torque [N m]", where(shaft, node));
  Drive d;
  d.kind_ = Kind::ConstantTorque;
  d.value_ = torque;
  d.spin_ = shaft.getMobility(node, Rx);
  d.node_ = shaft.getNodeLink(node);
  d.force_ = SimTK::Force::MobilityConstantForce(forces, d.node_.body, SimTK::MobilizerUIndex(d.spin_.mobility),
                                                 d.spin_.sign * torque);
  return d;
}

void Drive::setSpeed(SimTK::State& s, double speed) const {
  if (kind_ != Kind::PrescribedSpeed) throw std::logic_error("Drive::setSpeed: the drive does not prescribe a speed");
  if (!std::isfinite(speed))
    throw std::invalid_argument("Drive::setSpeed: speed must be finite (got " + std::to_string(speed) + ")");
  if (!motion_.isEmptyHandle())
    motion_.setRate(s, spin_.sign * speed);
  else
    constraint_.setSpeed(s, spin_.sign * speed);
}

double Drive::calcTorque(const SimTK::State& s) const {
  switch (kind_) {
    case Kind::Free: return 0;
    case Kind::ConstantTorque: return value_;
    case Kind::TorqueSpeed: {
      return table_.calcValue(node_.getU(s, Rx));
    }
    case Kind::SpeedProfile: return -spin_.sign * profileConstraint_.getMultipliersAsVector(s)[0];
    case Kind::PrescribedSpeed: {
      // Simbody's tau of a Motion enters the equations as M u. + tau = f
      // (a residual, SimbodyMatterSubsystem::calcResidualForce), so the
      // torque the motor applies is -tau.
      if (!motion_.isEmptyHandle())
        return -spin_.sign * node_.body.getOneTau(s, SimTK::MobilizerUIndex(spin_.mobility));
      // Simbody applies -G^T lambda; for a speed constraint u = const, G = 1
      // on the constrained mobility, so the generalized force is -lambda.
      return -spin_.sign * constraint_.getMultiplier(s);
    }
  }
  return 0;
}

double Drive::calcPower(const SimTK::State& s) const {
  if (kind_ == Kind::Free) return 0;
  return calcTorque(s) * node_.getU(s, Rx);
}

std::vector<MobilityRef> Drive::getPrescribedMobilities() const {
  if (prescribesSpeed()) return {spin_};
  return {};
}

}  // namespace flexmech
