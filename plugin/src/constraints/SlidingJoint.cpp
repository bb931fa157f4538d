#include "flexmech/constraints/SlidingJoint.h"

#include "../constraints/ConstrainedQLayout.h"

#include <cmath>
#include <array>
#include <limits>
#include <map>
#include <sstream>
#include <stdexcept>
#include <tuple>

namespace flexmech {
namespace {
constexpr int kRodDofs[5] = {Ux, Uy, Uz, Ry, Rz};
using F = CenterlineSample;
}  // namespace

class SlidingJoint::Impl : public SimTK::Constraint::Custom::Implementation {
 public:
  // pin: a body; or, with station != nullptr, a modal shaft's node without a
  // body (then `pin` is unused and X_BC places C in the node frame).
  Impl(SimTK::SimbodyMatterSubsystem& matter, const FlexibleRod& rod, const SimTK::MobilizedBody* pin,
       const FlexibleShaft* shaft, int node, const SimTK::Rotation& R_BC, const SimTK::Vec3& p,
       const SimTK::Vec3& axis, bool rotational, double smoothing)
      : Implementation(matter, rotational ? 3 : 2, 0, 0),
        centerline_(rod.getNodeStations(), rod.getNodeElements(), smoothing),
        p_(p), axis_(axis.normalize()), rotational_(rotational), n_(rod.getNumNodes()) {
    root_ = addConstrainedBody(rod.getRootBody());
    if (pin) {
      pin_ = addConstrainedBody(*pin);
    } else {
      // Ground joins so that the ancestor frame A is Ground, where the station's
      // motion is computed.
      pin_ = addConstrainedBody(matter.Ground());
      station_ = true;
      X_GS_ = shaft->getX_PS();
      x_ = shaft->getStation(node);
      R_BC_ = R_BC;
    }
    // Every coordinate a node dof reads (NodeLink.h) is added once: the q of a
    // constrained mobilizer (node bodies, the rocker's carriers), or, for a
    // carrier along a Ground axis, that coordinate of a constrained body.
    std::map<int, SimTK::ConstrainedMobilizerIndex> mobilizers;
    std::map<int, SimTK::ConstrainedBodyIndex> bodies;
    std::map<std::tuple<int, int, bool>, int> coordinateOf;
    auto coordinate = [&](const SimTK::MobilizedBody& b, int q, bool alongGroundAxis) {
      const int index = b.getMobilizedBodyIndex();
      auto c = coordinateOf.find({index, q, alongGroundAxis});
      if (c != coordinateOf.end()) return c->second;
      Coordinate added;
      if (alongGroundAxis) {
        auto it = bodies.find(index);
        if (it == bodies.end()) it = bodies.emplace(index, addConstrainedBody(b)).first;
        added.body = it->second;
        added.axis = q;
      } else {
        auto it = mobilizers.find(index);
        if (it == mobilizers.end()) {
          it = mobilizers.emplace(index, addConstrainedMobilizer(b)).first;
          layout_.add(b);
        }
        added.mobilizer = it->second;
        added.q = SimTK::MobilizerQIndex(q);
      }
      coordinates_.push_back(added);
      return coordinateOf[{index, q, alongGroundAxis}] = static_cast<int>(coordinates_.size()) - 1;
    };
    auto mapLink = [&](const NodeLink& l, std::array<std::vector<Term>, 6>& out, std::initializer_list<int> dofs) {
      for (int dof : dofs) {
        if (l.mobility[dof] >= 0) out[dof].push_back({coordinate(l.body, l.mobility[dof], false), l.sign[dof]});
        for (const ModalTerm& t : l.modal[dof])
          out[dof].push_back({coordinate(t.carrier, t.mobility, t.alongGroundAxis), t.coefficient});
      }
    };
    terms_.resize(n_);
    for (int i = 0; i < n_; ++i) mapLink(rod.getNodeLink(i), terms_[i], {Ux, Uy, Uz, Ry, Rz});
    if (station_) mapLink(shaft->getNodeLink(node), stationTerms_, {Uy, Uz, Rx, Ry, Rz});
  }
  Implementation* clone() const override { return new Impl(*this); }

  // ---- node values -------------------------------------------------------
  // A node dof is a combination of the rod's coordinates (NodeLink.h): each
  // coordinate is read once, then combined. A body coordinate (axis >= 0) is
  // the Ground coordinate `axis` of a carrier's origin (A is Ground whenever
  // one exists: the carrier is Ground's child); its rates and accelerations
  // are those of the origin, and a force on it is a body force along the axis.
  struct Coordinate {
    SimTK::ConstrainedMobilizerIndex mobilizer;
    SimTK::MobilizerQIndex q;
    SimTK::ConstrainedBodyIndex body;
    int axis = -1;
  };
  struct Term {
    int coordinate = 0;
    double c = 0;
  };
  static double originCoordinate(const SimTK::Transform& X_AB, int axis) { return X_AB.p()[axis]; }
  static double originCoordinate(const SimTK::SpatialVec& V_AB, int axis) { return V_AB[1][axis]; }
  // Reads coordinates from one of Simbody's pairs of arrays: (X_AB, q),
  // (V_AB, qdot) or (A_AB, qdotdot).
  template <class BodyArray>
  auto reader(const SimTK::State& s, const BodyArray& bodies,
              const SimTK::Array_<SimTK::Real, SimTK::ConstrainedQIndex>& x) const {
    const std::vector<int>& offset = layout_.getOffsets(getMatterSubsystem(), s);
    return [&bodies, &x, &offset](const Coordinate& c) {
      return c.axis >= 0 ? originCoordinate(bodies[c.body], c.axis) : x[SimTK::ConstrainedQIndex(offset[c.mobilizer] + c.q)];
    };
  }
  auto positionReader(const SimTK::State& s) const {
    return [this, &s](const Coordinate& c) {
      return c.axis >= 0 ? getBodyTransformFromState(s, c.body).p()[c.axis] : getOneQFromState(s, c.mobilizer, c.q);
    };
  }
  auto rateReader(const SimTK::State& s) const {
    return [this, &s](const Coordinate& c) {
      return c.axis >= 0 ? getBodyVelocityFromState(s, c.body)[1][c.axis] : getOneQDotFromState(s, c.mobilizer, c.q);
    };
  }
  // The generalized force f conjugate to coordinate c.
  static void addInForce(const Coordinate& c, double f, const std::vector<int>& offset,
                         SimTK::Array_<SimTK::SpatialVec, SimTK::ConstrainedBodyIndex>& bodyForcesInA,
                         SimTK::Array_<SimTK::Real, SimTK::ConstrainedQIndex>& qForces) {
    if (c.axis >= 0) bodyForcesInA[c.body][1][c.axis] += f;
    else qForces[SimTK::ConstrainedQIndex(offset[c.mobilizer] + c.q)] += f;
  }
  template <class Get>
  Eigen::MatrixXd nodes(Get get) const {
    Eigen::VectorXd x(coordinates_.size());
    for (size_t j = 0; j < coordinates_.size(); ++j) x(j) = get(coordinates_[j]);
    Eigen::MatrixXd q = Eigen::MatrixXd::Zero(n_, 6);
    for (int i = 0; i < n_; ++i)
      for (int dof : kRodDofs)
        for (const Term& t : terms_[i][dof]) q(i, dof) += t.c * x(t.coordinate);
    return q;
  }
  // ---- the pin's frame C ------------------------------------------------
  // For a pin on a modal shaft's station, C follows from the node's dofs
  // d = (V, W, phi, B, Gamma) in the shaft frame S (fixed in Ground):
  //   R_SB = Rz(Gamma) Ry(B) Rx(phi),  p_SB = (x, V, W)      (FlexibleShaft.h)
  //   w    = Gamma. z + B. y' + phi. x'',   y' = Rz(Gamma) y,  x'' = R_SB x
  //   alpha = Gamma.. z + B.. y' + B. Gamma. (z x y') + phi.. x'' + phi. (w12 x x''),
  //           w12 = Gamma. z + B. y'
  //   v = (0, V., W.),  a = (0, V.., W..)
  // and a spatial force (torque T, force F at C's origin) does the work of the
  // generalized forces Q_V = F.y, Q_W = F.z, Q_Gamma = T.z, Q_B = T.y', Q_phi = T.x''
  // (in Ground), the transpose of the same Jacobian.
  struct StationDofs {
    double V = 0, W = 0, phi = 0, B = 0, Gamma = 0;
  };
  template <class Get>
  StationDofs stationDofs(Get get) const {
    auto value = [&](int dof) {
      double v = 0;
      for (const Term& t : stationTerms_[dof]) v += t.c * get(coordinates_[t.coordinate]);
      return v;
    };
    return {value(Uy), value(Uz), value(Rx), value(Ry), value(Rz)};
  }
  struct StationAxes {
    SimTK::Rotation R_SB;
    SimTK::Vec3 z, y1, x2;  // in S
  };
  static StationAxes axes(const StationDofs& d) {
    StationAxes a;
    const SimTK::Rotation Rz(d.Gamma, SimTK::ZAxis), Ry(d.B, SimTK::YAxis), Rx(d.phi, SimTK::XAxis);
    a.R_SB = Rz * Ry * Rx;
    a.z = SimTK::Vec3(0, 0, 1);
    a.y1 = Rz * SimTK::Vec3(0, 1, 0);
    a.x2 = a.R_SB * SimTK::Vec3(1, 0, 0);
    return a;
  }
  SimTK::Transform stationTransform(const StationDofs& d) const {
    return X_GS_ * SimTK::Transform(axes(d).R_SB, SimTK::Vec3(x_, d.V, d.W)) * SimTK::Transform(R_BC_);
  }
  // C's angular and linear velocity in Ground.
  SimTK::SpatialVec stationVelocity(const StationDofs& d, const StationDofs& r) const {
    const StationAxes a = axes(d);
    const SimTK::Vec3 w = r.Gamma * a.z + r.B * a.y1 + r.phi * a.x2;
    return {X_GS_.R() * w, X_GS_.R() * SimTK::Vec3(0, r.V, r.W)};
  }
  SimTK::SpatialVec stationAcceleration(const StationDofs& d, const StationDofs& r, const StationDofs& ra) const {
    const StationAxes a = axes(d);
    const SimTK::Vec3 w12 = r.Gamma * a.z + r.B * a.y1;
    const SimTK::Vec3 al = ra.Gamma * a.z + ra.B * a.y1 + r.B * r.Gamma * (a.z % a.y1) + ra.phi * a.x2 +
                           r.phi * (w12 % a.x2);
    return {X_GS_.R() * al, X_GS_.R() * SimTK::Vec3(0, ra.V, ra.W)};
  }
  void addInStationGeneralizedForces(const StationDofs& d, const SimTK::Vec3& T, const SimTK::Vec3& Fo,
                                     const std::vector<int>& offset,
                                     SimTK::Array_<SimTK::SpatialVec, SimTK::ConstrainedBodyIndex>& bodyForcesInA,
                                     SimTK::Array_<SimTK::Real, SimTK::ConstrainedQIndex>& qForces) const {
    const StationAxes a = axes(d);
    const SimTK::Rotation& R = X_GS_.R();
    const double Q[6] = {0, ~Fo * (R * SimTK::Vec3(0, 1, 0)), ~Fo * (R * a.z), ~T * (R * a.x2), ~T * (R * a.y1), ~T * (R * a.z)};
    for (int dof : {Uy, Uz, Rx, Ry, Rz})
      for (const Term& t : stationTerms_[dof]) addInForce(coordinates_[t.coordinate], t.c * Q[dof], offset, bodyForcesInA, qForces);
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
    SimTK::Transform X_AC;  // the pin's frame
    StationDofs pin;        // its dofs, for a pin on a modal station
  };
  Pos position(const SimTK::Transform& X_AF, const SimTK::Transform& X_AC, Eigen::MatrixXd q) const {
    Pos P;
    P.R = X_AF.R();
    P.d = X_AC * p_ - X_AF.p();
    P.X = ~P.R * P.d;
    P.z = X_AC.R() * axis_;
    P.q = std::move(q);
    P.s = solve(P.X[0], P.q, P.smp);
    P.X_AC = X_AC;
    return P;
  }
  // Everything the velocity, acceleration and force calls share at one
  // configuration, computed once per Position stage in a lazy cache entry.
  void realizeTopology(SimTK::State& s) const override {
    positionCache_ = getMatterSubsystem().allocateLazyCacheEntry(s, SimTK::Stage::Position, new SimTK::Value<Pos>());
    rateCache_ = getMatterSubsystem().allocateLazyCacheEntry(s, SimTK::Stage::Velocity, new SimTK::Value<Rates>());
    layout_.allocate(getMatterSubsystem(), s);
  }
  // Rates of the rod's node dofs and of the pin (Velocity stage) and the pin's
  // frame velocity in A.
  struct Rates {
    Eigen::MatrixXd qd;
    SimTK::SpatialVec V_AC;
    StationDofs pinRates;
  };
  const Rates& ratesFromCache(const SimTK::State& s) const {
    const SimTK::SimbodyMatterSubsystem& matter = getMatterSubsystem();
    if (!matter.isCacheValueRealized(s, rateCache_)) {
      Rates& r = SimTK::Value<Rates>::updDowncast(matter.updCacheEntry(s, rateCache_)).upd();
      r.qd = nodes(rateReader(s));
      if (station_) {
        const StationDofs rd = stationDofs(rateReader(s));
        r.V_AC = stationVelocity(positionFromState(s).pin, rd);
        r.pinRates = rd;
      } else {
        r.V_AC = getBodyVelocityFromState(s, pin_);
      }
      matter.markCacheValueRealized(s, rateCache_);
    }
    return SimTK::Value<Rates>::downcast(matter.getCacheEntry(s, rateCache_)).get();
  }
  // Velocity of the pin point P in A, from C's spatial velocity.
  SimTK::Vec3 pinPointVelocity(const Pos& P, const SimTK::SpatialVec& V_AC) const {
    return V_AC[1] + V_AC[0] % (P.X_AC.R() * p_);
  }
  const Pos& positionFromState(const SimTK::State& s) const {
    const SimTK::SimbodyMatterSubsystem& matter = getMatterSubsystem();
    if (!matter.isCacheValueRealized(s, positionCache_)) {
      Pos& P = SimTK::Value<Pos>::updDowncast(matter.updCacheEntry(s, positionCache_)).upd();
      if (station_) {
        const StationDofs d = stationDofs(positionReader(s));
        P = position(getBodyTransformFromState(s, root_), stationTransform(d), nodes(positionReader(s)));
        P.pin = d;
      } else {
        P = position(getBodyTransformFromState(s, root_), getBodyTransformFromState(s, pin_), nodes(positionReader(s)));
      }
      matter.markCacheValueRealized(s, positionCache_);
    }
    return SimTK::Value<Pos>::downcast(matter.getCacheEntry(s, positionCache_)).get();
  }
  // Set once by realizeTopology: indices into every State's cache, not State data.
  mutable SimTK::CacheEntryIndex positionCache_, rateCache_;
  mutable detail::ConstrainedQLayout layout_;

  // ---- errors ------------------------------------------------------------
  void calcPositionErrors(const SimTK::State& s, const SimTK::Array_<SimTK::Transform, SimTK::ConstrainedBodyIndex>& X_AB,
                          const SimTK::Array_<SimTK::Real, SimTK::ConstrainedQIndex>& cq,
                          SimTK::Array_<SimTK::Real>& perr) const override {
    const auto read = reader(s, X_AB, cq);
    const Pos P = position(X_AB[root_], station_ ? stationTransform(stationDofs(read)) : X_AB[pin_], nodes(read));
    perr[0] = f(P.smp, F::V, P.q, 0) - P.X[1];
    perr[1] = f(P.smp, F::W, P.q, 0) - P.X[2];
    if (rotational_) perr[2] = f(P.smp, F::Beta, P.q, 0) - (~P.R * P.z)[0];
  }

  void calcPositionDotErrors(const SimTK::State& s, const SimTK::Array_<SimTK::SpatialVec, SimTK::ConstrainedBodyIndex>& V_AB,
                             const SimTK::Array_<SimTK::Real, SimTK::ConstrainedQIndex>& cqd,
                             SimTK::Array_<SimTK::Real>& pverr) const override {
    const Pos& P = positionFromState(s);
    const SimTK::Vec3& wF = V_AB[root_][0];
    const auto read = reader(s, V_AB, cqd);
    const SimTK::SpatialVec V_AC = station_ ? stationVelocity(P.pin, stationDofs(read)) : V_AB[pin_];
    const SimTK::Vec3 dd = pinPointVelocity(P, V_AC) - V_AB[root_][1];
    const SimTK::Vec3 Xd = ~P.R * (dd - wF % P.d);
    const Eigen::MatrixXd qd = nodes(read);
    const double sd = (Xd[0] - f(P.smp, F::U, qd, 0)) / (1 + f(P.smp, F::U, P.q, 1));
    pverr[0] = f(P.smp, F::V, P.q, 1) * sd + f(P.smp, F::V, qd, 0) - Xd[1];
    pverr[1] = f(P.smp, F::W, P.q, 1) * sd + f(P.smp, F::W, qd, 0) - Xd[2];
    if (rotational_) {
      const SimTK::Vec3 nd = ~P.R * ((V_AC[0] - wF) % P.z);
      pverr[2] = f(P.smp, F::Beta, P.q, 1) * sd + f(P.smp, F::Beta, qd, 0) - nd[0];
    }
  }

  void calcPositionDotDotErrors(const SimTK::State& s, const SimTK::Array_<SimTK::SpatialVec, SimTK::ConstrainedBodyIndex>& A_AB,
                                const SimTK::Array_<SimTK::Real, SimTK::ConstrainedQIndex>& cqdd,
                                SimTK::Array_<SimTK::Real>& paerr) const override {
    const Pos& P = positionFromState(s);
    const SimTK::SpatialVec& VF = getBodyVelocityFromState(s, root_);
    const Rates& rates = ratesFromCache(s);
    const SimTK::SpatialVec& VC = rates.V_AC;
    const auto read = reader(s, A_AB, cqdd);
    const SimTK::SpatialVec A_AC = station_ ? stationAcceleration(P.pin, rates.pinRates, stationDofs(read)) : A_AB[pin_];
    const SimTK::Vec3& wF = VF[0];
    const SimTK::Vec3& alF = A_AB[root_][0];
    const SimTK::Vec3 r = P.X_AC.R() * p_;
    const SimTK::Vec3 dd = pinPointVelocity(P, VC) - VF[1];
    const SimTK::Vec3 ddd = A_AC[1] + A_AC[0] % r + VC[0] % (VC[0] % r) - A_AB[root_][1];
    const SimTK::Vec3 Xd = ~P.R * (dd - wF % P.d);
    const SimTK::Vec3 Xdd = ~P.R * (ddd - alF % P.d - 2 * (wF % dd) + wF % (wF % P.d));
    const Eigen::MatrixXd& qd = rates.qd;
    const Eigen::MatrixXd qdd = nodes(read);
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
      const SimTK::Vec3& alC = A_AC[0];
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
    const std::vector<int>& offset = layout_.getOffsets(getMatterSubsystem(), s);
    addInStationForce(s, root_, P.X, -fA, bodyForcesInA);
    const SimTK::Vec3 t = rotational_ ? SimTK::Vec3(P.z % P.R.x()) : SimTK::Vec3(0);
    if (rotational_) addInBodyTorque(s, root_, lambda[2] * t, bodyForcesInA);
    if (station_) {
      const SimTK::Vec3 T = (P.X_AC.R() * p_) % fA - (rotational_ ? lambda[2] : 0.0) * t;
      addInStationGeneralizedForces(P.pin, T, fA, offset, bodyForcesInA, qForces);
    } else {
      addInStationForce(s, pin_, p_, fA, bodyForcesInA);
      if (rotational_) addInBodyTorque(s, pin_, -lambda[2] * t, bodyForcesInA);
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
          for (const Term& t : terms_[i][dof]) addInForce(coordinates_[t.coordinate], t.c * coef(i, dof), offset, bodyForcesInA, qForces);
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
      const Rates& rates = ratesFromCache(s);
      const SimTK::Vec3 dd = pinPointVelocity(P, rates.V_AC) - VF[1];
      const SimTK::Vec3 Xd = ~P.R * (dd - VF[0] % P.d);
      const Eigen::MatrixXd& qd = rates.qd;
      out.stationRate = (Xd[0] - f(P.smp, F::U, qd, 0)) / (1 + f(P.smp, F::U, P.q, 1));
    }
    return out;
  }

  RodCenterline centerline_;
  SimTK::Vec3 p_, axis_;
  bool rotational_;
  int n_;
  SimTK::ConstrainedBodyIndex root_, pin_;  // pin_ is Ground for a pin on a modal station
  bool station_ = false;
  SimTK::Transform X_GS_;
  double x_ = 0;
  SimTK::Rotation R_BC_;
  std::array<std::vector<Term>, 6> stationTerms_;
  std::vector<Coordinate> coordinates_;
  std::vector<std::array<std::vector<Term>, 6>> terms_;  // per node and dof
};

SlidingJoint::SlidingJoint(SimTK::SimbodyMatterSubsystem& matter, const FlexibleRod& rod,
                           const SimTK::MobilizedBody& pinBody, const SimTK::Vec3& pinStation,
                           const SimTK::Vec3& pinAxis, bool rotationalCondition, double smoothing)
    : SimTK::Constraint::Custom(new Impl(matter, rod, &pinBody, nullptr, 0, SimTK::Rotation(), pinStation, pinAxis,
                                         rotationalCondition, smoothing)) {}

SlidingJoint::SlidingJoint(SimTK::SimbodyMatterSubsystem& matter, const FlexibleRod& rod, const FlexibleShaft& shaft,
                           int node, const SimTK::Rotation& R_BC, const SimTK::Vec3& pinStation,
                           const SimTK::Vec3& pinAxis, bool rotationalCondition, double smoothing)
    : SimTK::Constraint::Custom(new Impl(matter, rod, nullptr, &shaft, node, R_BC, pinStation, pinAxis,
                                         rotationalCondition, smoothing)) {}

SimTK::Transform SlidingJoint::calcPinFrame(const SimTK::State& s) const { return getImpl().positionFromState(s).X_AC; }
SimTK::Vec3 SlidingJoint::calcPinVelocity(const SimTK::State& s) const {
  const Impl& impl = getImpl();
  return impl.pinPointVelocity(impl.positionFromState(s), impl.ratesFromCache(s).V_AC);
}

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
  return getImpl().station_ ? SimTK::Vec3(-F[getImpl().root_][1]) : F[getImpl().pin_][1];
}

}  // namespace flexmech
