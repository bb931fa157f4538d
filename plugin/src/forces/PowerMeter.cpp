#include "flexmech/forces/PowerMeter.h"

#include <stdexcept>

namespace flexmech {

class PowerMeter::Impl : public SimTK::Force::Custom::Implementation {
 public:
  Impl(SimTK::SubsystemIndex sub, std::function<double(const SimTK::State&)> p) : sub_(sub), power_(std::move(p)) {}
  void calcForce(const SimTK::State&, SimTK::Vector_<SimTK::SpatialVec>&, SimTK::Vector_<SimTK::Vec3>&,
                 SimTK::Vector&) const override {}
  SimTK::Real calcPotentialEnergy(const SimTK::State&) const override { return 0; }
  void realizeTopology(SimTK::State& s) const override { z_ = s.allocateZ(sub_, SimTK::Vector(1, 0.0)); }
  void realizeAcceleration(const SimTK::State& s) const override { s.updZDot(sub_)[z_] = power_(s); }
  SimTK::SubsystemIndex sub_;
  std::function<double(const SimTK::State&)> power_;
  mutable SimTK::ZIndex z_;  // set once, at realizeTopology
};

PowerMeter::PowerMeter(SimTK::GeneralForceSubsystem& forces, std::function<double(const SimTK::State&)> power)
    : SimTK::Force::Custom(forces, [&]() -> Impl* {
        if (!power) throw std::invalid_argument("PowerMeter: the power function is empty");
        return new Impl(forces.getMySubsystemIndex(), std::move(power));
      }()) {}

const PowerMeter::Impl& PowerMeter::getImpl() const { return dynamic_cast<const Impl&>(getImplementation()); }

double PowerMeter::getEnergy(const SimTK::State& s) const { return s.getZ(getImpl().sub_)[getImpl().z_]; }

void PowerMeter::setEnergy(SimTK::State& s, double v) const { s.updZ(getImpl().sub_)[getImpl().z_] = v; }

}  // namespace flexmech
