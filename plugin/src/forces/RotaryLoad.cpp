#include "flexmech/forces/RotaryLoad.h"

#include <cmath>
#include <stdexcept>
#include <string>

namespace flexmech {
namespace {

// tau = -T_L - c phi. on the node's spin.
class RotaryLoadImpl : public SimTK::Force::Custom::Implementation {
 public:
  RotaryLoadImpl(NodeLink node, double torque, double damping)
      : node_(std::move(node)), torque_(torque), damping_(damping) {}
  void calcForce(const SimTK::State& s, SimTK::Vector_<SimTK::SpatialVec>&, SimTK::Vector_<SimTK::Vec3>&,
                 SimTK::Vector& mobilityForces) const override {
    node_.addForce(s, Rx, -torque_ - damping_ * node_.getU(s, Rx), mobilityForces);
  }
  SimTK::Real calcPotentialEnergy(const SimTK::State&) const override { return 0; }
  bool dependsOnlyOnPositions() const override { return false; }

 private:
  NodeLink node_;
  double torque_, damping_;
};

std::string where(const FlexibleShaft& shaft, int node) {
  return "load at node " + std::to_string(node) + " of shaft '" + shaft.getName() + "'";
}

// A body's joint coordinate in the NodeLink's Rx slot (one coordinate, sign +1):
// the force and the powers read it as a node's spin.
NodeLink linkBody(const SimTK::MobilizedBody& body, int mobility, const std::string& what) {
  if (mobility < 0 || mobility > 5)
    throw std::invalid_argument(what + ": no mobility " + std::to_string(mobility) + " (a joint has 0 to 5)");
  NodeLink link;
  link.body = body;
  link.mobility[Rx] = mobility;
  return link;
}

}  // namespace

RotaryLoad RotaryLoad::constantTorque(SimTK::GeneralForceSubsystem& forces, const SimTK::MobilizedBody& body,
                                      int mobility, double loadTorque, const std::string& what) {
  if (!std::isfinite(loadTorque)) throw std::invalid_argument(what + ": the load torque must be finite");
  RotaryLoad l;
  l.kind_ = Kind::ConstantTorque;
  l.value_ = loadTorque;
  l.node_ = linkBody(body, mobility, what);
  l.force_ = SimTK::Force::Custom(forces, new RotaryLoadImpl(l.node_, loadTorque, 0));
  return l;
}

RotaryLoad RotaryLoad::damper(SimTK::GeneralForceSubsystem& forces, const SimTK::MobilizedBody& body, int mobility,
                              double damping, const std::string& what) {
  if (!(damping >= 0) || !std::isfinite(damping))
    throw std::invalid_argument(what + ": the damping c must be finite and >= 0 (got " + std::to_string(damping) + ")");
  RotaryLoad l;
  l.kind_ = Kind::Damper;
  l.value_ = damping;
  l.node_ = linkBody(body, mobility, what);
  l.force_ = SimTK::Force::Custom(forces, new RotaryLoadImpl(l.node_, 0, damping));
  return l;
}

RotaryLoad RotaryLoad::constantTorque(SimTK::GeneralForceSubsystem& forces, const FlexibleShaft& shaft, int node,
                                      double loadTorque) {
  if (!std::isfinite(loadTorque))
    throw std::invalid_argument(where(shaft, node) + ": the load torque must be finite [N m]");
  if (!shaft.carries(node, Rx)) throw std::invalid_argument(where(shaft, node) + ": the node does not carry the spin");
  RotaryLoad l;
  l.kind_ = Kind::ConstantTorque;
  l.value_ = loadTorque;
  l.node_ = shaft.getNodeLink(node);
  l.force_ = SimTK::Force::Custom(forces, new RotaryLoadImpl(l.node_, loadTorque, 0));
  return l;
}

RotaryLoad RotaryLoad::damper(SimTK::GeneralForceSubsystem& forces, const FlexibleShaft& shaft, int node,
                              double damping) {
  if (!(damping >= 0) || !std::isfinite(damping))
    throw std::invalid_argument(where(shaft, node) + ": the damping c must be finite and >= 0 [N m s/rad] (got " +
                                std::to_string(damping) + ")");
  if (!shaft.carries(node, Rx)) throw std::invalid_argument(where(shaft, node) + ": the node does not carry the spin");
  RotaryLoad l;
  l.kind_ = Kind::Damper;
  l.value_ = damping;
  l.node_ = shaft.getNodeLink(node);
  l.force_ = SimTK::Force::Custom(forces, new RotaryLoadImpl(l.node_, 0, damping));
  return l;
}

double RotaryLoad::calcTorque(const SimTK::State& s) const {
  return kind_ == Kind::ConstantTorque ? -value_ : -value_ * node_.getU(s, Rx);
}

double RotaryLoad::calcAbsorbedPower(const SimTK::State& s) const { return -calcTorque(s) * node_.getU(s, Rx); }

double RotaryLoad::calcDissipatedPower(const SimTK::State& s) const {
  return kind_ == Kind::Damper ? calcAbsorbedPower(s) : 0;
}

double RotaryLoad::calcInputPower(const SimTK::State& s) const {
  return kind_ == Kind::ConstantTorque ? -calcAbsorbedPower(s) : 0;
}

}  // namespace flexmech
