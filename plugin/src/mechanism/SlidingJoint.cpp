#include "flexmech/mechanism/SlidingJoint.h"

#include <cmath>
#include <array>
#include <limits>
#include <map>
#include <sstream>
#include <stdexcept>

namespace flexmech {
namespace {
constexpr int kRodDofs[5] = {Ux, Uy, Uz, Ry, Rz};
using F = CenterlineSample;
}  // namespace

class SlidingJoint::Impl : public SimTK::Constraint::Custom::Implementation {
 public:
  Impl(SimTK::SimbodyMatterSubsystem& matter, const FlexibleRod& rod, const SimTK::MobilizedBody& pin,
       const SimTK::Vec3& p, const SimTK::Vec3& axis, bool rotational, double smoothing)
      : Implementation(matter, rotational ? 3 : 2, 0, 0),
        centerline_(rod.getNodeStations(), rod.getNodeElements(), smoothing),
        p_(p), axis_(axis.normalize()), rotational_(rotational), n_(rod.getNumNodes()) {
    root_ = addConstrainedBody(rod.getRootBody());
    pin_ = addConstrainedBody(pin);
    // Every coordinate a node dof reads (node mobilizers or modal carriers,
    // NodeLink.h) is a constrained mobilizer, each added once.
    std::map<int, SimTK::ConstrainedMobilizerIndex> added;
    std::map<std::pair<int, int>, int> coordinateOf;
    auto coordinate = [&](const SimTK::MobilizedBody& b, int q) {
      const int index = b.getMobilizedBodyIndex();
      auto it = added.find(index);
      if (it == added.end()) it = added.emplace(index, addConstrainedMobilizer(b)).first;
      auto c = coordinateOf.find({index, q});
      if (c == coordinateOf.end()) {
        c = coordinateOf.emplace(std::pair{index, q}, static_cast<int>(coordinates_.size())).first;
        coordinates_.push_back({it->second, SimTK::MobilizerQIndex(q)});
      }
      return c->second;
    };
    terms_.resize(n_);
    for (int i = 0; i < n_; ++i) {
      const NodeLink& l = rod.getNodeLink(i);
      for (int dof : kRodDofs) {
        if (l.mobility[dof] >= 0) terms_[i][dof].push_back({coordinate(l.body, l.mobility[dof]), l.sign[dof]});
        for (const ModalTerm& t : l.modal[dof]) terms_[i][dof].push_back({coordinate(t.carrier, 0), t.coefficient});
      }
    }
  }
  Implementation* clone() const override { return new Impl(*this); }

  // ---- node values -------------------------------------------------------
  // A node dof is a combination of the rod's coordinates (NodeLink.h): each
  // coordinate is read from the State once, then combined.
  struct Coordinate {
    SimTK::ConstrainedMobilizerIndex mobilizer;
    SimTK::MobilizerQIndex q;
  };
  struct Term {
    int coordinate = 0;
    double c = 0;
  };
  template <class Get>
  Eigen::MatrixXd nodes(Get get) const {
    Eigen::VectorXd x(coordinates_.size());
    for (size_t j = 0; j < coordinates_.size(); ++j) x(j) = get(coordinates_[j].mobilizer, coordinates_[j].q);
    Eigen::MatrixXd q = Eigen::MatrixXd::Zero(n_, 6);
    for (int i = 0; i < n_; ++i)
      for (int dof : kRodDofs)
        for (const Term& t : terms_[i][dof]) q(i, dof) += t.c * x(t.coordinate);
    return q;
  }
  Eigen::MatrixXd qFromState(const SimTK::State& s) const {
    return nodes([&](SimTK::ConstrainedMobilizerIndex m, SimTK::MobilizerQIndex k) { return getOneQFromState(s, m, k); });
  }
  Eigen::MatrixXd qdotFromState(const SimTK::State& s) const {
    return nodes([&](SimTK::ConstrainedMobilizerIndex m, SimTK::MobilizerQIndex k) { return getOneQDotFromState(s, m, k); });
  }
  static double f(const CenterlineSample& smp, int field, const Eigen::MatrixXd& q, int order) {
    return RodCenterline::value(smp.terms[field], q, order);
  }
  // Station s with s + u(s) = X (Newton; u is piecewise polynomial, 1 + u_s > 0).
  // A solve that does not converge is an error, not a result.
  double solve(double X, const Eigen::MatrixXd& q, CenterlineSample& smp) const {
    double s = X;
    for (int it = 0; it < 50; ++it) {
      smp = centerline_.sample(s);
      const double g = s + f(smp, F::U, q, 0) - X;
      const double step = -g / (1 + f(smp, F::U, q, 1));
      s += step;
      if (std::abs(step) < 1e-15 * (1 + std::abs(s))) {
        smp = centerline_.sample(s);
        return s;
      }
    }
    std::ostringstream o;
    o << "sliding joint: the station where the pin meets the rod did not converge (pin at x = " << X
      << " m in the rod frame, last station " << s << " m)";
    throw std::runtime_error(o.str());
  }
  struct Pos {
    SimTK::Rotation R;   // R_AF
    SimTK::Vec3 d;       // P - A, in A
    SimTK::Vec3 X;       // R^T d
    SimTK::Vec3 z;       // pin axis in A
    Eigen::MatrixXd q;
    CenterlineSample smp;
    double s = 0;
  };
  Pos position(const SimTK::Transform& X_AF, const SimTK::Transform& X_AC, Eigen::MatrixXd q) const {
    Pos P;
    P.R = X_AF.R();
    P.d = X_AC * p_ - X_AF.p();
    P.X = ~P.R * P.d;
    P.z = X_AC.R() * axis_;
    P.q = std::move(q);
    P.s = solve(P.X[0], P.q, P.smp);
    return P;
  }
  // Everything the velocity, acceleration and force calls share at one
  // configuration, computed once per Position stage in a lazy cache entry.
  void realizeTopology(SimTK::State& s) const override {
    positionCache_ = getMatterSubsystem().allocateLazyCacheEntry(s, SimTK::Stage::Position, new SimTK::Value<Pos>());
  }
  const Pos& positionFromState(const SimTK::State& s) const {
    const SimTK::SimbodyMatterSubsystem& matter = getMatterSubsystem();
    if (!matter.isCacheValueRealized(s, positionCache_)) {
      SimTK::Value<Pos>::updDowncast(matter.updCacheEntry(s, positionCache_)).upd() =
          position(getBodyTransformFromState(s, root_), getBodyTransformFromState(s, pin_), qFromState(s));
      matter.markCacheValueRealized(s, positionCache_);
    }
    return SimTK::Value<Pos>::downcast(matter.getCacheEntry(s, positionCache_)).get();
  }
  // Set once by realizeTopology: an index into every State's cache, not State data.
  mutable SimTK::CacheEntryIndex positionCache_;

  // ---- errors ------------------------------------------------------------
  void calcPositionErrors(const SimTK::State& s, const SimTK::Array_<SimTK::Transform, SimTK::ConstrainedBodyIndex>& X_AB,
                          const SimTK::Array_<SimTK::Real, SimTK::ConstrainedQIndex>& cq,
                          SimTK::Array_<SimTK::Real>& perr) const override {
    const Pos P = position(X_AB[root_], X_AB[pin_],
                           nodes([&](SimTK::ConstrainedMobilizerIndex m, SimTK::MobilizerQIndex k) { return getOneQ(s, cq, m, k); }));
    perr[0] = f(P.smp, F::V, P.q, 0) - P.X[1];
    perr[1] = f(P.smp, F::W, P.q, 0) - P.X[2];
    if (rotational_) perr[2] = f(P.smp, F::Beta, P.q, 0) - (~P.R * P.z)[0];
  }

  void calcPositionDotErrors(const SimTK::State& s, const SimTK::Array_<SimTK::SpatialVec, SimTK::ConstrainedBodyIndex>& V_AB,
                             const SimTK::Array_<SimTK::Real, SimTK::ConstrainedQIndex>& cqd,
                             SimTK::Array_<SimTK::Real>& pverr) const override {
    const Pos& P = positionFromState(s);
    const SimTK::Vec3& wF = V_AB[root_][0];
    const SimTK::Vec3 dd = findStationVelocity(s, V_AB, pin_, p_) - V_AB[root_][1];
    const SimTK::Vec3 Xd = ~P.R * (dd - wF % P.d);
    const Eigen::MatrixXd qd =
        nodes([&](SimTK::ConstrainedMobilizerIndex m, SimTK::MobilizerQIndex k) { return getOneQDot(s, cqd, m, k); });
    const double sd = (Xd[0] - f(P.smp, F::U, qd, 0)) / (1 + f(P.smp, F::U, P.q, 1));
    pverr[0] = f(P.smp, F::V, P.q, 1) * sd + f(P.smp, F::V, qd, 0) - Xd[1];
    pverr[1] = f(P.smp, F::W, P.q, 1) * sd + f(P.smp, F::W, qd, 0) - Xd[2];
    if (rotational_) {
      const SimTK::Vec3 nd = ~P.R * ((V_AB[pin_][0] - wF) % P.z);
      pverr[2] = f(P.smp, F::Beta, P.q, 1) * sd + f(P.smp, F::Beta, qd, 0) - nd[0];
    }
  }

  void calcPositionDotDotErrors(const SimTK::State& s, const SimTK::Array_<SimTK::SpatialVec, SimTK::ConstrainedBodyIndex>& A_AB,
                                const SimTK::Array_<SimTK::Real, SimTK::ConstrainedQIndex>& cqdd,
                                SimTK::Array_<SimTK::Real>& paerr) const override {
    const Pos& P = positionFromState(s);
    const SimTK::SpatialVec& VF = getBodyVelocityFromState(s, root_);
    const SimTK::SpatialVec& VC = getBodyVelocityFromState(s, pin_);
    const SimTK::Vec3& wF = VF[0];
    const SimTK::Vec3& alF = A_AB[root_][0];
    const SimTK::Vec3 dd = findStationVelocityFromState(s, pin_, p_) - VF[1];
    const SimTK::Vec3 ddd = findStationAcceleration(s, A_AB, pin_, p_) - A_AB[root_][1];
    const SimTK::Vec3 Xd = ~P.R * (dd - wF % P.d);
    const SimTK::Vec3 Xdd = ~P.R * (ddd - alF % P.d - 2 * (wF % dd) + wF % (wF % P.d));
    const Eigen::MatrixXd qd = qdotFromState(s);
    const Eigen::MatrixXd qdd =
        nodes([&](SimTK::ConstrainedMobilizerIndex m, SimTK::MobilizerQIndex k) { return getOneQDotDot(s, cqdd, m, k); });
    const double us = f(P.smp, F::U, P.q, 1);
    const double sd = (Xd[0] - f(P.smp, F::U, qd, 0)) / (1 + us);
    const double sdd = (Xdd[0] - f(P.smp, F::U, qdd, 0) - f(P.smp, F::U, P.q, 2) * sd * sd -
                        2 * f(P.smp, F::U, qd, 1) * sd) / (1 + us);
    auto second = [&](int field) {
      return f(P.smp, field, P.q, 2) * sd * sd + 2 * f(P.smp, field, qd, 1) * sd +
             f(P.smp, field, P.q, 1) * sdd + f(P.smp, field, qdd, 0);
    };
    paerr[0] = second(F::V) - Xdd[1];
    paerr[1] = second(F::W) - Xdd[2];
    if (rotational_) {
      const SimTK::Vec3& wC = VC[0];
      const SimTK::Vec3& alC = A_AB[pin_][0];
      const SimTK::Vec3 zd = wC % P.z;
      const SimTK::Vec3 zdd = alC % P.z + wC % zd;
      const SimTK::Vec3 ndd = ~P.R * (zdd - alF % P.z - 2 * (wF % zd) + wF % (wF % P.z));
      paerr[2] = second(F::Beta) - ndd[0];
    }
  }

  void addInPositionConstraintForces(const SimTK::State& s, const SimTK::Array_<SimTK::Real>& lambda,
                                     SimTK::Array_<SimTK::SpatialVec, SimTK::ConstrainedBodyIndex>& bodyForcesInA,
                                     SimTK::Array_<SimTK::Real, SimTK::ConstrainedQIndex>& qForces) const override {
    const Pos& P = positionFromState(s);
    const double k = 1 / (1 + f(P.smp, F::U, P.q, 1));
    const int fields[3] = {F::V, F::W, F::Beta};
    const int m = rotational_ ? 3 : 2;
    SimTK::Vec3 c(0);
    for (int i = 0; i < m; ++i) {
      c[0] += lambda[i] * f(P.smp, fields[i], P.q, 1) * k;
      if (i < 2) c[i + 1] -= lambda[i];
    }
    const SimTK::Vec3 fA = P.R * c;
    addInStationForce(s, pin_, p_, fA, bodyForcesInA);
    addInStationForce(s, root_, P.X, -fA, bodyForcesInA);
    if (rotational_) {
      const SimTK::Vec3 t = P.z % P.R.x();
      addInBodyTorque(s, pin_, -lambda[2] * t, bodyForcesInA);
      addInBodyTorque(s, root_, lambda[2] * t, bodyForcesInA);
    }
    Eigen::MatrixXd coef = Eigen::MatrixXd::Zero(n_, 6);
    for (int i = 0; i < m; ++i) {
      for (const CenterlineTerm& t : P.smp.terms[fields[i]]) coef(t.node, t.dof) += lambda[i] * t.n;
      const double r = f(P.smp, fields[i], P.q, 1) * k;
      for (const CenterlineTerm& t : P.smp.terms[F::U]) coef(t.node, t.dof) -= lambda[i] * r * t.n;
    }
    for (int i = 0; i < n_; ++i)
      for (int dof : kRodDofs)
        if (coef(i, dof) != 0)
          for (const Term& t : terms_[i][dof])
            addInOneQForce(s, coordinates_[t.coordinate].mobilizer, coordinates_[t.coordinate].q, t.c * coef(i, dof),
                           qForces);
  }

  SlidingJointState calcState(const SimTK::State& s) const {
    const Pos& P = positionFromState(s);
    SlidingJointState out;
    out.station = P.s;
    out.pinInRod = P.X;
    out.errors[0] = f(P.smp, F::V, P.q, 0) - P.X[1];
    out.errors[1] = f(P.smp, F::W, P.q, 0) - P.X[2];
    out.errors[2] = rotational_ ? f(P.smp, F::Beta, P.q, 0) - (~P.R * P.z)[0] : 0.0;
    if (s.getSystemStage() >= SimTK::Stage::Velocity) {
      const SimTK::SpatialVec& VF = getBodyVelocityFromState(s, root_);
      const SimTK::Vec3 dd = findStationVelocityFromState(s, pin_, p_) - VF[1];
      const SimTK::Vec3 Xd = ~P.R * (dd - VF[0] % P.d);
      const Eigen::MatrixXd qd = qdotFromState(s);
      out.stationRate = (Xd[0] - f(P.smp, F::U, qd, 0)) / (1 + f(P.smp, F::U, P.q, 1));
    }
    return out;
  }

  RodCenterline centerline_;
  SimTK::Vec3 p_, axis_;
  bool rotational_;
  int n_;
  SimTK::ConstrainedBodyIndex root_, pin_;
  std::vector<Coordinate> coordinates_;
  std::vector<std::array<std::vector<Term>, 6>> terms_;  // per node and dof
};

SlidingJoint::SlidingJoint(SimTK::SimbodyMatterSubsystem& matter, const FlexibleRod& rod,
                           const SimTK::MobilizedBody& pinBody, const SimTK::Vec3& pinStation,
                           const SimTK::Vec3& pinAxis, bool rotationalCondition, double smoothing)
    : SimTK::Constraint::Custom(new Impl(matter, rod, pinBody, pinStation, pinAxis, rotationalCondition, smoothing)) {}

const SlidingJoint::Impl& SlidingJoint::getImpl() const {
  return dynamic_cast<const Impl&>(getImplementation());
}
bool SlidingJoint::hasRotationalCondition() const { return getImpl().rotational_; }
const RodCenterline& SlidingJoint::getCenterline() const { return getImpl().centerline_; }
SlidingJointState SlidingJoint::calcState(const SimTK::State& s) const { return getImpl().calcState(s); }

SimTK::Vec3 SlidingJoint::calcForceOnRod(const SimTK::State& s) const {
  // Simbody reports constraint body forces with the sign of the left-hand side
  // (-G^T lambda moved across); the physical force on the pin body is minus its
  // entry, and the rod receives the opposite of that.
  const SimTK::Vector_<SimTK::SpatialVec> F = getConstrainedBodyForcesAsVector(s);
  return F[getImpl().pin_][1];
}

}  // namespace flexmech
