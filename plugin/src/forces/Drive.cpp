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

}  // namespace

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
  SimTK::Force::MobilityConstantForce(forces, d.node_.body, SimTK::MobilizerUIndex(d.spin_.mobility),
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
  if (kind_ == Kind::PrescribedSpeed) return {spin_};
  return {};
}

}  // namespace flexmech
