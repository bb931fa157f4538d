#include "flexmech/forces/Unbalance.h"

#include <cmath>
#include <stdexcept>
#include <string>

namespace flexmech {

class Unbalance::Impl : public SimTK::Force::Custom::Implementation {
 public:
  Impl(NodeLink node, double me, double phase) : links_({std::move(node)}), me_(me), phase_(phase) {}
  void realizeTopology(SimTK::State& s) const override { links_.allocate(s); }
  void calcForce(const SimTK::State& s, SimTK::Vector_<SimTK::SpatialVec>&, SimTK::Vector_<SimTK::Vec3>&,
                 SimTK::Vector& mobilityForces) const override {
    const ResolvedNodeLink& n = links_.resolve(s)[0];
    const double angle = n.getQ(s.getQ(), Rx) + phase_, rate = n.getU(s.getU(), Rx);
    n.addForce(Uy, me_ * rate * rate * std::cos(angle), mobilityForces);
    n.addForce(Uz, me_ * rate * rate * std::sin(angle), mobilityForces);
  }
  SimTK::Real calcPotentialEnergy(const SimTK::State&) const override { return 0; }

 private:
  NodeLinkSet links_;
  double me_, phase_;
};

Unbalance::Unbalance(SimTK::GeneralForceSubsystem& forces, const FlexibleShaft& shaft, int node, double mass,
                     double eccentricity, double phase)
    : SimTK::Force::Custom(forces, [&] {
        const std::string where = "unbalance at node " + std::to_string(node) + " of shaft '" + shaft.getName() + "'";
        if (!(mass >= 0 && std::isfinite(mass) && eccentricity >= 0 && std::isfinite(eccentricity) &&
              std::isfinite(phase)))
          throw std::invalid_argument(where + ": mass and eccentricity must be finite and >= 0");
        for (int dof : {Uy, Uz, Rx})
          if (!shaft.carries(node, dof))
            throw std::invalid_argument(where + ": the node does not carry " + dofName(dof));
        return new Impl(shaft.getNodeLink(node), mass * eccentricity, phase);
      }()) {}

}  // namespace flexmech
