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
       const FlexibleShaft* shaft, int node, const SimTK::Rotation& R_BC, const SimTK::Vec3& p, const SimTK::Vec3& axis,
       bool rotational, double smoothing)
      : Implementation(matter, rotational ? 3 : 2, 0, 0),
        centerline_(rod.getNodeStations(), rod.getNodeElements(), smoothing),
        p_(p),
        axis_(axis.normalize()),
        rotational_(rotational),
        n_(rod.getNumNodes()) {
    root_ = addCountedBody(rod.getRootBody());
    if (pin) {
      pin_ = addCountedBody(*pin);
    } else {
      // Ground joins so that the ancestor frame A is Ground, where the station's
      // motion is computed.
      pin_ = addCountedBody(matter.Ground());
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
    auto body = [&](const SimTK::MobilizedBody& b) {
      auto it = bodies.find(b.getMobilizedBodyIndex());
      if (it == bodies.end()) it = bodies.emplace(b.getMobilizedBodyIndex(), addCountedBody(b)).first;
      return it->second;
    };
    auto coordinate = [&](const SimTK::MobilizedBody& b, int q, bool alongGroundAxis) {
      const int index = b.getMobilizedBodyIndex();
      auto c = coordinateOf.find({index, q, alongGroundAxis});
      if (c != coordinateOf.end()) return c->second;
      Coordinate added;
      if (alongGroundAxis) {
        added.kind = Coordinate::GroundAxis;
        added.body = body(b);
        added.axis = q;
      } else if (isSliderCarrier(b)) {
        // A modal carrier on a moving parent (the rod's rocker): its q from the
        // two bodies' kinematics, so that no constrained mobilizer is needed.
        added.kind = Coordinate::SliderOnParent;
        added.body = body(b);
        added.parent = body(b.getParentMobilizedBody());
        const SimTK::Transform& X_PF = b.getDefaultInboardFrame();
        added.x_P = SimTK::Vec3(X_PF.R().x());
        added.offset = ~X_PF.p() * added.x_P;
      } else {
        added.kind = Coordinate::Mobilizer;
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

  // ---- coordinates --------------------------------------------------------
  // A node dof is a combination of the rod's coordinates (NodeLink.h): each
  // coordinate is read once, then combined. Three kinds of coordinate:
  //   GroundAxis      a carrier moving on Ground along Ground's axis `axis` from
  //                   Ground's origin (A is Ground whenever one exists): q is that
  //                   coordinate of the body's origin, its rates those of the
  //                   origin, and a force on it a body force along the axis;
  //   SliderOnParent  a Slider carrier (X_BM = identity) on a moving parent P,
  //                   axis a = R_AP x_P, d = p_B - p_P (origins, in A):
  //                     q     = a.d - offset                 (offset = p_PF . x_P)
  //                     qdot  = (w_P x a).d + a.(v_B - v_P)
  //                     qddot = (al_P x a + w_P x (w_P x a)).d + 2 (w_P x a).(v_B - v_P)
  //                             + a.(a_B - a_P)
  //                   and a force f on q is f a on B, -f a on P at B's origin
  //                   (torque f a x d on P about its origin): the same virtual work;
  //   Mobilizer       any other coordinate (node bodies): the q of a constrained
  //                   mobilizer.
  // Reading the carriers as bodies keeps Simbody's per-mobilizer conversions
  // out of every constraint-matrix column.
  struct Coordinate {
    enum Kind { GroundAxis, SliderOnParent, Mobilizer } kind = Mobilizer;
    SimTK::ConstrainedMobilizerIndex mobilizer;
    SimTK::MobilizerQIndex q;
    SimTK::ConstrainedBodyIndex body, parent;
    int axis = -1;
    SimTK::Vec3 x_P{1, 0, 0};  // the slider axis in P
    double offset = 0;
  };
  struct Term {
    int coordinate = 0;
    double c = 0;
  };
  static bool isSliderCarrier(const SimTK::MobilizedBody& b) {
    if (!SimTK::MobilizedBody::Slider::isInstanceOf(b)) return false;
    const SimTK::Transform& X_BM = b.getDefaultOutboardFrame();
    return X_BM.p().norm() == 0 && (X_BM.R().asMat33() - SimTK::Mat33(1)).norm() == 0;
  }
  struct StationDofs {
    double V = 0, W = 0, phi = 0, B = 0, Gamma = 0;
  };
  struct Pos {
    SimTK::Rotation R;  // R_AF
    SimTK::Vec3 d;      // P - A, in A
    SimTK::Vec3 X;      // R^T d
    SimTK::Vec3 z;      // pin axis in A
    Eigen::MatrixXd q;  // node dofs
    CenterlineSample smp;
    double s = 0;
    SimTK::Transform X_AC;                  // the pin's frame
    StationDofs pin;                        // its dofs, for a pin on a modal station
    Eigen::MatrixXd row[4];                 // [field] (coordinates x 3 orders)
    double value[4][3] = {};                // f(q) per field and order
    std::vector<SimTK::Vec3> axis, moment;  // per coordinate, sliders only: a and a x d in A
  };
  // Rates of the rod's fields (Velocity stage) and of the pin, and the pin's
  // frame velocity in A.
  struct Rates {
    double value[4][2] = {};  // f(xdot) per field, orders 0 and 1
    SimTK::SpatialVec V_AC;
    StationDofs pinRates;
    std::vector<double> sliderBias;  // per coordinate, sliders: (w x (w x a)).d + 2 (w x a).(v_B - v_P)
  };
  // Kinematics of the constrained bodies, each from the arrays Simbody passes
  // or from the State, at the level being read.
  using Transforms = SimTK::Array_<SimTK::Transform, SimTK::ConstrainedBodyIndex>;
  using Velocities = SimTK::Array_<SimTK::SpatialVec, SimTK::ConstrainedBodyIndex>;
  using Values = SimTK::Array_<SimTK::Real, SimTK::ConstrainedQIndex>;
  double readPosition(const SimTK::State& s, const Coordinate& c, const Transforms* X, const Values* x,
                      const std::vector<int>* offset) const {
    auto X_A = [&](SimTK::ConstrainedBodyIndex b) -> const SimTK::Transform& {
      return X ? (*X)[b] : getBodyTransformFromState(s, b);
    };
    switch (c.kind) {
      case Coordinate::GroundAxis: return X_A(c.body).p()[c.axis];
      case Coordinate::SliderOnParent: {
        const SimTK::Transform& P = X_A(c.parent);
        return ~(P.R() * c.x_P) * (X_A(c.body).p() - P.p()) - c.offset;
      }
      default:
        return x ? (*x)[SimTK::ConstrainedQIndex((*offset)[c.mobilizer] + c.q)] : getOneQFromState(s, c.mobilizer, c.q);
    }
  }
  // V: the velocities to read (Simbody's array or the State's); a slider's
  // axis a and moment arm a x d at this configuration from the Position cache.
  double readRate(const SimTK::State& s, const Pos& P, size_t j, const Velocities* V, const Values* x,
                  const std::vector<int>* offset) const {
    const Coordinate& c = coordinates_[j];
    auto V_A = [&](SimTK::ConstrainedBodyIndex b) -> const SimTK::SpatialVec& {
      return V ? (*V)[b] : getBodyVelocityFromState(s, b);
    };
    switch (c.kind) {
      case Coordinate::GroundAxis: return V_A(c.body)[1][c.axis];
      case Coordinate::SliderOnParent: {
        const SimTK::SpatialVec& VP = V_A(c.parent);
        return ~VP[0] * P.moment[j] + ~P.axis[j] * (V_A(c.body)[1] - VP[1]);
      }
      default:
        return x ? (*x)[SimTK::ConstrainedQIndex((*offset)[c.mobilizer] + c.q)]
                 : getOneQDotFromState(s, c.mobilizer, c.q);
    }
  }
  // A: Simbody's acceleration array; the velocity-dependent part of a slider's
  // qddot from the Velocity cache.
  double readAcceleration(const Pos& P, const Rates& r, size_t j, const Velocities& A, const Values& x,
                          const std::vector<int>& offset) const {
    const Coordinate& c = coordinates_[j];
    switch (c.kind) {
      case Coordinate::GroundAxis: return A[c.body][1][c.axis];
      case Coordinate::SliderOnParent:
        return ~A[c.parent][0] * P.moment[j] + ~P.axis[j] * (A[c.body][1] - A[c.parent][1]) + r.sliderBias[j];
      default: return x[SimTK::ConstrainedQIndex(offset[c.mobilizer] + c.q)];
    }
  }
  // The generalized force f conjugate to coordinate c.
  void addInForce(const Pos& P, size_t j, double f, const std::vector<int>& offset, Velocities& bodyForcesInA,
                  Values& qForces) const {
    const Coordinate& c = coordinates_[j];
    switch (c.kind) {
      case Coordinate::GroundAxis: bodyForcesInA[c.body][1][c.axis] += f; break;
      case Coordinate::SliderOnParent:
        bodyForcesInA[c.body][1] += f * P.axis[j];
        bodyForcesInA[c.parent][1] -= f * P.axis[j];
        bodyForcesInA[c.parent][0] += f * P.moment[j];
        break;
      default: qForces[SimTK::ConstrainedQIndex(offset[c.mobilizer] + c.q)] += f;
    }
  }
  template <class Read>
  Eigen::VectorXd readAll(Read read) const {
    Eigen::VectorXd x(coordinates_.size());
    for (size_t j = 0; j < coordinates_.size(); ++j) x(static_cast<Eigen::Index>(j)) = read(coordinates_[j]);
    return x;
  }
  // Simbody's arrays (X, x) or, without them, the State. The layout of the
  // constrained q's is looked up once per call.
  Eigen::VectorXd positions(const SimTK::State& s, const Transforms* X = nullptr, const Values* x = nullptr) const {
    const std::vector<int>* offset = x ? &layout_.getOffsets(getMatterSubsystem(), s) : nullptr;
    return readAll([&](const Coordinate& c) { return readPosition(s, c, X, x, offset); });
  }
  Eigen::VectorXd rates(const SimTK::State& s, const Pos& P, const Velocities* V = nullptr,
                        const Values* x = nullptr) const {
    const std::vector<int>* offset = x ? &layout_.getOffsets(getMatterSubsystem(), s) : nullptr;
    Eigen::VectorXd xd(coordinates_.size());
    for (size_t j = 0; j < coordinates_.size(); ++j) xd(static_cast<Eigen::Index>(j)) = readRate(s, P, j, V, x, offset);
    return xd;
  }
  // Node dofs (n x 6) from the coordinates.
  Eigen::MatrixXd nodes(const Eigen::VectorXd& x) const {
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
  StationDofs stationDofs(const Eigen::VectorXd& x) const {
    auto value = [&](int dof) {
      double v = 0;
      for (const Term& t : stationTerms_[dof]) v += t.c * x(t.coordinate);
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
    const SimTK::Vec3 al =
        ra.Gamma * a.z + ra.B * a.y1 + r.B * r.Gamma * (a.z % a.y1) + ra.phi * a.x2 + r.phi * (w12 % a.x2);
    return {X_GS_.R() * al, X_GS_.R() * SimTK::Vec3(0, ra.V, ra.W)};
  }
  // Adds the generalized forces of a spatial force at C to the per-coordinate forces fx.
  void addStationGeneralizedForces(const StationDofs& d, const SimTK::Vec3& T, const SimTK::Vec3& Fo,
                                   Eigen::VectorXd& fx) const {
    const StationAxes a = axes(d);
    const SimTK::Rotation& R = X_GS_.R();
    const double Q[6] = {
        0, ~Fo * (R * SimTK::Vec3(0, 1, 0)), ~Fo * (R * a.z), ~T * (R * a.x2), ~T * (R * a.y1), ~T * (R * a.z)};
    for (int dof : {Uy, Uz, Rx, Ry, Rz})
      for (const Term& t : stationTerms_[dof]) fx(t.coordinate) += t.c * Q[dof];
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
  // Everything the velocity, acceleration and force calls share at one
  // configuration, computed once per Position stage in a lazy cache entry.
  // Each field f of the centreline at the station s is linear in the
  // coordinates x: f(x) = row[f][order] . x (order 0, 1, 2: value, d/ds,
  // d2/ds2), so every velocity- and acceleration-level call (Simbody makes one
  // per constraint-matrix column) is a few dot products.
  void fillPosition(Pos& P, const SimTK::Transform& X_AF, const SimTK::Transform& X_AC,
                    const Eigen::VectorXd& x) const {
    P.R = X_AF.R();
    P.d = X_AC * p_ - X_AF.p();
    P.X = ~P.R * P.d;
    P.z = X_AC.R() * axis_;
    P.q = nodes(x);
    P.s = solve(P.X[0], P.q, P.smp);
    P.X_AC = X_AC;
    const Eigen::Index n = static_cast<Eigen::Index>(coordinates_.size());
    for (int field = 0; field < 4; ++field) {
      P.row[field].setZero(n, 3);
      for (const CenterlineTerm& t : P.smp.terms[field])
        for (const Term& c : terms_[t.node][t.dof]) {
          P.row[field](c.coordinate, 0) += c.c * t.n;
          P.row[field](c.coordinate, 1) += c.c * t.ds;
          P.row[field](c.coordinate, 2) += c.c * t.dss;
        }
      for (int order = 0; order < 3; ++order) P.value[field][order] = P.row[field].col(order).dot(x);
    }
  }
  void realizeTopology(SimTK::State& s) const override {
    positionCache_ = getMatterSubsystem().allocateLazyCacheEntry(s, SimTK::Stage::Position, new SimTK::Value<Pos>());
    rateCache_ = getMatterSubsystem().allocateLazyCacheEntry(s, SimTK::Stage::Velocity, new SimTK::Value<Rates>());
    layout_.allocate(getMatterSubsystem(), s);
  }
  const Rates& ratesFromCache(const SimTK::State& s) const {
    const SimTK::SimbodyMatterSubsystem& matter = getMatterSubsystem();
    if (!matter.isCacheValueRealized(s, rateCache_)) {
      Rates& r = SimTK::Value<Rates>::updDowncast(matter.updCacheEntry(s, rateCache_)).upd();
      const Pos& P = positionFromState(s);
      // Each constrained body's velocity read from the State once: several
      // coordinates share a carrier body.
      const Velocities V = bodyVelocitiesFromState(s);
      const Transforms X = bodyTransformsFromState(s);
      const Eigen::VectorXd xd = rates(s, P, &V);
      r.sliderBias.assign(coordinates_.size(), 0.0);
      for (size_t j = 0; j < coordinates_.size(); ++j) {
        const Coordinate& c = coordinates_[j];
        if (c.kind != Coordinate::SliderOnParent) continue;
        const SimTK::SpatialVec& VP = V[c.parent];
        const SimTK::Vec3 d = X[c.body].p() - X[c.parent].p();
        const SimTK::Vec3 wa = VP[0] % P.axis[j];
        r.sliderBias[j] = ~(VP[0] % wa) * d + 2 * (~wa * (V[c.body][1] - VP[1]));
      }
      for (int field = 0; field < 4; ++field)
        for (int order = 0; order < 2; ++order) r.value[field][order] = P.row[field].col(order).dot(xd);
      if (station_) {
        const StationDofs rd = stationDofs(xd);
        r.V_AC = stationVelocity(P.pin, rd);
        r.pinRates = rd;
      } else {
        r.V_AC = V[pin_];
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
      const Transforms X = bodyTransformsFromState(s);  // once per body, as the rates
      const Eigen::VectorXd x = positions(s, &X);
      if (station_) {
        const StationDofs d = stationDofs(x);
        fillPosition(P, X[root_], stationTransform(d), x);
        P.pin = d;
      } else {
        fillPosition(P, X[root_], X[pin_], x);
      }
      P.axis.resize(coordinates_.size());
      P.moment.resize(coordinates_.size());
      for (size_t j = 0; j < coordinates_.size(); ++j) {
        const Coordinate& c = coordinates_[j];
        if (c.kind != Coordinate::SliderOnParent) continue;
        const SimTK::Transform& X_AP = X[c.parent];
        P.axis[j] = X_AP.R() * c.x_P;
        P.moment[j] = P.axis[j] % (X[c.body].p() - X_AP.p());
      }
      matter.markCacheValueRealized(s, positionCache_);
    }
    return SimTK::Value<Pos>::downcast(matter.getCacheEntry(s, positionCache_)).get();
  }
  // Simbody's Implementation does not tell its number of constrained bodies (and
  // gives a body added twice its first index).
  SimTK::ConstrainedBodyIndex addCountedBody(const SimTK::MobilizedBody& b) {
    const SimTK::ConstrainedBodyIndex index = addConstrainedBody(b);
    numBodies_ = std::max(numBodies_, static_cast<int>(index) + 1);
    return index;
  }
  int numBodies_ = 0;
  Transforms bodyTransformsFromState(const SimTK::State& s) const {
    Transforms X(numBodies_);
    for (SimTK::ConstrainedBodyIndex b(0); b < numBodies_; ++b) X[b] = getBodyTransformFromState(s, b);
    return X;
  }
  Velocities bodyVelocitiesFromState(const SimTK::State& s) const {
    Velocities V(numBodies_);
    for (SimTK::ConstrainedBodyIndex b(0); b < numBodies_; ++b) V[b] = getBodyVelocityFromState(s, b);
    return V;
  }
  // Set once by realizeTopology: indices into every State's cache, not State data.
  mutable SimTK::CacheEntryIndex positionCache_, rateCache_;
  mutable detail::ConstrainedQLayout layout_;

  // ---- errors ------------------------------------------------------------
  // Position errors from Simbody's arrays (they may differ from the State's
  // during projection), so the configuration is solved afresh here.
  void calcPositionErrors(const SimTK::State& s, const Transforms& X_AB, const Values& cq,
                          SimTK::Array_<SimTK::Real>& perr) const override {
    const Eigen::VectorXd x = positions(s, &X_AB, &cq);
    Pos P;
    fillPosition(P, X_AB[root_], station_ ? stationTransform(stationDofs(x)) : X_AB[pin_], x);
    perr[0] = P.value[F::V][0] - P.X[1];
    perr[1] = P.value[F::W][0] - P.X[2];
    if (rotational_) perr[2] = P.value[F::Beta][0] - (~P.R * P.z)[0];
  }

  void calcPositionDotErrors(const SimTK::State& s, const Velocities& V_AB, const Values& cqd,
                             SimTK::Array_<SimTK::Real>& pverr) const override {
    const Pos& P = positionFromState(s);
    const SimTK::Vec3& wF = V_AB[root_][0];
    const Eigen::VectorXd xd = rates(s, P, &V_AB, &cqd);
    const SimTK::SpatialVec V_AC = station_ ? stationVelocity(P.pin, stationDofs(xd)) : V_AB[pin_];
    const SimTK::Vec3 dd = pinPointVelocity(P, V_AC) - V_AB[root_][1];
    const SimTK::Vec3 Xd = ~P.R * (dd - wF % P.d);
    auto rate = [&](int field) { return P.row[field].col(0).dot(xd); };
    const double sd = (Xd[0] - rate(F::U)) / (1 + P.value[F::U][1]);
    pverr[0] = P.value[F::V][1] * sd + rate(F::V) - Xd[1];
    pverr[1] = P.value[F::W][1] * sd + rate(F::W) - Xd[2];
    if (rotational_) {
      const SimTK::Vec3 nd = ~P.R * ((V_AC[0] - wF) % P.z);
      pverr[2] = P.value[F::Beta][1] * sd + rate(F::Beta) - nd[0];
    }
  }

  void calcPositionDotDotErrors(const SimTK::State& s, const Velocities& A_AB, const Values& cqdd,
                                SimTK::Array_<SimTK::Real>& paerr) const override {
    const Pos& P = positionFromState(s);
    const SimTK::SpatialVec& VF = getBodyVelocityFromState(s, root_);
    const Rates& r = ratesFromCache(s);
    const SimTK::SpatialVec& VC = r.V_AC;
    const std::vector<int>& offset = layout_.getOffsets(getMatterSubsystem(), s);
    Eigen::VectorXd xdd(coordinates_.size());
    for (size_t j = 0; j < coordinates_.size(); ++j)
      xdd(static_cast<Eigen::Index>(j)) = readAcceleration(P, r, j, A_AB, cqdd, offset);
    const SimTK::SpatialVec A_AC = station_ ? stationAcceleration(P.pin, r.pinRates, stationDofs(xdd)) : A_AB[pin_];
    const SimTK::Vec3& wF = VF[0];
    const SimTK::Vec3& alF = A_AB[root_][0];
    const SimTK::Vec3 rp = P.X_AC.R() * p_;
    const SimTK::Vec3 dd = pinPointVelocity(P, VC) - VF[1];
    const SimTK::Vec3 ddd = A_AC[1] + A_AC[0] % rp + VC[0] % (VC[0] % rp) - A_AB[root_][1];
    const SimTK::Vec3 Xd = ~P.R * (dd - wF % P.d);
    const SimTK::Vec3 Xdd = ~P.R * (ddd - alF % P.d - 2 * (wF % dd) + wF % (wF % P.d));
    auto accel = [&](int field) { return P.row[field].col(0).dot(xdd); };
    const double us = P.value[F::U][1];
    const double sd = (Xd[0] - r.value[F::U][0]) / (1 + us);
    const double sdd = (Xdd[0] - accel(F::U) - P.value[F::U][2] * sd * sd - 2 * r.value[F::U][1] * sd) / (1 + us);
    auto second = [&](int field) {
      return P.value[field][2] * sd * sd + 2 * r.value[field][1] * sd + P.value[field][1] * sdd + accel(field);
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
                                     Velocities& bodyForcesInA, Values& qForces) const override {
    const Pos& P = positionFromState(s);
    const double k = 1 / (1 + P.value[F::U][1]);
    const int fields[3] = {F::V, F::W, F::Beta};
    const int m = rotational_ ? 3 : 2;
    SimTK::Vec3 c(0);
    for (int i = 0; i < m; ++i) {
      c[0] += lambda[i] * P.value[fields[i]][1] * k;
      if (i < 2) c[i + 1] -= lambda[i];
    }
    const SimTK::Vec3 fA = P.R * c;
    addInStationForce(s, root_, P.X, -fA, bodyForcesInA);
    const SimTK::Vec3 t = rotational_ ? SimTK::Vec3(P.z % P.R.x()) : SimTK::Vec3(0);
    if (rotational_) addInBodyTorque(s, root_, lambda[2] * t, bodyForcesInA);
    // Generalized forces on the coordinates: lambda_i (N^f - f_s/(1+u_s) N^u) . (dof map).
    Eigen::VectorXd fx = Eigen::VectorXd::Zero(static_cast<Eigen::Index>(coordinates_.size()));
    for (int i = 0; i < m; ++i)
      fx += lambda[i] * (P.row[fields[i]].col(0) - (P.value[fields[i]][1] * k) * P.row[F::U].col(0));
    if (station_) {
      const SimTK::Vec3 T = (P.X_AC.R() * p_) % fA - (rotational_ ? lambda[2] : 0.0) * t;
      addStationGeneralizedForces(P.pin, T, fA, fx);
    } else {
      addInStationForce(s, pin_, p_, fA, bodyForcesInA);
      if (rotational_) addInBodyTorque(s, pin_, -lambda[2] * t, bodyForcesInA);
    }
    const std::vector<int>& offset = layout_.getOffsets(getMatterSubsystem(), s);
    for (size_t j = 0; j < coordinates_.size(); ++j)
      if (fx(static_cast<Eigen::Index>(j)) != 0)
        addInForce(P, j, fx(static_cast<Eigen::Index>(j)), offset, bodyForcesInA, qForces);
  }

  SlidingJointState calcState(const SimTK::State& s) const {
    const Pos& P = positionFromState(s);
    SlidingJointState out;
    out.station = P.s;
    out.pinInRod = P.X;
    out.errors[0] = P.value[F::V][0] - P.X[1];
    out.errors[1] = P.value[F::W][0] - P.X[2];
    out.errors[2] = rotational_ ? P.value[F::Beta][0] - (~P.R * P.z)[0] : 0.0;
    if (s.getSystemStage() >= SimTK::Stage::Velocity) {
      const SimTK::SpatialVec& VF = getBodyVelocityFromState(s, root_);
      const Rates& rates = ratesFromCache(s);
      const SimTK::Vec3 dd = pinPointVelocity(P, rates.V_AC) - VF[1];
      const SimTK::Vec3 Xd = ~P.R * (dd - VF[0] % P.d);
      out.stationRate = (Xd[0] - rates.value[F::U][0]) / (1 + P.value[F::U][1]);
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
    : SimTK::Constraint::Custom(
          new Impl(matter, rod, nullptr, &shaft, node, R_BC, pinStation, pinAxis, rotationalCondition, smoothing)) {}

SimTK::Transform SlidingJoint::calcPinFrame(const SimTK::State& s) const { return getImpl().positionFromState(s).X_AC; }
SimTK::Vec3 SlidingJoint::calcPinVelocity(const SimTK::State& s) const {
  const Impl& impl = getImpl();
  return impl.pinPointVelocity(impl.positionFromState(s), impl.ratesFromCache(s).V_AC);
}

const SlidingJoint::Impl& SlidingJoint::getImpl() const { return dynamic_cast<const Impl&>(getImplementation()); }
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
