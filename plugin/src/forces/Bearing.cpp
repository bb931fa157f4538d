#include "flexmech/forces/Bearing.h"

#include <sstream>
#include <stdexcept>
#include <string>

namespace flexmech {
namespace {

void checkFinite(const Eigen::Matrix2d& A, const char* what, const std::string& where) {
  if (!A.allFinite()) {
    std::ostringstream o;
    o << where << ": " << what << " must be finite (got [" << A(0, 0) << ", " << A(0, 1) << "; " << A(1, 0) << ", "
      << A(1, 1) << "])";
    throw std::invalid_argument(o.str());
  }
}

}  // namespace

class Bearing::Impl : public SimTK::Force::Custom::Implementation {
 public:
  Impl(NodeLink node, SimTK::MobilizedBody housing, SimTK::Transform X_HB, bool toGround, Eigen::Matrix2d K,
       Eigen::Matrix2d C)
      : node_(std::move(node)),
        links_({node_}),
        housing_(std::move(housing)),
        X_HB_(X_HB),
        toGround_(toGround),
        K_(K),
        C_(C) {}
  void realizeTopology(SimTK::State& s) const override { links_.allocate(s); }

  // The node's origin N in Ground and its velocity: the node body's, or for a
  // modal shaft (frame S fixed in Ground) the station moved by (V, W) along S_y, S_z.
  SimTK::Vec3 findNodeLocation(const SimTK::State& s) const {
    if (!node_.isModal()) return node_.body.getBodyOriginLocation(s);
    const ResolvedNodeLink& n = links_.resolve(s)[0];
    return X_GS_ * SimTK::Vec3(station_, n.getQ(s.getQ(), Uy), n.getQ(s.getQ(), Uz));
  }
  SimTK::Vec3 findNodeVelocity(const SimTK::State& s) const {
    if (!node_.isModal()) return node_.body.getBodyOriginVelocity(s);
    const ResolvedNodeLink& n = links_.resolve(s)[0];
    return X_GS_.R() * SimTK::Vec3(0, n.getU(s.getU(), Uy), n.getU(s.getU(), Uz));
  }

  // r = p_N - p_Bo in Ground, and the bearing frame's orientation in Ground.
  void kinematics(const SimTK::State& s, Eigen::Vector2d* d, Eigen::Vector2d* ddot, SimTK::Vec3* p_GN) const {
    if (node_.isModal() && toGround_) {  // d = (V, W) exactly (Ground constructor)
      const ResolvedNodeLink& n = links_.resolve(s)[0];
      if (d) *d << n.getQ(s.getQ(), Uy), n.getQ(s.getQ(), Uz);
      if (ddot) *ddot << n.getU(s.getU(), Uy), n.getU(s.getU(), Uz);
      return;
    }
    const SimTK::Transform X_GB = housing_.getBodyTransform(s) * X_HB_;
    const SimTK::Vec3 pN = findNodeLocation(s);
    const SimTK::Vec3 r_G = pN - X_GB.p();
    const SimTK::Vec3 r_B = ~X_GB.R() * r_G;
    if (d) *d << r_B[1], r_B[2];
    if (p_GN) *p_GN = pN;
    if (ddot) {
      // Rate in H: (v_N - v_Bo) - w_GH x r, expressed in H.
      const SimTK::Vec3 vBo = housing_.findStationVelocityInGround(s, X_HB_.p());
      const SimTK::Vec3 w = housing_.getBodyAngularVelocity(s);
      const SimTK::Vec3 rel = findNodeVelocity(s) - vBo - w % r_G;
      const SimTK::Vec3 rel_B = ~X_GB.R() * rel;
      *ddot << rel_B[1], rel_B[2];
    }
  }

  void calcForce(const SimTK::State& s, SimTK::Vector_<SimTK::SpatialVec>& bodyForces, SimTK::Vector_<SimTK::Vec3>&,
                 SimTK::Vector& mobilityForces) const override {
    Eigen::Vector2d d, dd;
    if (node_.isModal() && toGround_) {  // d = (V, W), forces on the node's dofs (NodeLink.h)
      kinematics(s, &d, &dd, nullptr);
      const Eigen::Vector2d F = -(K_ * d + C_ * dd);
      const ResolvedNodeLink& n = links_.resolve(s)[0];
      n.addForce(Uy, F(0), mobilityForces);
      n.addForce(Uz, F(1), mobilityForces);
      return;
    }
    SimTK::Vec3 pN;
    kinematics(s, &d, &dd, &pN);
    const Eigen::Vector2d F = -(K_ * d + C_ * dd);
    const SimTK::Rotation R_GB = housing_.getBodyRotation(s) * X_HB_.R();
    const SimTK::Vec3 F_G = R_GB * SimTK::Vec3(0, F(0), F(1));
    if (node_.isModal()) {
      // On the modal node: the generalized forces conjugate to V and W, F_G along S_y
      // and S_z. A component along S_x (a housing turned about an axis normal to the
      // shaft) goes to Ground through the shaft's axial support, as a node body's
      // locked axial mobility takes it.
      const SimTK::Vec3 F_S = ~X_GS_.R() * F_G;
      const ResolvedNodeLink& n = links_.resolve(s)[0];
      n.addForce(Uy, F_S[1], mobilityForces);
      n.addForce(Uz, F_S[2], mobilityForces);
    } else {
      node_.body.applyForceToBodyPoint(s, SimTK::Vec3(0), F_G, bodyForces);
    }
    if (!toGround_) housing_.applyForceToBodyPoint(s, housing_.findStationAtGroundPoint(s, pN), -F_G, bodyForces);
  }

  SimTK::Real calcPotentialEnergy(const SimTK::State& s) const override {
    Eigen::Vector2d d;
    kinematics(s, &d, nullptr, nullptr);
    return 0.5 * d.dot(0.5 * (K_ + K_.transpose()) * d);
  }

  double dissipatedPower(const SimTK::State& s) const {
    Eigen::Vector2d d, dd;
    kinematics(s, &d, &dd, nullptr);
    return dd.dot(C_ * dd) + dd.dot(0.5 * (K_ - K_.transpose()) * d);
  }

  NodeLink node_;
  NodeLinkSet links_;  // node_, resolved per State for the modal path
  SimTK::MobilizedBody housing_;
  SimTK::Transform X_HB_;
  bool toGround_;
  Eigen::Matrix2d K_, C_;
  bool onNodeCoordinates_ = false;  // built by the Ground constructor: d = (V, W)
  SimTK::Transform X_GS_;           // modal shaft to a housing: its frame S in Ground
  double station_ = 0;              // and the node's station along S_x [m]
};

Bearing::Bearing(SimTK::GeneralForceSubsystem& forces, const FlexibleShaft& shaft, int node, const Eigen::Matrix2d& K,
                 const Eigen::Matrix2d& C)
    : SimTK::Force::Custom(forces, [&]() -> Impl* {
        const std::string where = "bearing at node " + std::to_string(node) + " of shaft '" + shaft.getName() + "'";
        checkFinite(K, "stiffness [N/m]", where);
        checkFinite(C, "damping [N s/m]", where);
        if (shaft.getParentIndex() != SimTK::GroundIndex)
          throw std::invalid_argument(where +
                                      ": a bearing to Ground needs a shaft whose parent is "
                                      "Ground (parent body index " +
                                      std::to_string(int(shaft.getParentIndex())) + "); use the housing constructor");
        if (!shaft.carries(node, Uy) || !shaft.carries(node, Uz))
          throw std::invalid_argument(where + ": the node (" + toString(shaft.getNodeCoordinates(node)) +
                                      ") carries no lateral displacement");
        const SimTK::Transform X_GB = shaft.getX_PS() * SimTK::Transform(SimTK::Vec3(shaft.getStation(node), 0, 0));
        Impl* impl = new Impl(shaft.getNodeLink(node), shaft.getNodeLink(node).body.getMatterSubsystem().getGround(),
                              X_GB, true, K, C);
        impl->onNodeCoordinates_ = true;
        return impl;
      }()) {}

Bearing::Bearing(SimTK::GeneralForceSubsystem& forces, const FlexibleShaft& shaft, int node,
                 const SimTK::MobilizedBody& housing, const SimTK::Transform& X_HB, const Eigen::Matrix2d& K,
                 const Eigen::Matrix2d& C)
    : SimTK::Force::Custom(forces, [&]() -> Impl* {
        const std::string where = "bearing at node " + std::to_string(node) + " of shaft '" + shaft.getName() + "'";
        checkFinite(K, "stiffness [N/m]", where);
        checkFinite(C, "damping [N s/m]", where);
        if (!shaft.carries(node, Uy) || !shaft.carries(node, Uz))
          throw std::invalid_argument(where + ": the node (" + toString(shaft.getNodeCoordinates(node)) +
                                      ") carries no lateral displacement");
        if (shaft.isModal() && shaft.getParentIndex() != SimTK::GroundIndex)
          throw std::invalid_argument(where +
                                      ": a bearing to a housing on a modal shaft needs the shaft's parent to be "
                                      "Ground (parent body index " +
                                      std::to_string(int(shaft.getParentIndex())) + ")");
        Impl* impl = new Impl(shaft.getNodeLink(node), housing, X_HB,
                              housing.getMobilizedBodyIndex() == SimTK::GroundIndex && !shaft.isModal(), K, C);
        impl->X_GS_ = shaft.getX_PS();
        impl->station_ = shaft.getStation(node);
        return impl;
      }()) {}

Bearing Bearing::isotropic(SimTK::GeneralForceSubsystem& forces, const FlexibleShaft& shaft, int node, double k,
                           double c) {
  return Bearing(forces, shaft, node, k * Eigen::Matrix2d::Identity(), c * Eigen::Matrix2d::Identity());
}

const Bearing::Impl& Bearing::getImpl() const { return dynamic_cast<const Impl&>(getImplementation()); }

const Eigen::Matrix2d& Bearing::getStiffness() const { return getImpl().K_; }
const Eigen::Matrix2d& Bearing::getDamping() const { return getImpl().C_; }

Eigen::Vector2d Bearing::calcDeflection(const SimTK::State& s) const {
  Eigen::Vector2d d;
  getImpl().kinematics(s, &d, nullptr, nullptr);
  return d;
}

Eigen::Vector2d Bearing::calcDeflectionRate(const SimTK::State& s) const {
  Eigen::Vector2d d, dd;
  getImpl().kinematics(s, &d, &dd, nullptr);
  return dd;
}

double Bearing::calcPotentialEnergy(const SimTK::State& s) const { return getImpl().calcPotentialEnergy(s); }

double Bearing::calcDissipatedPower(const SimTK::State& s) const { return getImpl().dissipatedPower(s); }

LinearForceMatrices Bearing::calcLinearMatrices() const {
  const Impl& b = getImpl();
  if (!b.onNodeCoordinates_)
    throw std::invalid_argument(
        "Bearing::calcLinearMatrices: only a bearing between Ground and a "
        "shaft on Ground has matrices on the node's own coordinates");
  LinearForceMatrices m;
  for (int dof : {static_cast<int>(Uy), static_cast<int>(Uz)})
    m.dofs.push_back({b.node_.body.getMobilizedBodyIndex(), b.node_.mobility[dof], b.node_.sign[dof]});
  m.K = b.K_;
  m.C = b.C_;
  return m;
}

}  // namespace flexmech
