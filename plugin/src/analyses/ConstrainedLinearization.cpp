#include "flexmech/analyses/ConstrainedLinearization.h"

#include <Eigen/Dense>
#include <algorithm>
#include <cmath>
#include <stdexcept>
#include <string>

namespace flexmech {
namespace {

Eigen::MatrixXd toEigen(const SimTK::Matrix& A) {
  Eigen::MatrixXd B(A.nrow(), A.ncol());
  for (int i = 0; i < A.nrow(); ++i)
    for (int j = 0; j < A.ncol(); ++j) B(i, j) = A(i, j);
  return B;
}

Eigen::VectorXd toEigen(const SimTK::Vector& v) {
  Eigen::VectorXd w(v.size());
  for (int i = 0; i < v.size(); ++i) w(i) = v[i];
  return w;
}

}  // namespace

ConstrainedLinearization linearizeConstrained(const SimTK::MultibodySystem& system, const SimTK::State& state0,
                                              const ConstrainedLinearizationOptions& o) {
  if (!(o.qStep > 0 && std::isfinite(o.qStep) && o.relativeUStep > 0 && std::isfinite(o.relativeUStep)))
    throw std::invalid_argument("linearizeConstrained: the steps must be positive and finite (got qStep = " +
                                std::to_string(o.qStep) + ", relativeUStep = " + std::to_string(o.relativeUStep) + ")");
  const SimTK::SimbodyMatterSubsystem& matter = system.getMatterSubsystem();
  SimTK::State s = state0;
  const int nq = s.getNQ(), nu = s.getNU();
  if (nq != nu) throw std::invalid_argument("linearizeConstrained: needs qdot = u (nq = nu) for every mobilizer");
  ConstrainedLinearization L;
  system.realize(s, SimTK::Stage::Velocity);  // calcG needs the velocity-stage cache
  // The operating point's accelerations and multipliers (the loads it carries).
  SimTK::Vector udotStar(nu, 0.0), lambdaStar(s.getNMultipliers(), 0.0);
  if (o.operatingLoads) {
    system.realize(s, SimTK::Stage::Acceleration);
    udotStar = s.getUDot();
    lambdaStar = s.getMultipliers();
  }
  L.udot0 = toEigen(udotStar);
  L.lambda0 = toEigen(lambdaStar);
  SimTK::Matrix Ms, Gs;
  matter.calcM(s, Ms);
  matter.calcG(s, Gs);
  L.M = toEigen(Ms);
  L.G = Gs.nrow() > 0 ? toEigen(Gs) : Eigen::MatrixXd(0, nu);
  // A Motion that prescribes a mobilizer's speeds (a drive on a modal shaft's
  // spin, Drive.h) holds them like a ConstantSpeed constraint: du = 0 there,
  // one row e_j of G per prescribed mobility.
  for (SimTK::MobilizedBodyIndex b(1); b < matter.getNumBodies(); ++b) {
    const SimTK::MobilizedBody& body = matter.getMobilizedBody(b);
    if (!body.hasMotion() || body.getUMotionMethod(s) == SimTK::Motion::Free) continue;
    for (int k = 0; k < body.getNumU(s); ++k) {
      L.G.conservativeResize(L.G.rows() + 1, nu);
      L.G.row(L.G.rows() - 1).setZero();
      L.G(L.G.rows() - 1, body.getFirstUIndex(s) + k) = 1;
    }
  }

  auto residual = [&](SimTK::State& st) {
    system.realize(st, SimTK::Stage::Dynamics);
    SimTK::Vector r;
    matter.calcResidualForce(st, system.getMobilityForces(st, SimTK::Stage::Dynamics),
                             system.getRigidBodyForces(st, SimTK::Stage::Dynamics), udotStar, lambdaStar, r);
    return r;
  };
  double uScale = 1;
  for (int i = 0; i < nu; ++i) uScale = std::max(uScale, std::abs(s.getU()[i]));
  const double hu = o.relativeUStep * uScale;
  L.K.resize(nu, nu);
  L.C = Eigen::MatrixXd::Zero(nu, nu);
  for (int j = 0; j < nu; ++j) {
    for (int level = 0; level < (o.damping ? 2 : 1); ++level) {
      SimTK::State sp = s, sm = s;
      const double h = level == 0 ? o.qStep : hu;
      if (level == 0) {
        sp.updQ()[j] += h;
        sm.updQ()[j] -= h;
      } else {
        sp.updU()[j] += h;
        sm.updU()[j] -= h;
      }
      const SimTK::Vector rp = residual(sp), rm = residual(sm);
      Eigen::MatrixXd& A = level == 0 ? L.K : L.C;
      for (int i = 0; i < nu; ++i) A(i, j) = (rp[i] - rm[i]) / (2 * h);
    }
  }
  if (o.symmetrizeStiffness) L.K = 0.5 * (L.K + L.K.transpose()).eval();
  if (L.G.rows() > 0) {
    Eigen::FullPivLU<Eigen::MatrixXd> lu(L.G);
    lu.setThreshold(1e-10);
    L.N = lu.kernel();
    // Orthonormalize the basis.
    Eigen::HouseholderQR<Eigen::MatrixXd> qr(L.N);
    L.N = qr.householderQ() * Eigen::MatrixXd::Identity(nu, L.N.cols());
  } else {
    L.N = Eigen::MatrixXd::Identity(nu, nu);
  }
  L.Mr = L.N.transpose() * L.M * L.N;
  L.Mr = 0.5 * (L.Mr + L.Mr.transpose()).eval();
  L.Cr = L.N.transpose() * L.C * L.N;
  L.Kr = L.N.transpose() * L.K * L.N;
  if (o.symmetrizeStiffness) L.Kr = 0.5 * (L.Kr + L.Kr.transpose()).eval();
  return L;
}

ConstrainedLinearization linearizeConstrained(const SimTK::MultibodySystem& system, const SimTK::State& state,
                                              double step) {
  ConstrainedLinearizationOptions o;
  o.qStep = step;
  o.damping = false;
  o.operatingLoads = false;
  o.symmetrizeStiffness = true;
  return linearizeConstrained(system, state, o);
}

}  // namespace flexmech
