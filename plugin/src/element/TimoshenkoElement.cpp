#include "flexmech/element/TimoshenkoElement.h"

#include <array>
#include <cmath>

#include "Checks.h"
#include "flexmech/element/ShapeFunctions.h"

namespace flexmech {
namespace {

using Row = Eigen::Matrix<double, 1, 12>;

// 4-point Gauss-Legendre on [0, 1]: exact for polynomials of degree 7, more than
// the degree-6 integrands of the consistent mass matrix.
constexpr std::array<double, 4> kGaussPoint{0.0694318442029737, 0.3300094782075719, 0.6699905217924281,
                                            0.9305681557970263};
constexpr std::array<double, 4> kGaussWeight{0.1739274225687269, 0.3260725774312731, 0.3260725774312731,
                                             0.1739274225687269};

// Interpolation rows of the six fields and of their strains at one station.
struct FieldRows {
  Row u, v, w, alpha, beta, gamma;        // displacements and rotations
  Row du, dv, dw, dalpha, dbeta, dgamma;  // their s-derivatives
};

FieldRows calcFieldRows(double a, double l, const BeamProperties& p) {
  const int n1 = 0, n2 = kDofsPerNode;
  const LinearShape lin = calcLinearShape(a, l);
  const BendingShape xy = calcBendingShape(a, l, p.calcPhiXY(l));
  const BendingShape xz = calcBendingShape(a, l, p.calcPhiXZ(l));
  FieldRows r;
  for (Row* row : {&r.u, &r.v, &r.w, &r.alpha, &r.beta, &r.gamma, &r.du, &r.dv, &r.dw, &r.dalpha, &r.dbeta, &r.dgamma})
    row->setZero();
  for (int k = 0; k < 2; ++k) {
    const int n = k == 0 ? n1 : n2;
    r.u(n + Ux) = lin.N[k];
    r.du(n + Ux) = lin.dN[k];
    r.alpha(n + Rx) = lin.N[k];
    r.dalpha(n + Rx) = lin.dN[k];
    // x-y plane: v with gamma (Rz)
    r.v(n + Uy) = xy.Nv[2 * k];
    r.v(n + Rz) = xy.Nv[2 * k + 1];
    r.dv(n + Uy) = xy.dNv[2 * k];
    r.dv(n + Rz) = xy.dNv[2 * k + 1];
    r.gamma(n + Uy) = xy.NG[2 * k];
    r.gamma(n + Rz) = xy.NG[2 * k + 1];
    r.dgamma(n + Uy) = xy.dNG[2 * k];
    r.dgamma(n + Rz) = xy.dNG[2 * k + 1];
    // x-z plane: w with beta (Ry); Ry = -dUz/dx flips the coupling signs
    r.w(n + Uz) = xz.Nv[2 * k];
    r.w(n + Ry) = -xz.Nv[2 * k + 1];
    r.dw(n + Uz) = xz.dNv[2 * k];
    r.dw(n + Ry) = -xz.dNv[2 * k + 1];
    r.beta(n + Uz) = -xz.NG[2 * k];
    r.beta(n + Ry) = xz.NG[2 * k + 1];
    r.dbeta(n + Uz) = -xz.dNG[2 * k];
    r.dbeta(n + Ry) = xz.dNG[2 * k + 1];
  }
  return r;
}

}  // namespace

TimoshenkoElement::TimoshenkoElement(double length, const BeamProperties& properties)
    : length_(length), properties_(properties) {
  detail::requirePositive(length, "element length [m]", "Timoshenko element");
}

Matrix12 TimoshenkoElement::calcStiffness() const {
  const BeamProperties& p = properties_;
  const double l = length_;
  Matrix12 K = Matrix12::Zero();
  for (int g = 0; g < 4; ++g) {
    const FieldRows r = calcFieldRows(kGaussPoint[g], l, p);
    const double w = kGaussWeight[g] * l;
    K += w * (p.EA * r.du.transpose() * r.du + p.GJ * r.dalpha.transpose() * r.dalpha +
              p.EIz * r.dgamma.transpose() * r.dgamma + p.EIy * r.dbeta.transpose() * r.dbeta);
    // Shear-rigid limits (kGA = inf) have identically zero shear strain by
    // construction of the phi = 0 shape functions: skip the inf * 0 product.
    if (std::isfinite(p.kGAy)) {
      const Row shear = r.dv - r.gamma;
      K += w * p.kGAy * shear.transpose() * shear;
    }
    if (std::isfinite(p.kGAz)) {
      const Row shear = r.dw + r.beta;
      K += w * p.kGAz * shear.transpose() * shear;
    }
  }
  return 0.5 * (K + K.transpose());
}

Matrix12 TimoshenkoElement::calcConsistentMass() const {
  const BeamProperties& p = properties_;
  const double l = length_;
  Matrix12 M = Matrix12::Zero();
  for (int g = 0; g < 4; ++g) {
    const FieldRows r = calcFieldRows(kGaussPoint[g], l, p);
    const double w = kGaussWeight[g] * l;
    M += w * (p.rhoA * (r.u.transpose() * r.u + r.v.transpose() * r.v + r.w.transpose() * r.w) +
              p.torsionalInertia * r.alpha.transpose() * r.alpha + p.rhoIy * r.beta.transpose() * r.beta +
              p.rhoIz * r.gamma.transpose() * r.gamma);
  }
  return 0.5 * (M + M.transpose());
}

Matrix12 TimoshenkoElement::calcGyroscopic() const {
  const BeamProperties& p = properties_;
  const double l = length_;
  Matrix12 G = Matrix12::Zero();
  for (int g = 0; g < 4; ++g) {
    const FieldRows r = calcFieldRows(kGaussPoint[g], l, p);
    const double w = kGaussWeight[g] * l;
    G += w * p.rhoIp * (r.beta.transpose() * r.gamma - r.gamma.transpose() * r.beta);
  }
  return G;
}

SectionDisplacement TimoshenkoElement::interpolate(double a, const Eigen::Matrix<double, 12, 1>& q) const {
  const FieldRows r = calcFieldRows(a, length_, properties_);
  return {r.u.dot(q), r.v.dot(q), r.w.dot(q), r.alpha.dot(q), r.beta.dot(q), r.gamma.dot(q)};
}

}  // namespace flexmech
