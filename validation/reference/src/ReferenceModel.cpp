// The paper's formulation (see README.md beside this directory for the derivation).
#include "flexmech_reference/ReferenceModel.h"

#include <Eigen/Cholesky>
#include <Eigen/LU>
#include <cmath>
#include <stdexcept>

#include "flexmech/element/CrossSection.h"
#include "flexmech/element/Material.h"
#include "flexmech/element/RigidDisk.h"
#include "flexmech/element/ShapeFunctions.h"
#include "flexmech/element/TimoshenkoElement.h"
#include "flexmech_reference/Dual.h"
#include "flexmech_reference/RodTerms.h"

namespace flexmech_reference {

namespace {

// 4-point Gauss-Legendre on [0, 1] (the element layer's rule).
constexpr double kGp[4] = {0.0694318442029737, 0.3300094782075719, 0.6699905217924281, 0.9305681557970263};
constexpr double kGw[4] = {0.1739274225687269, 0.3260725774312731, 0.3260725774312731, 0.1739274225687269};

// Lagrange terms of a part whose kinetic energy is T = 1/2 sum_c w_c vel_c(x, s)^2 with
// vel_c linear in the generalized velocities s, plus a potential U(x) (optional):
//   M   += sum_c w_c a_c a_c^T,                         a_c = d vel_c / ds
//   N   += sum_c w_c [ (D vel_c) a_c + vel_c (D a_c) - vel_c d vel_c/dx ] + dU/dx
// where D = s . d/dx is the derivative along the motion (xdot = s). Two forward-mode
// passes: A (duals over x) gives d vel_c/dx and dU/dx; B (duals over s nested with a
// scalar dual along D) gives a_c, D a_c, D vel_c.
template <int n, int nc, class Part>
void assemblePart(const Part& part, const std::array<int, n>& idx, const Vector& x, const Vector& s, Matrix& M,
                  Vector& N, double* T, double* U) {
  using DA = Dual<double, n>;
  std::array<DA, n> xa;
  std::array<double, n> sa;  // the rates are constants in this pass
  for (int k = 0; k < n; ++k) {
    xa[k] = DA::variable(x[idx[k]], k);
    sa[k] = s[idx[k]];
  }
  std::array<DA, nc> va;
  DA ua(0.0);
  part(xa.data(), sa.data(), va.data(), &ua);
  std::array<double, n> gx{};
  for (int c = 0; c < nc; ++c) {
    const double w = part.weight(c);
    for (int k = 0; k < n; ++k) gx[k] += w * va[c].v * va[c].d[k];
    if (T) *T += 0.5 * w * va[c].v * va[c].v;
  }
  for (int k = 0; k < n; ++k) N[idx[k]] += ua.d[k] - gx[k];
  if (U) *U += ua.v;

  using In = Dual<double, 1>;
  using DB = Dual<In, n>;
  std::array<DB, n> xb, sb;
  for (int k = 0; k < n; ++k) {
    xb[k] = DB::constant(In(x[idx[k]], {s[idx[k]]}));
    sb[k] = DB::constant(In(s[idx[k]], {0.0}));
    sb[k].d[k] = In(1.0);
  }
  std::array<DB, nc> vb;
  part.evalVelocityPass(xb.data(), sb.data(), vb.data());
  for (int c = 0; c < nc; ++c) {
    const double w = part.weight(c);
    const double vel = vb[c].v.v, dvel = vb[c].v.d[0];
    for (int i = 0; i < n; ++i) {
      const double ai = vb[c].d[i].v, dai = vb[c].d[i].d[0];
      N[idx[i]] += w * (dvel * ai + vel * dai);
      if (ai == 0.0) continue;
      for (int j = 0; j < n; ++j) M(idx[i], idx[j]) += w * ai * vb[c].d[j].v;
    }
  }
}

flexmech::BeamProperties shaftProperties(const ReferenceParameters& p) {
  auto section = flexmech::CrossSection::solidCircle(p.shaftRadius, 0.3, "reference shaft");
  section.setShearFactor(p.shaftShearFactor);
  const auto material = flexmech::Material::fromModuli(p.shaftE, p.shaftG, p.shaftDensity, "reference shaft");
  return flexmech::BeamProperties::from(material, section);
}

}  // namespace

flexmech::BeamProperties rodProperties(const ReferenceParameters& p) {
  const double A = p.rodSide * p.rodSide;
  auto section = flexmech::CrossSection::general(A, p.rodI, p.rodI, 2 * p.rodI, p.rodShearFactor, "reference rod");
  const auto material = flexmech::Material::fromModuli(p.rodE, p.rodG, p.rodRhoA / A, "reference rod");
  return flexmech::BeamProperties::from(material, section);
}

RodGeometry rodGeometry(const ReferenceParameters& p) {
  const auto bp = rodProperties(p);
  RodGeometry g;
  g.L = p.rodLength;
  g.lg = p.lg;
  g.lc = p.lc;
  g.n = p.regionA;
  g.m = p.regionB;
  g.EA = bp.EA;
  g.EI = bp.EIz;
  g.kGA = bp.kGAy;
  g.rhoA = bp.rhoA;
  g.rhoI = bp.rhoIz;
  g.exact = p.angleLaw == RodAngleLaw::ExactLawOfSines;
  g.keepRdot = p.keepRdot;
  g.rigidHalfMass = p.rodMass == RodMass::RigidHalfElements;
  return g;
}

struct ReferenceModel::RodGeometryCache {
  RodGeometry geo;
};

ReferenceModel::ReferenceModel(const ReferenceParameters& par) : par_(par) {
  geo_ = std::make_shared<RodGeometryCache>(RodGeometryCache{rodGeometry(par_)});
  if (par_.drivingStations.size() != 5 || par_.drivenStations.size() != 6)
    throw std::invalid_argument("reference: the paper's layout has 5 driving and 6 driven stations");
  if (par_.regionA < 1 || par_.regionB < 1)
    throw std::invalid_argument("reference: both rod regions need at least one element");
  if (!(par_.lc < par_.lg && par_.lg + par_.lc < par_.rodLength))
    throw std::invalid_argument("reference: need lc < lg and lg + lc < L");
  nQ_ = 55 + 5 * (par_.rodElements() + 1);

  // Coordinate sets.
  isPresc_.assign(nQ_, 0);
  for (int d = 0; d < 4; ++d) isPresc_[rodIndex(0, d)] = 1;  // hinge at A: u v w beta
  if (!par_.coupled)
    for (int k = 0; k < 55; ++k) isPresc_[k] = 1;  // rigid rotor, crank at constant speed
  else if (par_.drive == DriveModel::PrescribedSpeed)
    isPresc_[shaftIndex(0, 4)] = 1;  // alpha_1 = 0
  dep_ = {rodIndex(jointNode(), 1), rodIndex(jointNode(), 2), rodIndex(jointNode(), 3)};
  for (int k = 0; k < nQ_; ++k) {
    if (isPresc_[k])
      presc_.push_back(k);
    else if (k != dep_[0] && k != dep_[1] && k != dep_[2])
      indep_.push_back(k);
  }
  rotorActive_ = par_.coupled;

  omegaNominal_ = Vector::Zero(nQ_);
  for (int node = 0; node < 11; ++node) omegaNominal_[shaftIndex(node, 4)] = node < 5 ? par_.speed : getCrankSpeed();

  // Constant rotor matrices: shaft elements (element layer), disks, bearings, mesh.
  constM_ = Matrix::Zero(nQ_, nQ_);
  constK_ = Matrix::Zero(nQ_, nQ_);
  constC_ = Matrix::Zero(nQ_, nQ_);
  const auto sp = shaftProperties(par_);
  auto addElement = [&](int node1, double length) {
    const flexmech::TimoshenkoElement el(length, sp);
    const Matrix Me = flexmech::selectElementDofs(el.calcConsistentMass(), flexmech::kPaperShaftOrder);
    const Matrix Ke = flexmech::selectElementDofs(el.calcStiffness(), flexmech::kPaperShaftOrder);
    constM_.block(5 * node1, 5 * node1, 10, 10) += Me;
    constK_.block(5 * node1, 5 * node1, 10, 10) += Ke;
    // Gauss points of the cubic spin term 1/2 rho Ip (Omega + alpha.)(Gamma B. - B Gamma.) of Eq. (4),
    // rows from the element layer's shape functions (paper order V W B Gamma alpha per node).
    const double phiXY = sp.calcPhiXY(length), phiXZ = sp.calcPhiXZ(length);
    for (int g = 0; g < 4; ++g) {
      const auto xy = flexmech::calcBendingShape(kGp[g], length, phiXY);
      const auto xz = flexmech::calcBendingShape(kGp[g], length, phiXZ);
      const auto lin = flexmech::calcLinearShape(kGp[g], length);
      GyroPoint gp;
      gp.c = kGw[g] * length * sp.rhoIp;
      for (int k = 0; k < 2; ++k) {
        const int o = 5 * (node1 + k);
        gp.rt.push_back({o + 4, lin.N[k]});
        gp.rb.push_back({o + 1, -xz.NG[2 * k]});
        gp.rb.push_back({o + 2, xz.NG[2 * k + 1]});
        gp.rg.push_back({o + 0, xy.NG[2 * k]});
        gp.rg.push_back({o + 3, xy.NG[2 * k + 1]});
      }
      gyro_.push_back(gp);
    }
  };
  for (int e = 0; e < 4; ++e) addElement(e, par_.drivingStations[e + 1] - par_.drivingStations[e]);
  for (int e = 0; e < 5; ++e) addElement(5 + e, par_.drivenStations[e + 1] - par_.drivenStations[e]);
  const flexmech::RigidDisk gear{par_.gearMass, par_.gearIp, par_.gearId};
  const Matrix Md = flexmech::selectElementDofs(
                        [&] {
                          flexmech::Matrix12 m = flexmech::Matrix12::Zero();
                          m.topLeftCorner<6, 6>() = gear.calcMass();
                          return m;
                        }(),
                        flexmech::kPaperShaftOrder)
                        .topLeftCorner(5, 5);
  for (int node : {2, 7}) {  // stations 3 and 8
    constM_.block(5 * node, 5 * node, 5, 5) += Md;
    gyro_.push_back({par_.gearIp, {{5 * node + 4, 1.0}}, {{5 * node + 2, 1.0}}, {{5 * node + 3, 1.0}}});
  }
  bearingNodes_ = {0, 4, 5, 9};  // stations 1, 5, 6, 10
  for (int node : bearingNodes_)
    for (int d = 0; d < 2; ++d) {
      constK_(5 * node + d, 5 * node + d) += par_.bearingK;
      constC_(5 * node + d, 5 * node + d) += par_.bearingC;
    }
  // Gear mesh, Eq. (10) with misprint 2 fixed: S_h = h h^T, h = [s, c, r1, -s, -c, r2].
  const double sn = std::sin(par_.pressureAngle), cs = std::cos(par_.pressureAngle);
  meshH_ << sn, cs, par_.baseRadius1, -sn, -cs, par_.baseRadius2;
  meshIdx_ = {shaftIndex(2, 0), shaftIndex(2, 1), shaftIndex(2, 4),
              shaftIndex(7, 0), shaftIndex(7, 1), shaftIndex(7, 4)};
  for (int i = 0; i < 6; ++i)
    for (int j = 0; j < 6; ++j) {
      constK_(meshIdx_[i], meshIdx_[j]) += par_.meshK * meshH_[i] * meshH_[j];
      constC_(meshIdx_[i], meshIdx_[j]) += par_.meshC * meshH_[i] * meshH_[j];
    }
}

double ReferenceModel::getDrivenSpeed() const { return -static_cast<double>(par_.teeth1) / par_.teeth2 * par_.speed; }
double ReferenceModel::getCrankSpeed() const {
  if (!par_.coupled && std::isfinite(par_.uncoupledCrankSpeed)) return par_.uncoupledCrankSpeed;
  return getDrivenSpeed();
}

Vector ReferenceModel::thetaState(double t, const Vector& Q) const {
  Vector x = Q + omegaNominal_ * t;
  x[shaftIndex(crankNode(), 4)] += par_.initialCrankAngle;
  return x;
}
Vector ReferenceModel::spinRates(const Vector& Qdot) const { return Qdot + omegaNominal_; }

double ReferenceModel::calcCrankAngle(double t, const Vector& Q) const {
  return thetaState(t, Q)[shaftIndex(crankNode(), 4)];
}

void ReferenceModel::calcRigidKinematics(double phi0, double& xr1, double& phi, double* dxr1, double* dphi) const {
  const RodKinematics<double> k = calcRodKinematics(geo_->geo, phi0);
  xr1 = k.xr1;
  phi = k.phi;
  if (dxr1) *dxr1 = k.dxr1;
  if (dphi) *dphi = k.dphi;
}

void ReferenceModel::calcElementLengths(double phi0, double& l2, double& l1) const {
  double xr1, phi;
  calcRigidKinematics(phi0, xr1, phi);
  l2 = xr1 / par_.regionA;
  l1 = (par_.rodLength - xr1) / par_.regionB;
}

void ReferenceModel::addRodAndCrank(const Vector& x, const Vector& s, Matrix& M, Vector& N, double* T,
                                    double* U) const {
  const RodGeometry& geo = geo_->geo;
  const int th = shaftIndex(crankNode(), 4);
  for (int e = 0; e < par_.rodElements(); ++e) {
    std::array<int, 11> idx;
    for (int d = 0; d < 5; ++d) {
      idx[d] = rodIndex(e, d);
      idx[5 + d] = rodIndex(e + 1, d);
    }
    idx[10] = th;
    assemblePart<11, RodElementTerms::kTerms>(RodElementTerms{geo, e}, idx, x, s, M, N, T, U);
  }
  if (rotorActive_) {
    const std::array<int, 5> idx{shaftIndex(10, 0), shaftIndex(10, 1), shaftIndex(10, 2), shaftIndex(10, 3), th};
    assemblePart<5, CrankTerms::kTerms>(CrankTerms{par_.lc, par_.crankMass}, idx, x, s, M, N, T, U);
  }
}

void ReferenceModel::addRotor(double t, const Vector& Q, const Vector& Qdot, const Vector& s, Matrix& M, Vector& N,
                              double* T2, double* T3, double* U, double* Pnc) const {
  M += constM_;
  N += constK_ * Q + constC_ * Qdot;
  if (T2) *T2 += 0.5 * s.dot(constM_ * s);
  if (U) *U += 0.5 * Q.dot(constK_ * Q) - 0.0;
  if (Pnc) *Pnc -= s.dot(constC_ * Qdot);
  // Transmission error e_t = e sin(Omega_t t): F = -h (k_h e_t + c_h de_t/dt).
  if (par_.transmissionError != 0) {
    const double wt = par_.teeth1 * std::abs(par_.speed);
    const double et = par_.transmissionError * std::sin(wt * t);
    const double det = par_.transmissionError * wt * std::cos(wt * t);
    for (int i = 0; i < 6; ++i) {
      const double f = -meshH_[i] * (par_.meshK * et + par_.meshC * det);
      N[meshIdx_[i]] -= f;
      if (Pnc) *Pnc += s[meshIdx_[i]] * f;
    }
  }
  // Cubic spin terms (hand-derived, README.md section "Shaft and disk spin term").
  for (const GyroPoint& gp : gyro_) {
    double a = 0, G = 0, B = 0, Bd = 0, Gd = 0;
    for (auto [i, r] : gp.rt) a += r * s[i];
    for (auto [i, r] : gp.rb) {
      B += r * Q[i];
      Bd += r * s[i];
    }
    for (auto [i, r] : gp.rg) {
      G += r * Q[i];
      Gd += r * s[i];
    }
    // m = G rb - B rg;  M += c/2 (rt m^T + m rt^T);  N += c a (Gd rb - Bd rg)
    auto addM = [&](int i, int j, double v) {
      M(i, j) += v;
      M(j, i) += v;
    };
    for (auto [it, rt] : gp.rt) {
      for (auto [ib, rb] : gp.rb) addM(it, ib, 0.5 * gp.c * rt * G * rb);
      for (auto [ig, rg] : gp.rg) addM(it, ig, -0.5 * gp.c * rt * B * rg);
    }
    for (auto [ib, rb] : gp.rb) N[ib] += gp.c * a * Gd * rb;
    for (auto [ig, rg] : gp.rg) N[ig] -= gp.c * a * Bd * rg;
    if (T3) *T3 += 0.5 * gp.c * a * (G * Bd - B * Gd);
  }
}

void ReferenceModel::calcMN(double t, const Vector& Q, const Vector& Qdot, Matrix& M, Vector& N) const {
  calcMNE(t, Q, Qdot, M, N, nullptr, nullptr, nullptr, nullptr);
}

void ReferenceModel::calcMNE(double t, const Vector& Q, const Vector& Qdot, Matrix& M, Vector& N, double* T2,
                             double* T3, double* U, double* Pnc) const {
  M.setZero(nQ_, nQ_);
  N.setZero(nQ_);
  const Vector x = thetaState(t, Q), s = spinRates(Qdot);
  if (rotorActive_) addRotor(t, Q, Qdot, s, M, N, T2, T3, U, Pnc);
  addRodAndCrank(x, s, M, N, T2, U);
}

void ReferenceModel::calcConstraint(double t, const Vector& Q, const Vector& Qdot, Matrix& Phip, Matrix& Phiq,
                                    Vector& eta, Vector* gOut) const {
  const Vector x = thetaState(t, Q), s = spinRates(Qdot);
  const RodGeometry& geo = geo_->geo;
  const std::array<int, 5> idx{shaftIndex(10, 0), shaftIndex(10, 1), shaftIndex(10, 2), shaftIndex(10, 3),
                               shaftIndex(10, 4)};
  // g and dg/dx: duals over the five crank-node coordinates.
  using D5 = Dual<double, 5>;
  std::array<D5, 5> xd;
  for (int k = 0; k < 5; ++k) xd[k] = D5::variable(x[idx[k]], k);
  const std::array<D5, 3> g = calcJointConstraint(geo, xd.data());
  // eta = s^T g_xx s: nested scalar duals along s twice.
  using In = Dual<double, 1>;
  using DD = Dual<In, 1>;
  std::array<DD, 5> xs;
  for (int k = 0; k < 5; ++k) {
    xs[k] = DD::constant(In(x[idx[k]], {s[idx[k]]}));
    xs[k].d[0] = In(s[idx[k]]);
  }
  const std::array<DD, 3> gs = calcJointConstraint(geo, xs.data());
  Phip = Matrix::Identity(3, 3);
  Phiq = Matrix::Zero(3, indep_.size());
  eta.resize(3);
  for (int r = 0; r < 3; ++r) {
    eta[r] = gs[r].d[0].d[0];
    for (size_t j = 0; j < indep_.size(); ++j)
      for (int k = 0; k < 5; ++k)
        if (indep_[j] == idx[k]) Phiq(r, j) = -g[r].d[k];
  }
  if (gOut) {
    gOut->resize(3);
    for (int r = 0; r < 3; ++r) (*gOut)[r] = g[r].v;
  }
}

void ReferenceModel::calcReduced(double t, const Vector& Q, const Vector& Qdot, Matrix& Mhat, Vector& Nhat) const {
  Matrix M;
  Vector N;
  calcMN(t, Q, Qdot, M, N);
  Matrix Phip, Phiq;
  Vector eta;
  calcConstraint(t, Q, Qdot, Phip, Phiq, eta);
  reduce(M, N, Phip, Phiq, eta, Mhat, Nhat);
}

void ReferenceModel::reduce(const Matrix& M, const Vector& N, const Matrix& Phip, const Matrix& Phiq, const Vector& eta,
                            Matrix& Mhat, Vector& Nhat) const {
  const int nq = static_cast<int>(indep_.size());
  Matrix Mqq(nq, nq), Mqp(nq, 3), Mpq(3, nq), Mpp(3, 3);
  Vector Nq(nq), Np(3);
  for (int i = 0; i < nq; ++i) {
    Nq[i] = N[indep_[i]];
    for (int j = 0; j < nq; ++j) Mqq(i, j) = M(indep_[i], indep_[j]);
    for (int j = 0; j < 3; ++j) {
      Mqp(i, j) = M(indep_[i], dep_[j]);
      Mpq(j, i) = M(dep_[j], indep_[i]);
    }
  }
  for (int i = 0; i < 3; ++i) {
    Np[i] = N[dep_[i]];
    for (int j = 0; j < 3; ++j) Mpp(i, j) = M(dep_[i], dep_[j]);
  }
  // Eq. (48) (F is folded into N: N here stands for N - F).
  const Matrix PhipInv = Phip.inverse();
  const Matrix X = PhipInv * Phiq;                          // Phi_p^-1 Phi_q
  const Matrix Y = Phiq.transpose() * PhipInv.transpose();  // Phi_q^T Phi_p^-T
  Mhat = Mqq - Mqp * X - Y * (Mpq - Mpp * X);
  Nhat = (Nq - Y * Np) + (Mqp * PhipInv - Y * Mpp * PhipInv) * eta;
}

void ReferenceModel::expand(double t, const Vector& q, const Vector& qdot, Vector& Q, Vector& Qdot) const {
  Q = Vector::Zero(nQ_);
  Qdot = Vector::Zero(nQ_);
  for (size_t i = 0; i < indep_.size(); ++i) {
    Q[indep_[i]] = q[i];
    Qdot[indep_[i]] = qdot[i];
  }
  // p = g(q, t), pdot = g_x s (g depends on crank-node coordinates only).
  Matrix Phip, Phiq;
  Vector eta, g;
  calcConstraint(t, Q, Qdot, Phip, Phiq, eta, &g);
  const RodGeometry& geo = geo_->geo;
  const Vector x = thetaState(t, Q), s = spinRates(Qdot);
  using In = Dual<double, 1>;
  std::array<In, 5> xs;
  for (int k = 0; k < 5; ++k) xs[k] = In(x[shaftIndex(10, k)], {s[shaftIndex(10, k)]});
  const std::array<In, 3> gd = calcJointConstraint(geo, xs.data());
  for (int r = 0; r < 3; ++r) {
    Q[dep_[r]] = g[r];
    Qdot[dep_[r]] = gd[r].d[0];
  }
}

Vector ReferenceModel::calcAccelerations(double t, const Vector& q, const Vector& qdot, Vector* Qddot) const {
  if (!Qddot) return evaluate(t, q, qdot, nullptr);
  Vector Q, Qdot;
  expand(t, q, qdot, Q, Qdot);
  Matrix Phip, Phiq;
  Vector eta;
  calcConstraint(t, Q, Qdot, Phip, Phiq, eta);
  const Vector qdd = evaluate(t, q, qdot, nullptr);
  Qddot->setZero(nQ_);
  for (size_t i = 0; i < indep_.size(); ++i) (*Qddot)[indep_[i]] = qdd[i];
  const Vector pdd = Phip.lu().solve(eta - Phiq * qdd);
  for (int r = 0; r < 3; ++r) (*Qddot)[dep_[r]] = pdd[r];
  return qdd;
}

Vector ReferenceModel::evaluate(double t, const Vector& q, const Vector& qdot, EnergyReport* energy) const {
  Vector Q, Qdot;
  expand(t, q, qdot, Q, Qdot);
  Matrix M;
  Vector N;
  double T2 = 0, T3 = 0, U = 0, Pnc = 0;
  if (energy)
    calcMNE(t, Q, Qdot, M, N, &T2, &T3, &U, &Pnc);
  else
    calcMNE(t, Q, Qdot, M, N, nullptr, nullptr, nullptr, nullptr);
  Matrix Phip, Phiq, Mhat;
  Vector eta, Nhat;
  calcConstraint(t, Q, Qdot, Phip, Phiq, eta);
  reduce(M, N, Phip, Phiq, eta, Mhat, Nhat);
  const Eigen::LLT<Matrix> llt(Mhat);
  if (llt.info() != Eigen::Success) throw std::runtime_error("reference: Mhat is not positive definite");
  const Vector qdd = -llt.solve(Nhat);
  if (energy) {
    // Full accelerations: p.. = Phi_p^-1 (eta - Phi_q q..), prescribed zero.
    Vector Qdd = Vector::Zero(nQ_);
    for (size_t i = 0; i < indep_.size(); ++i) Qdd[indep_[i]] = qdd[i];
    const Vector pdd = Phip.lu().solve(eta - Phiq * qdd);
    for (int r = 0; r < 3; ++r) Qdd[dep_[r]] = pdd[r];
    const Vector s = spinRates(Qdot);
    *energy = EnergyReport();
    energy->kinetic = T2 + T3;
    energy->potential = U;
    energy->jacobi = T2 + T3 + U;  // T is homogeneous quadratic in s: s . dT/ds - T = T
    energy->ncPower = Pnc;
    // Reaction of each prescribed coordinate = its row of M Q.. + N (- F); power = reaction * rate.
    for (int k : presc_) energy->drivePower += s[k] * (M.row(k).dot(Qdd) + N[k]);
  }
  return qdd;
}

Vector ReferenceModel::calcAccelerationsAugmented(double t, const Vector& Q, const Vector& Qdot) const {
  // Eq. (42) on the free coordinates (prescribed removed), multipliers for Eq. (34).
  Matrix M;
  Vector N;
  calcMN(t, Q, Qdot, M, N);
  Matrix Phip, Phiq;
  Vector eta;
  calcConstraint(t, Q, Qdot, Phip, Phiq, eta);
  std::vector<int> freeIdx = indep_;
  freeIdx.insert(freeIdx.end(), dep_.begin(), dep_.end());
  const int nf = static_cast<int>(freeIdx.size()), nq = static_cast<int>(indep_.size());
  Matrix A = Matrix::Zero(nf + 3, nf + 3);
  Vector b = Vector::Zero(nf + 3);
  for (int i = 0; i < nf; ++i) {
    b[i] = -N[freeIdx[i]];
    for (int j = 0; j < nf; ++j) A(i, j) = M(freeIdx[i], freeIdx[j]);
  }
  Matrix PhiF(3, nf);
  PhiF << Phiq, Phip;
  A.block(0, nf, nf, 3) = PhiF.transpose();
  A.block(nf, 0, 3, nf) = PhiF;
  b.tail(3) = eta;
  const Vector sol = A.partialPivLu().solve(b);
  Vector Qdd = Vector::Zero(nQ_);
  for (int i = 0; i < nf; ++i) Qdd[freeIdx[i]] = sol[i];
  (void)nq;
  return Qdd;
}

void ReferenceModel::calcEnergies(double t, const Vector& Q, const Vector& Qdot, double& T, double& U) const {
  Matrix M;
  Vector N;
  double T2 = 0, T3 = 0, Pnc = 0;
  U = 0;
  calcMNE(t, Q, Qdot, M, N, &T2, &T3, &U, &Pnc);
  T = T2 + T3;
}

EnergyReport ReferenceModel::calcEnergy(double t, const Vector& q, const Vector& qdot) const {
  EnergyReport e;
  evaluate(t, q, qdot, &e);
  return e;
}

// ---------------------------------------------------------------------------------------
namespace {
struct Rhs {
  Vector qd, qdd;
  double pDrive = 0, pNc = 0;
};
Rhs evalRhs(const ReferenceModel& model, double t, const Vector& q, const Vector& qd, bool energy) {
  Rhs r;
  r.qd = qd;
  if (energy) {
    EnergyReport e;
    r.qdd = model.evaluate(t, q, qd, &e);
    r.pDrive = e.drivePower;
    r.pNc = e.ncPower;
  } else {
    r.qdd = model.evaluate(t, q, qd, nullptr);
  }
  return r;
}

Sample makeSample(const ReferenceModel& model, double t, const Vector& q, const Vector& qd, double wd, double wnc) {
  Sample smp;
  smp.t = t;
  model.expand(t, q, qd, smp.Q, smp.Qdot);
  smp.energy = model.calcEnergy(t, q, qd);
  smp.driveWork = wd;
  smp.ncWork = wnc;
  smp.crankAngle = model.calcCrankAngle(t, smp.Q);
  model.calcRigidKinematics(smp.crankAngle, smp.jointPosition, smp.rodAngle);
  return smp;
}

// One classical RK4 step of Eq. (49) from t; with `energy`, also the drive's and the
// non-conservative forces' work (wd, wnc) by the same quadrature.
void stepRk4(const ReferenceModel& model, double t, double h, bool energy, Vector& q, Vector& qd, double& wd,
             double& wnc) {
  const Rhs k1 = evalRhs(model, t, q, qd, energy);
  const Rhs k2 = evalRhs(model, t + h / 2, q + h / 2 * k1.qd, qd + h / 2 * k1.qdd, energy);
  const Rhs k3 = evalRhs(model, t + h / 2, q + h / 2 * k2.qd, qd + h / 2 * k2.qdd, energy);
  const Rhs k4 = evalRhs(model, t + h, q + h * k3.qd, qd + h * k3.qdd, energy);
  q += h / 6 * (k1.qd + 2 * k2.qd + 2 * k3.qd + k4.qd);
  qd += h / 6 * (k1.qdd + 2 * k2.qdd + 2 * k3.qdd + k4.qdd);
  wd += h / 6 * (k1.pDrive + 2 * k2.pDrive + 2 * k3.pDrive + k4.pDrive);
  wnc += h / 6 * (k1.pNc + 2 * k2.pNc + 2 * k3.pNc + k4.pNc);
}
}  // namespace

void simulate(const ReferenceModel& model, double duration, double h, int every,
              const std::function<void(const Sample&)>& observer) {
  const int n = model.getNumIndependent();
  Vector q = Vector::Zero(n), qd = Vector::Zero(n);
  double wd = 0, wnc = 0, t = 0;
  const long steps = std::lround(duration / h);
  const bool energy = static_cast<bool>(observer);
  if (observer) observer(makeSample(model, t, q, qd, wd, wnc));
  for (long k = 1; k <= steps; ++k) {
    stepRk4(model, t, h, energy, q, qd, wd, wnc);
    t = k * h;
    if (observer && (k % every == 0 || k == steps)) observer(makeSample(model, t, q, qd, wd, wnc));
  }
}

Vector simulateFinalState(const ReferenceModel& model, double duration, double h) {
  const int n = model.getNumIndependent();
  Vector q = Vector::Zero(n), qd = Vector::Zero(n);
  double wd = 0, wnc = 0, t = 0;
  const long steps = std::lround(duration / h);
  for (long k = 1; k <= steps; ++k) {
    stepRk4(model, t, h, false, q, qd, wd, wnc);
    t = k * h;
  }
  Vector X(2 * n);
  X << q, qd;
  return X;
}

}  // namespace flexmech_reference
