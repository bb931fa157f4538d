#include "flexmech/machines/QuickReturnMechanism.h"

#include <Eigen/Dense>
#include <cmath>
#include <sstream>
#include <string>
#include <stdexcept>

namespace flexmech {
namespace {

void checkCrank(double length, double mass) {
  if (!(length > 0 && std::isfinite(length) && mass > 0 && std::isfinite(mass))) {
    std::ostringstream o;
    o << "Crank: length and mass must be positive and finite (got l_c = " << length << " m, m_c = " << mass << " kg)";
    throw std::invalid_argument(o.str());
  }
}

// Crank pin frame in O-XYZ: F_x = Y, F_y = Z, F_z = X.
SimTK::Rotation R_OCrank() { return SimTK::Rotation(SimTK::Mat33(0, 0, 1, 1, 0, 0, 0, 1, 0), true); }
// Rod pin frame at A in O-XYZ: F_x = -Z, F_y = Y, F_z = X.
SimTK::Rotation R_ORod() { return SimTK::Rotation(SimTK::Mat33(0, 0, 1, 0, 1, 0, -1, 0, 0), true); }

double kineticEnergy(const SimTK::MobilizedBody& b, const SimTK::State& s) {
  const SimTK::MassProperties& mp = b.getBodyMassProperties(s);
  const SimTK::Vec3 v = b.findStationVelocityInGround(s, mp.getMassCenter());
  const SimTK::Vec3& w = b.getBodyAngularVelocity(s);
  const SimTK::Rotation& R = b.getBodyRotation(s);
  const SimTK::Mat33 I = R * mp.calcCentralInertia().toMat33() * ~R;
  return 0.5 * mp.getMass() * v.normSqr() + 0.5 * (~w * (I * w));
}

// A required length or mass: unset (NaN, the default) or not positive and finite.
void checkRequired(double value, const char* field, const char* what, const char* unit) {
  const std::string w = std::string("QuickReturnOptions: ") + field + " (" + what + ")";
  if (std::isnan(value))
    throw std::invalid_argument(w + " is not set: the library has no default mechanism, give the machine's value [" +
                                unit + "]");
  if (!(value > 0 && std::isfinite(value))) {
    std::ostringstream o;
    o << w << " must be positive and finite (got " << value << " " << unit << ")";
    throw std::invalid_argument(o.str());
  }
}

// Checked before any member is built from the options (the geometry, the crank).
const QuickReturnOptions& checked(const QuickReturnOptions& o) {
  o.validate();
  return o;
}

}  // namespace

void QuickReturnOptions::validate() const {
  checkRequired(pivotDistance, "pivotDistance", "l_g, from the crank centre O to the rod's pivot A", "m");
  checkRequired(crankLength, "crankLength", "l_c, the crank's length", "m");
  checkRequired(crankMass, "crankMass", "m_c, the crank's mass", "kg");
  if (!(crankLength < pivotDistance)) {
    std::ostringstream o;
    o << "QuickReturnOptions: crankLength l_c = " << crankLength
      << " m must be shorter than the pivot distance l_g = " << pivotDistance
      << " m (else the rod turns full revolutions: no quick return)";
    throw std::invalid_argument(o.str());
  }
  if (rod.stations.empty())
    throw std::invalid_argument(
        "QuickReturnOptions: rod is not set (no stations): give the rod's stations from the pivot A (0) to its tip "
        "and one element's properties per span, e.g. RodDescription::uniform(length, elements, properties)");
  rod.validate();
  if (!(pivotDistance + crankLength < rod.getLength())) {
    std::ostringstream o;
    o << "QuickReturnOptions: the joint must stay on the rod: l_g + l_c = " << pivotDistance + crankLength
      << " m is not below the length " << rod.getLength() << " m of rod '" << rod.name << "'";
    throw std::invalid_argument(o.str());
  }
  if (!std::isfinite(crankSpeed) || !std::isfinite(initialCrankAngle)) {
    std::ostringstream o;
    o << "QuickReturnOptions: crankSpeed and initialCrankAngle must be finite (got " << crankSpeed << " rad/s, "
      << initialCrankAngle << " rad)";
    throw std::invalid_argument(o.str());
  }
}

// ---------------------------------------------------------------- Crank
SimTK::MassProperties Crank::calcMassProperties(double l, double m) {
  return SimTK::MassProperties(m, SimTK::Vec3(l / 2, 0, 0), SimTK::Inertia(0, m * l * l / 3, m * l * l / 3));
}

Crank Crank::welded(SimTK::SimbodyMatterSubsystem&, const SimTK::MobilizedBody& parentIn, const SimTK::Transform& X_PC,
                    double length, double mass) {
  checkCrank(length, mass);
  Crank c;
  c.length_ = length;
  c.mass_ = mass;
  SimTK::MobilizedBody parent = parentIn;
  c.body_ = SimTK::MobilizedBody::Weld(parent, X_PC, SimTK::Body::Rigid(calcMassProperties(length, mass)),
                                       SimTK::Transform());
  return c;
}

Crank Crank::driven(SimTK::SimbodyMatterSubsystem&, const SimTK::MobilizedBody& parentIn, const SimTK::Transform& X_PC,
                    double length, double mass, double speed) {
  checkCrank(length, mass);
  if (!std::isfinite(speed)) throw std::invalid_argument("Crank: the drive speed must be finite");
  Crank c;
  c.driven_ = true;
  c.length_ = length;
  c.mass_ = mass;
  c.speed_ = speed;
  SimTK::MobilizedBody parent = parentIn;
  SimTK::MobilizedBody::Pin pin(parent, X_PC, SimTK::Body::Rigid(calcMassProperties(length, mass)), SimTK::Transform());
  c.body_ = pin;
  c.drive_ = SimTK::Constraint::ConstantSpeed(pin, speed);
  return c;
}

Crank Crank::onModalStation(double length, double mass) {
  checkCrank(length, mass);
  Crank c;
  c.length_ = length;
  c.mass_ = mass;
  return c;
}

double Crank::getAngle(const SimTK::State& s) const {
  if (!driven_) throw std::logic_error("Crank::getAngle: the crank is welded (use its orientation)");
  return body_.getOneQ(s, SimTK::MobilizerQIndex(0));
}
void Crank::setAngle(SimTK::State& s, double a) const {
  if (!driven_) throw std::logic_error("Crank::setAngle: the crank is welded");
  body_.setOneQ(s, SimTK::MobilizerQIndex(0), a);
}
void Crank::setSpeed(SimTK::State& s, double w) const {
  if (!driven_) throw std::logic_error("Crank::setSpeed: the crank is welded");
  drive_.setSpeed(s, w);
  body_.setOneU(s, SimTK::MobilizerUIndex(0), w);
}
double Crank::calcDriveTorque(const SimTK::State& s) const {
  // Simbody applies -G^T lambda; G = 1 on the pin's speed.
  return driven_ ? -drive_.getMultiplier(s) : 0.0;
}
double Crank::calcDrivePower(const SimTK::State& s) const {
  return driven_ ? calcDriveTorque(s) * body_.getOneU(s, SimTK::MobilizerUIndex(0)) : 0.0;
}

// ------------------------------------------------------ QuickReturnMechanism
QuickReturnMechanism::QuickReturnMechanism(SimTK::SimbodyMatterSubsystem& matter, SimTK::GeneralForceSubsystem& forces,
                                           const QuickReturnOptions& o, const SimTK::Transform& X_GO)
    : options_(checked(o)), geometry_(o.pivotDistance, o.crankLength, o.formula), X_GO_(X_GO) {
  crank_ = Crank::driven(matter, matter.Ground(), X_GO_ * SimTK::Transform(R_OCrank()), o.crankLength, o.crankMass,
                         o.crankSpeed);
  build(matter, forces);
}

QuickReturnMechanism::QuickReturnMechanism(SimTK::SimbodyMatterSubsystem& matter, SimTK::GeneralForceSubsystem& forces,
                                           const SimTK::MobilizedBody& parent, const SimTK::Transform& X_BC,
                                           const QuickReturnOptions& o, const SimTK::Transform& X_GO)
    : options_(checked(o)), geometry_(o.pivotDistance, o.crankLength, o.formula), X_GO_(X_GO) {
  crank_ = Crank::welded(matter, parent, X_BC, o.crankLength, o.crankMass);
  build(matter, forces);
}

QuickReturnMechanism::QuickReturnMechanism(SimTK::SimbodyMatterSubsystem& matter, SimTK::GeneralForceSubsystem& forces,
                                           const FlexibleShaft& shaft, int node, const SimTK::Rotation& R_BC,
                                           const QuickReturnOptions& o, const SimTK::Transform& X_GO)
    : options_(checked(o)), geometry_(o.pivotDistance, o.crankLength, o.formula), X_GO_(X_GO) {
  if (!shaft.isModal())
    throw std::invalid_argument(
        "QuickReturnMechanism: the station constructor is for a modal shaft; weld the crank "
        "to the node body of shaft '" +
        shaft.getName() + "' instead");
  crank_ = Crank::onModalStation(o.crankLength, o.crankMass);
  build(matter, forces, &shaft, node, R_BC);
}

void QuickReturnMechanism::build(SimTK::SimbodyMatterSubsystem& matter, SimTK::GeneralForceSubsystem& forces,
                                 const FlexibleShaft* shaft, int node, const SimTK::Rotation& R_BC) {
  // options_ were validated by the constructor (QuickReturnOptions::validate).
  const SimTK::Transform X_GA = X_GO_ * SimTK::Transform(R_ORod(), SimTK::Vec3(0, 0, options_.pivotDistance));
  // A modal rod's in-plane basis is supported where the joint sits on average.
  if (options_.rod.representation == BeamRepresentation::Modal && options_.rod.modalSupportStation == 0)
    options_.rod.modalSupportStation = options_.pivotDistance;
  // ... and the pin slides over l_g -+ l_c (the out-of-plane static corrections' range).
  if (options_.rod.representation == BeamRepresentation::Modal && options_.rod.modalPinRange == 0)
    options_.rod.modalPinRange = options_.crankLength;
  rod_ = std::make_shared<FlexibleRod>(matter, forces, options_.rod, matter.Ground(), X_GA, RodRoot::Pin);
  joint_ = shaft ? SlidingJoint(matter, *rod_, *shaft, node, R_BC, crank_.getPinStation(), crank_.getAxis(),
                                options_.rotationalCondition, options_.smoothing)
                 : SlidingJoint(matter, *rod_, crank_.getBody(), crank_.getPinStation(), crank_.getAxis(),
                                options_.rotationalCondition, options_.smoothing);
  const Crank crank = crank_;
  driveMeter_ = PowerMeter(forces, [crank](const SimTK::State& s) { return crank.calcDrivePower(s); });
  const std::shared_ptr<FlexibleRod> rod = rod_;
  dampingMeter_ = PowerMeter(forces, [rod](const SimTK::State& s) { return rod->calcDissipatedPower(s); });
}

void QuickReturnMechanism::initialize(SimTK::State& s) const {
  double p0 = options_.initialCrankAngle;
  if (crank_.isDriven()) {
    crank_.setAngle(s, p0);
    crank_.setSpeed(s, options_.crankSpeed);
  } else {
    // Welded crank: its angle comes from the parent's configuration, which the
    // caller has set and realized to Stage::Position.
    p0 = calcCrankAngle(s);
  }
  const QuickReturnKinematics k = geometry_.calc(p0);
  rod_->setRootAngle(s, k.angle);
  rod_->setRootRate(s, k.dAngle * options_.crankSpeed);
  rod_->setUndeformed(s);
  driveMeter_.setEnergy(s, 0);
  dampingMeter_.setEnergy(s, 0);
}

double QuickReturnMechanism::calcCrankAngle(const SimTK::State& s) const {
  const SimTK::Vec3 x_O =
      ~X_GO_.R() * (crank_.hasBody() ? crank_.getBody().getBodyRotation(s).x() : joint_.calcPinFrame(s).R().x());
  return std::atan2(x_O[2], x_O[1]);
}

TipDeflection QuickReturnMechanism::calcTipDeflection(const SimTK::State& s) const {
  const double phi = geometry_.calcRodAngle(calcCrankAngle(s));
  return tipInFrameRotatedBy(s, std::remainder(rod_->getRootAngle(s) - phi, 2 * M_PI));
}

TipDeflection QuickReturnMechanism::calcTipDeflectionInPinFrame(const SimTK::State& s) const {
  // The line A -> J (actual pin) makes the angle atan2(Y, X) with F_x.
  const SimTK::Vec3 X = joint_.calcState(s).pinInRod;
  return tipInFrameRotatedBy(s, -std::atan2(X[1], X[0]));
}

// Tip of the rod in the frame R obtained from F by rotating -delta about F_z
// (delta = angle of F relative to R).
TipDeflection QuickReturnMechanism::tipInFrameRotatedBy(const SimTK::State& s, double delta) const {
  const int N = rod_->getNumNodes() - 1;
  const double L = rod_->getStation(N);
  const double uN = rod_->getNodeDisplacement(s, N, Ux), vN = rod_->getNodeDisplacement(s, N, Uy);
  TipDeflection t;
  t.u = std::cos(delta) * (L + uN) - std::sin(delta) * vN - L;
  t.v = std::sin(delta) * (L + uN) + std::cos(delta) * vN;
  t.w = rod_->getNodeDisplacement(s, N, Uz);
  t.beta = rod_->getNodeDisplacement(s, N, Ry);
  t.gamma = rod_->getNodeDisplacement(s, N, Rz) + delta;
  return t;
}

double QuickReturnMechanism::calcResidual(const SimTK::State& s) const {
  const SlidingJointState j = joint_.calcState(s);
  return std::max({std::abs(j.errors[0]), std::abs(j.errors[1]), std::abs(j.errors[2])});
}

SimTK::Vec3 QuickReturnMechanism::calcPivotForceOnRod(const SimTK::State& s) const {
  if (rod_->isModal())
    throw std::invalid_argument(
        "QuickReturnMechanism: the pivot reaction of a modal rod is not available (its "
        "rocker holds the rod's mass at A; FlexibleRod.h)");
  return rod_->getRootBody().findMobilizerReactionOnBodyAtMInGround(s)[1];
}

MechanismEnergy QuickReturnMechanism::calcEnergy(const SimTK::State& s) const {
  MechanismEnergy e;
  e.kinetic = crank_.hasBody() ? kineticEnergy(crank_.getBody(), s) : 0.0;  // else counted with the shaft
  for (const SimTK::MobilizedBody& b : rod_->getBodies()) e.kinetic += kineticEnergy(b, s);
  e.elastic = rod_->calcPotentialEnergy(s);
  e.driveWork = driveMeter_.getEnergy(s);
  e.dissipated = dampingMeter_.getEnergy(s);
  return e;
}

}  // namespace flexmech
