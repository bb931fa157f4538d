#include "flexmech/forces/BeamElasticForce.h"

#include <cmath>
#include <stdexcept>
#include <string>

namespace flexmech {

class BeamElasticForce::Impl : public SimTK::Force::Custom::Implementation {
 public:
  Impl(std::vector<NodeLink> nodes, std::vector<Matrix12> K, std::string name, double betaK)
      : nodes_(std::move(nodes)), links_(nodes_), K_(std::move(K)), name_(std::move(name)), betaK_(betaK) {}
  void realizeTopology(SimTK::State& s) const override { links_.allocate(s); }

  // q_e (rates = false) or qdot_e (rates = true) of element e.
  Eigen::Matrix<double, 12, 1> elementVector(const SimTK::State& s, int e, bool rates = false) const {
    Eigen::Matrix<double, 12, 1> q;
    const std::vector<ResolvedNodeLink>& nodes = links_.resolve(s);
    const ResolvedNodeLink& a = nodes[e];
    const ResolvedNodeLink& b = nodes[e + 1];
    const SimTK::Vector& x = rates ? s.getU() : s.getQ();
    auto get = [&](const ResolvedNodeLink& n, int d) { return rates ? n.getU(x, d) : n.getQ(x, d); };
    for (int d = 0; d < kDofsPerNode; ++d) {
      if (d == Rx) continue;
      q(d) = get(a, d);
      q(kDofsPerNode + d) = get(b, d);
    }
    // Twist from the difference of the spin angles (see the header).
    q(Rx) = 0;
    q(kDofsPerNode + Rx) = get(b, Rx) - get(a, Rx);
    return q;
  }

  void calcForce(const SimTK::State& s, SimTK::Vector_<SimTK::SpatialVec>&, SimTK::Vector_<SimTK::Vec3>&,
                 SimTK::Vector& mobilityForces) const override {
    const std::vector<ResolvedNodeLink>& nodes = links_.resolve(s);
    for (int e = 0; e < static_cast<int>(K_.size()); ++e) {
      Eigen::Matrix<double, 12, 1> q = elementVector(s, e);
      if (betaK_ != 0) q += betaK_ * elementVector(s, e, true);
      const Eigen::Matrix<double, 12, 1> f = -(K_[e] * q);
      for (int d = 0; d < kDofsPerNode; ++d) {
        if (d == Rx) continue;
        nodes[e].addForce(d, f(d), mobilityForces);
        nodes[e + 1].addForce(d, f(kDofsPerNode + d), mobilityForces);
      }
      // The twist coordinate t = phi_b - phi_a: dU/dphi_b = dU/dt, dU/dphi_a = -dU/dt.
      const double torque = f(kDofsPerNode + Rx);
      nodes[e + 1].addForce(Rx, torque, mobilityForces);
      nodes[e].addForce(Rx, -torque, mobilityForces);
    }
  }

  SimTK::Real calcPotentialEnergy(const SimTK::State& s) const override {
    double U = 0;
    for (int e = 0; e < static_cast<int>(K_.size()); ++e) {
      const Eigen::Matrix<double, 12, 1> q = elementVector(s, e);
      U += 0.5 * q.dot(K_[e] * q);
    }
    return U;
  }

  double dissipatedPower(const SimTK::State& s) const {
    if (betaK_ == 0) return 0.0;
    double P = 0;
    for (int e = 0; e < static_cast<int>(K_.size()); ++e) {
      const Eigen::Matrix<double, 12, 1> qd = elementVector(s, e, true);
      P += betaK_ * qd.dot(K_[e] * qd);
    }
    return P;
  }

  bool dependsOnlyOnPositions() const override { return betaK_ == 0; }

  LinearForceMatrices linearMatrices() const {
    LinearForceMatrices m;
    const int n = static_cast<int>(nodes_.size());
    std::vector<int> index(static_cast<size_t>(n) * kDofsPerNode, -1);
    for (int i = 0; i < n; ++i)
      for (int d = 0; d < kDofsPerNode; ++d)
        if (nodes_[i].carries(d)) {
          index[i * kDofsPerNode + d] = static_cast<int>(m.dofs.size());
          m.dofs.push_back({nodes_[i].body.getMobilizedBodyIndex(), nodes_[i].mobility[d], nodes_[i].sign[d]});
        }
    const int size = static_cast<int>(m.dofs.size());
    m.K = Eigen::MatrixXd::Zero(size, size);
    // The twist form equals K_e on the two spin angles (K_e's torsion rows sum
    // to zero), so the element matrix is assembled as it stands.
    for (int e = 0; e + 1 < n; ++e)
      for (int i = 0; i < 12; ++i) {
        const int gi = index[e * kDofsPerNode + i];
        if (gi < 0) continue;
        for (int j = 0; j < 12; ++j) {
          const int gj = index[e * kDofsPerNode + j];
          if (gj >= 0) m.K(gi, gj) += K_[e](i, j);
        }
      }
    m.C = betaK_ * m.K;
    return m;
  }

 private:
  std::vector<NodeLink> nodes_;
  NodeLinkSet links_;  // nodes_, resolved per State
  std::vector<Matrix12> K_;
  std::string name_;
  double betaK_;
};

BeamElasticForce::BeamElasticForce(SimTK::GeneralForceSubsystem& forces, std::vector<NodeLink> nodes,
                                   std::vector<Matrix12> K, std::string name, double betaK)
    : SimTK::Force::Custom(forces, [&]() -> Impl* {
        if (nodes.size() < 2 || K.size() + 1 != nodes.size())
          throw std::invalid_argument("BeamElasticForce '" + name + "': " + std::to_string(nodes.size()) +
                                      " nodes need " + std::to_string(nodes.empty() ? 0 : nodes.size() - 1) +
                                      " element stiffness matrices (got " + std::to_string(K.size()) + ")");
        if (!(betaK >= 0) || !std::isfinite(betaK))
          throw std::invalid_argument("BeamElasticForce '" + name + "': stiffness damping must be >= 0 (got " +
                                      std::to_string(betaK) + " s)");
        for (size_t e = 0; e < K.size(); ++e)
          for (int n : {static_cast<int>(Rx), kDofsPerNode + Rx})
            for (int j = 0; j < 12; ++j)
              if (j != Rx && j != kDofsPerNode + Rx && (K[e](n, j) != 0 || K[e](j, n) != 0))
                throw std::invalid_argument("BeamElasticForce '" + name + "': element " + std::to_string(e) +
                                            " couples torsion to dof " + std::to_string(j) + " (K = " +
                                            std::to_string(K[e](n, j)) + "); the twist form needs uncoupled torsion");
        return new Impl(std::move(nodes), std::move(K), name, betaK);
      }()) {}

const BeamElasticForce::Impl& BeamElasticForce::getImpl() const {
  return dynamic_cast<const Impl&>(getImplementation());
}

Eigen::Matrix<double, 12, 1> BeamElasticForce::calcElementVector(const SimTK::State& s, int e) const {
  return getImpl().elementVector(s, e);
}

double BeamElasticForce::calcPotentialEnergy(const SimTK::State& s) const { return getImpl().calcPotentialEnergy(s); }

double BeamElasticForce::calcDissipatedPower(const SimTK::State& s) const { return getImpl().dissipatedPower(s); }

LinearForceMatrices BeamElasticForce::calcLinearMatrices() const { return getImpl().linearMatrices(); }

}  // namespace flexmech
