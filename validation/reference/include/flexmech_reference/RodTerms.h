#pragma once
/** @file
The scalar-type-generic pieces of the reference Lagrangian (used with double and
with the dual numbers of Dual.h):

  - the rigid kinematics of the quick-return mechanism, Eqs. (27)-(28)
    (exact law of sines, NOTES.md item 6, or the printed Eq. (28));
  - the static-unit-displacement shape functions, Eqs. (8)-(9) and (26) (misprint 1
    fixed), as functions of a variable element length l(t) (the element layer's
    calcBendingShape takes a double length; tests assert the two agree);
  - the rod element's kinetic energy, Eqs. (19)-(22), written as a weighted sum of
    squares of velocity components, T_i = 1/2 sum_c w_c vel_c^2, and its strain
    energy, Eq. (23);
  - the crank's kinetic energy, Eqs. (14)-(15);
  - the joint constraints, Eqs. (31)-(33), as p = g(x).

Local coordinates of a rod element: x[0..9] = [u v w beta gamma] of its two nodes
(Eq. (25)), x[10] = theta_11 = phi0, the crank angle (absolute spin angle of the
driven shaft's station 11). s are the corresponding rates (s[10] = phi0dot).
*/
#include <array>
#include <type_traits>
#include <utility>

#include "flexmech/element/BeamProperties.h"
#include "flexmech_reference/Dual.h"
#include "flexmech_reference/ReferenceModel.h"

namespace flexmech_reference {

struct RodGeometry {
  double L = 1, lg = 0.6, lc = 0.006;
  int n = 4, m = 2;  ///< elements A..joint (region 2), joint..B (region 1)
  double EA = 0, EI = 0, kGA = 0, rhoA = 0, rhoI = 0;
  bool exact = true;     ///< law of sines (true) or printed Eq. (28)
  bool keepRdot = true;  ///< keep rdot_i of Eq. (21)
  /// Kinetic energy of the rod elements from the rigid halves of each element
  /// (RodMass::RigidHalfElements) instead of the consistent interpolation.
  bool rigidHalfMass = false;
};

flexmech::BeamProperties rodProperties(const ReferenceParameters& p);
RodGeometry rodGeometry(const ReferenceParameters& p);

constexpr double kRodGp[4] = {0.0694318442029737, 0.3300094782075719, 0.6699905217924281, 0.9305681557970263};
constexpr double kRodGw[4] = {0.1739274225687269, 0.3260725774312731, 0.3260725774312731, 0.1739274225687269};
/// Two-point Gauss-Legendre on each half [0, 1/2], [1/2, 1] of an element (points 0, 1 on
/// the half next to node 1, points 2, 3 next to node 2; weight 1/4 each): exact for the
/// rigid-half-element kinetic energy, whose integrand is quadratic on each half.
constexpr double kRodHalfGp[4] = {0.25 - 0.25 / 1.7320508075688772, 0.25 + 0.25 / 1.7320508075688772,
                                  0.75 - 0.25 / 1.7320508075688772, 0.75 + 0.25 / 1.7320508075688772};
constexpr double kRodHalfGw = 0.25;

template <class S>
struct RodKinematics {
  S xr1, dxr1, phi, dphi;  ///< joint position, rod angle and their phi0-derivatives
};

/// Eq. (27): x_r1 = sqrt(lg^2 + lc^2 - 2 lc lg sin phi0). Rod angle: exact,
/// sin(phi) = lc cos(phi0) / x_r1, cos(phi) = (lg - lc sin(phi0)) / x_r1 (the pin J
/// lies on the rod line), or printed Eq. (28), phi = asin(lc cos(phi0) / lg).
template <class S>
RodKinematics<S> calcRodKinematics(const RodGeometry& g, const S& phi0) {
  RodKinematics<S> k;
  const S sn = sin(phi0), cs = cos(phi0);
  k.xr1 = sqrt(g.lg * g.lg + g.lc * g.lc - 2 * g.lc * g.lg * sn);
  k.dxr1 = -g.lc * g.lg * cs / k.xr1;
  if (g.exact) {
    k.phi = atan2(g.lc * cs, g.lg - g.lc * sn);
    k.dphi = (g.lc * g.lc - g.lc * g.lg * sn) / (k.xr1 * k.xr1);
  } else {
    k.phi = asin(g.lc * cs / g.lg);
    k.dphi = -g.lc * sn / sqrt(g.lg * g.lg - g.lc * g.lc * cs * cs);
  }
  return k;
}

template <class S>
struct BendingShapeT {
  S Nv[4], dNv[4], NG[4], dNG[4];
};

/// Eq. (8) with misprint 1 fixed, d/ds derivatives, for a = s/l (double) and a
/// length and shear parameter of any scalar type (same formulas as the element layer).
template <class S>
BendingShapeT<S> calcBendingShapeT(double a, const S& l, const S& phi) {
  const S d = 1.0 / (1.0 + phi);
  const double a2 = a * a, a3 = a2 * a;
  BendingShapeT<S> s;
  s.Nv[0] = d * (2 * a3 - 3 * a2 + 1 + phi * (1 - a));
  s.Nv[1] = d * l * (a3 - 2 * a2 + a + 0.5 * phi * (a - a2));
  s.Nv[2] = d * (-2 * a3 + 3 * a2 + phi * a);
  s.Nv[3] = d * l * (a3 - a2 + 0.5 * phi * (a2 - a));
  s.dNv[0] = d * (6 * a2 - 6 * a - phi) / l;
  s.dNv[1] = d * (3 * a2 - 4 * a + 1 + 0.5 * phi * (1 - 2 * a));
  s.dNv[2] = d * (-6 * a2 + 6 * a + phi) / l;
  s.dNv[3] = d * (3 * a2 - 2 * a + 0.5 * phi * (2 * a - 1));
  s.NG[0] = d * 6 * (a2 - a) / l;
  s.NG[1] = d * (3 * a2 - 4 * a + 1 + phi * (1 - a));
  s.NG[2] = d * 6 * (a - a2) / l;
  s.NG[3] = d * (3 * a2 - 2 * a + phi * a);
  s.dNG[0] = d * 6 * (2 * a - 1) / (l * l);
  s.dNG[1] = d * (6 * a - 4 - phi) / l;
  s.dNG[2] = d * 6 * (1 - 2 * a) / (l * l);
  s.dNG[3] = d * (6 * a - 2 + phi) / l;
  return s;
}

/// Length l, origin r_i (Eq. (20)) and their phi0-derivatives of rod element e (0-based,
/// from A): elements 0..n-1 form region 2 (l2 = x_r1 / n), n..n+m-1 region 1
/// (l1 = (L - x_r1) / m), Eq. (16).
template <class S>
void calcRodElementFrame(const RodGeometry& g, int e, const RodKinematics<S>& k, S& l, S& dl, S& r, S& dr) {
  if (e < g.n) {
    l = k.xr1 / g.n;
    dl = k.dxr1 / g.n;
    r = static_cast<double>(e) * l;
    dr = static_cast<double>(e) * dl;
  } else {
    const double j = e - g.n;
    l = (g.L - k.xr1) / g.m;
    dl = -k.dxr1 / g.m;
    r = k.xr1 + j * l;
    dr = k.dxr1 + j * dl;
  }
}

/// Fields u v w beta gamma and their s-derivatives at a = x/l, Eq. (24). SF is the
/// scalar type of the shape functions, S that of the nodal values.
template <class S>
struct RodFields {
  S u, v, w, beta, gamma, du, dv, dw, dbeta, dgamma;
};
template <class SF, class S, class R = decltype(std::declval<SF>() * std::declval<S>())>
RodFields<R> interpolateRod(const BendingShapeT<SF>& b, double a, const SF& l, const S* q) {
  RodFields<R> f;
  f.u = (1 - a) * q[0] + a * q[5];
  f.du = (q[5] - q[0]) / l;
  f.v = b.Nv[0] * q[1] + b.Nv[1] * q[4] + b.Nv[2] * q[6] + b.Nv[3] * q[9];
  f.dv = b.dNv[0] * q[1] + b.dNv[1] * q[4] + b.dNv[2] * q[6] + b.dNv[3] * q[9];
  f.gamma = b.NG[0] * q[1] + b.NG[1] * q[4] + b.NG[2] * q[6] + b.NG[3] * q[9];
  f.dgamma = b.dNG[0] * q[1] + b.dNG[1] * q[4] + b.dNG[2] * q[6] + b.dNG[3] * q[9];
  f.w = b.Nv[0] * q[2] - b.Nv[1] * q[3] + b.Nv[2] * q[7] - b.Nv[3] * q[8];
  f.dw = b.dNv[0] * q[2] - b.dNv[1] * q[3] + b.dNv[2] * q[7] - b.dNv[3] * q[8];
  f.beta = -b.NG[0] * q[2] + b.NG[1] * q[3] - b.NG[2] * q[7] + b.NG[3] * q[8];
  f.dbeta = -b.dNG[0] * q[2] + b.dNG[1] * q[3] - b.dNG[2] * q[7] + b.dNG[3] * q[8];
  return f;
}

/// Rigid-half-element fields (the node-body inertia of NodeMass.h,
/// MassRepresentation::RigidHalfElements, written as a velocity field): the half
/// [0, l/2] moves rigidly with node 1, [l/2, l] with node 2, in the small-angle form
/// of the rod frame, with d = x - x_node:
///   u = u_k, v = v_k + gamma_k d, w = w_k - beta_k d, beta = beta_k, gamma = gamma_k.
/// Only the kinetic energy uses it; the strain energy keeps the shape functions.
template <class SF, class S, class R = decltype(std::declval<SF>() * std::declval<S>())>
RodFields<R> interpolateRodRigidHalf(double a, const SF& l, const S* q) {
  const int k = a < 0.5 ? 0 : 5;
  const SF d = (a < 0.5 ? a : a - 1.0) * l;
  RodFields<R> f;
  f.u = R(q[k]);
  f.v = q[k + 1] + d * q[k + 4];
  f.w = q[k + 2] - d * q[k + 3];
  f.beta = R(q[k + 3]);
  f.gamma = R(q[k + 4]);
  f.du = f.dv = f.dw = f.dbeta = f.dgamma = R(0.0);  // not used (kinetic energy only)
  return f;
}

/// Rod element e: kinetic energy Eq. (22) as 7 squared velocity components per Gauss
/// point (vel scaled by sqrt(l) so that the weights are constants):
///   i_r:  sqrt(l) (rdot_i + udot - v phidot)
///   j_r:  sqrt(l) (vdot + phidot (r_i + x + u))
///   k_r:  sqrt(l) wdot
///   sqrt(l) betadot, sqrt(l) gammadot, sqrt(l) phidot beta, sqrt(l) phidot gamma
/// weights rhoA w_g for the first three, rhoI w_g for the others. Strain energy Eq. (23).
struct RodElementTerms {
  RodGeometry geo;
  int element = 0;
  static constexpr int kTerms = 28;
  double weight(int c) const {
    return (c % 7 < 3 ? geo.rhoA : geo.rhoI) * (geo.rigidHalfMass ? kRodHalfGw : kRodGw[c / 7]);
  }

  /// x of type SX (the results' type S in pass A), rates s of type SS (double in pass A).
  template <class SX, class SS, class S>
  void operator()(const SX* x, const SS* s, S* vel, S* U) const {
    eval<SX, SX, SS, S>(x[10], x, s, vel, U);
  }
  /// Pass with derivatives with respect to the velocities only: the positions carry no
  /// such derivative, so they (and the shape functions and the rigid kinematics, which
  /// depend on phi0 alone) are kept in the inner type; no strain energy.
  template <class S>
  void evalVelocityPass(const S* x, const S* s, S* vel) const {
    using In = std::decay_t<decltype(x[0].v)>;
    std::array<In, 11> xi;
    for (int k = 0; k < 11; ++k) xi[k] = x[k].v;
    eval<In, In, S, S>(xi[10], xi.data(), s, vel, static_cast<S*>(nullptr));
  }

  /// phi0 (type SF) is x[10]; the nodal values are SX, the rates SS, the results S.
  /// The nodal rates are interpolated with the same shape functions (the paper's
  /// udot = N qdot; the rate of the shape functions through l(t) is not included,
  /// README.md "dropped terms").
  template <class SF, class SX, class SS, class S>
  void eval(const SF& phi0, const SX* x, const SS* s, S* vel, S* U) const {
    const RodKinematics<SF> k = calcRodKinematics(geo, phi0);
    SF l, dl, r, dr;
    calcRodElementFrame(geo, element, k, l, dl, r, dr);
    const S phidot = k.dphi * s[10];
    const S rdot = geo.keepRdot ? S(dr * s[10]) : S(0.0);
    const SF sl = sqrt(l);
    const SF phiShear = 12 * geo.EI / (geo.kGA * l * l);
    SX energy(0.0);
    for (int g = 0; g < 4; ++g) {
      const double a = kRodGp[g];
      const BendingShapeT<SF> b = calcBendingShapeT(a, l, phiShear);
      const RodFields<SX> f = interpolateRod(b, a, l, x);
      S* v = vel + 7 * g;
      if (geo.rigidHalfMass) {
        const double ah = kRodHalfGp[g];
        const RodFields<SX> fh = interpolateRodRigidHalf(ah, l, x);
        const auto fdh = interpolateRodRigidHalf(ah, l, s);
        setVelocityTerms(v, sl, rdot, phidot, r + ah * l, fh, fdh);
      } else {
        setVelocityTerms(v, sl, rdot, phidot, r + a * l, f, interpolateRod(b, a, l, s));
      }
      if constexpr (std::is_same_v<SX, S>) {
        if (U) {
          const SX sy = f.dv - f.gamma, sz = f.dw + f.beta;
          energy += (kRodGw[g] * l) * (geo.EA * f.du * f.du + geo.EI * (f.dbeta * f.dbeta + f.dgamma * f.dgamma) +
                                       geo.kGA * (sy * sy + sz * sz));
        }
      }
    }
    if constexpr (std::is_same_v<SX, S>) {
      if (U) *U = 0.5 * energy;
    }
  }

  /// The 7 velocity components at a point at distance rx from A (fields f, rates fd).
  template <class S, class SF, class FX, class FS>
  static void setVelocityTerms(S* v, const SF& sl, const S& rdot, const S& phidot, const SF& rx, const FX& f,
                               const FS& fd) {
    v[0] = sl * (rdot + fd.u - f.v * phidot);
    v[1] = sl * (fd.v + phidot * (rx + f.u));
    v[2] = sl * fd.w;
    v[3] = sl * fd.beta;
    v[4] = sl * fd.gamma;
    v[5] = sl * (phidot * f.beta);
    v[6] = sl * (phidot * f.gamma);
  }
};

/// Rigid crank, Eqs. (14)-(15): x = [V0 W0 B0 Gamma0 phi0] of station 11.
///   v_G = V0dot j + W0dot k + (phi0dot i + B0dot j + Gamma0dot k) x (lc/2 j_s)
///   omega_s from Eq. (2); slender bar along j_s: I_x = I_z = m lc^2/12, I_y = 0.
/// Terms: m (v_Gx, v_Gy, v_Gz), I_x omega_x, I_z omega_z.
struct CrankTerms {
  double lc = 0, mass = 0;
  static constexpr int kTerms = 5;
  double weight(int c) const { return c < 3 ? mass : mass * lc * lc / 12; }

  template <class SX, class SS, class S>
  void operator()(const SX* x, const SS* s, S* vel, S* U) const {
    const SX sn = sin(x[4]), cs = cos(x[4]);
    const SX& B = x[2];
    const SX& G = x[3];
    const SX jx = B * sn - G * cs, jy = cs, jz = sn;  // j_s, Eq. (1)
    const SX rx = 0.5 * lc * jx, ry = 0.5 * lc * jy, rz = 0.5 * lc * jz;
    const SS &wx = s[4], &wy = s[2], &wz = s[3];
    vel[0] = wy * rz - wz * ry;
    vel[1] = s[0] + wz * rx - wx * rz;
    vel[2] = s[1] + wx * ry - wy * rx;
    vel[3] = s[4] + G * s[2] - B * s[3];                        // omega_x
    vel[4] = (G * sn + B * cs) * s[4] - sn * s[2] + cs * s[3];  // omega_z
    if (U) *U = S(0.0);
  }
  template <class S>
  void evalVelocityPass(const S* x, const S* s, S* vel) const {
    (*this)(x, s, vel, static_cast<S*>(nullptr));
  }
};

/// Joint constraints (31)-(33) as p = g(x), x = [V0 W0 B0 Gamma0 phi0]:
///   v_{n+1} = V0 cos(phi) + W0 sin(phi)
///   w_{n+1} = lc (B0 sin(phi0) - Gamma0 cos(phi0))
///   beta_{n+1} = B0 cos(phi) + Gamma0 sin(phi)
template <class S>
std::array<S, 3> calcJointConstraint(const RodGeometry& g, const S* x) {
  const RodKinematics<S> k = calcRodKinematics(g, x[4]);
  const S cp = cos(k.phi), sp = sin(k.phi);
  return {x[0] * cp + x[1] * sp, g.lc * (x[2] * sin(x[4]) - x[3] * cos(x[4])), x[2] * cp + x[3] * sp};
}

}  // namespace flexmech_reference
