#include "flexmech/element/ModalSolver.h"

#include <Eigen/Cholesky>
#include <Eigen/Eigenvalues>
#include <Eigen/LU>
#include <algorithm>
#include <cmath>
#include <stdexcept>

namespace flexmech {

const char* toString(Whirl w) {
  switch (w) {
    case Whirl::Forward: return "forward";
    case Whirl::Backward: return "backward";
    case Whirl::None: return "none";
  }
  return "?";
}

UndampedModes calcUndampedModes(const MatrixXd& M, const MatrixXd& K) {
  if (M.rows() != K.rows() || M.rows() != M.cols() || K.rows() != K.cols())
    throw std::invalid_argument("calcUndampedModes: M and K must be square and of equal size");
  // Coordinates without any inertia (rotations of an Euler-Bernoulli beam under
  // row-sum lumping) are condensed statically, which is exact for massless dofs:
  // K* = K_mm - K_ms K_ss^-1 K_sm.
  const double scale = M.cwiseAbs().maxCoeff();
  std::vector<int> massive, massless;
  for (Eigen::Index i = 0; i < M.rows(); ++i)
    (M.row(i).cwiseAbs().maxCoeff() <= 1e-14 * scale ? massless : massive).push_back(static_cast<int>(i));
  const Eigen::Index nm = static_cast<Eigen::Index>(massive.size());
  const Eigen::Index ns = static_cast<Eigen::Index>(massless.size());
  MatrixXd Mmm(nm, nm), Kmm(nm, nm), Kms(nm, ns), Kss(ns, ns);
  for (Eigen::Index i = 0; i < nm; ++i) {
    for (Eigen::Index j = 0; j < nm; ++j) {
      Mmm(i, j) = M(massive[i], massive[j]);
      Kmm(i, j) = K(massive[i], massive[j]);
    }
    for (Eigen::Index j = 0; j < ns; ++j) Kms(i, j) = K(massive[i], massless[j]);
  }
  for (Eigen::Index i = 0; i < ns; ++i)
    for (Eigen::Index j = 0; j < ns; ++j) Kss(i, j) = K(massless[i], massless[j]);
  MatrixXd condensation = MatrixXd::Zero(ns, nm);  // q_s = condensation * q_m
  if (ns > 0) {
    Eigen::FullPivLU<MatrixXd> lu(Kss);
    if (!lu.isInvertible())
      throw std::runtime_error(
          "calcUndampedModes: massless coordinates without stiffness "
          "(a carried dof has neither inertia nor support)");
    condensation = -lu.solve(Kms.transpose());
    Kmm += Kms * condensation;
  }
  if (Eigen::LLT<MatrixXd>(Mmm).info() != Eigen::Success)
    throw std::runtime_error(
        "calcUndampedModes: the mass matrix is not positive definite "
        "(a carried dof has no inertia of its own)");
  Eigen::GeneralizedSelfAdjointEigenSolver<MatrixXd> solver(0.5 * (Kmm + Kmm.transpose()), Mmm);
  if (solver.info() != Eigen::Success) throw std::runtime_error("calcUndampedModes: the eigensolver did not converge");
  UndampedModes modes;
  // Rigid-body modes come out as tiny eigenvalues of either sign: clamp at 0.
  modes.omega = solver.eigenvalues().cwiseMax(0.0).cwiseSqrt();
  modes.shapes = MatrixXd::Zero(M.rows(), nm);
  const MatrixXd& phi = solver.eigenvectors();
  const MatrixXd phiS = condensation * phi;
  for (Eigen::Index i = 0; i < nm; ++i) modes.shapes.row(massive[i]) = phi.row(i);
  for (Eigen::Index i = 0; i < ns; ++i) modes.shapes.row(massless[i]) = phiS.row(i);
  return modes;
}

LateralPairs lateralPairs(const SystemMatrices& s) {
  for (auto [first, second] : {std::pair{Uy, Uz}, std::pair{Ry, Rz}}) {
    LateralPairs pairs;
    for (size_t i = 0; i < s.coordinates.size(); ++i)
      if (s.coordinates[i].dof == first) {
        const int j = s.indexOf(s.coordinates[i].node, second);
        if (j >= 0) pairs.emplace_back(static_cast<int>(i), j);
      }
    if (!pairs.empty()) return pairs;
  }
  return {};
}

// A mode whirls if a meaningful share of its kinetic energy (diagonal mass
// weighting) is in the lateral pairs; torsional or axial modes whose lateral
// components are rounding noise are labelled None.
Whirl classifyWhirl(const Eigen::VectorXcd& shape, const LateralPairs& pairs, const Eigen::VectorXd& massDiagonal) {
  double sense = 0, amplitude = 0, lateralEnergy = 0;
  for (const auto& [iv, iw] : pairs) {
    sense += (std::conj(shape(iv)) * shape(iw)).imag();
    amplitude += std::norm(shape(iv)) + std::norm(shape(iw));
    lateralEnergy += massDiagonal(iv) * std::norm(shape(iv)) + massDiagonal(iw) * std::norm(shape(iw));
  }
  double energy = 0;
  for (Eigen::Index i = 0; i < shape.size(); ++i) energy += massDiagonal(i) * std::norm(shape(i));
  if (amplitude == 0 || lateralEnergy <= 1e-6 * energy || std::abs(sense) <= 1e-6 * amplitude) return Whirl::None;
  return sense < 0 ? Whirl::Forward : Whirl::Backward;
}

std::vector<ComplexMode> calcStateSpaceModes(const MatrixXd& M, const MatrixXd& C, const MatrixXd& K,
                                             const LateralPairs& pairs) {
  if (C.rows() != M.rows() || C.cols() != M.cols())
    throw std::invalid_argument("calcStateSpaceModes: C must have the size of M");
  // Project on the undamped modes first: in modal coordinates eta (q = Phi eta) the
  // mass is the identity and the stiffness diag(omega^2), so the state z = [W eta; eta.]
  // with W = diag(omega) gives A = [0 W; -Kr W^-1  -Cr], a matrix close to skew-symmetric
  // whose eigenvalues the QR algorithm finds accurately even when the frequencies span
  // many decades (the plain [q; q.] form loses the low modes' damping to rounding).
  const UndampedModes undamped = calcUndampedModes(M, 0.5 * (K + K.transpose()));
  const MatrixXd& Phi = undamped.shapes;
  const Eigen::VectorXd massDiagonal = M.diagonal().cwiseAbs();
  const Eigen::Index n = Phi.cols();
  const MatrixXd Kr = Phi.transpose() * K * Phi;
  const MatrixXd Cr = Phi.transpose() * C * Phi;
  const double top = undamped.omega.size() ? undamped.omega.maxCoeff() : 0.0;
  Eigen::VectorXd w(n);
  for (Eigen::Index i = 0; i < n; ++i)
    w(i) = undamped.omega(i) > 1e-9 * top ? undamped.omega(i) : 1.0;  // rigid modes: unscaled
  MatrixXd A = MatrixXd::Zero(2 * n, 2 * n);
  A.topRightCorner(n, n) = w.asDiagonal();
  A.bottomLeftCorner(n, n) = -Kr * w.cwiseInverse().asDiagonal();
  A.bottomRightCorner(n, n) = -Cr;
  Eigen::EigenSolver<MatrixXd> solver(A);
  if (solver.info() != Eigen::Success)
    throw std::runtime_error("calcStateSpaceModes: the eigensolver did not converge");
  const Eigen::VectorXcd lambda = solver.eigenvalues();
  const Eigen::MatrixXcd vectors = solver.eigenvectors();
  const double scale = lambda.size() ? lambda.cwiseAbs().maxCoeff() : 0.0;

  std::vector<ComplexMode> oscillating, real;
  for (Eigen::Index k = 0; k < 2 * n; ++k) {
    const std::complex<double> l = lambda(k);
    const bool isReal = std::abs(l.imag()) <= 1e-10 * std::max(scale, 1.0);
    if (!isReal && l.imag() < 0) continue;  // one of each conjugate pair
    ComplexMode mode;
    mode.eigenvalue = l;
    mode.dampedFrequency = isReal ? 0.0 : l.imag();
    mode.naturalFrequency = std::abs(l);
    mode.dampingRatio = mode.naturalFrequency > 0 ? -l.real() / mode.naturalFrequency : 0.0;
    const Eigen::VectorXcd eta = w.cwiseInverse().asDiagonal() * vectors.col(k).head(n);
    Eigen::VectorXcd q = Phi * eta;
    Eigen::Index imax = 0;
    q.cwiseAbs().maxCoeff(&imax);
    if (std::abs(q(imax)) > 0) q /= q(imax);
    mode.shape = q;
    mode.whirl = isReal ? Whirl::None : classifyWhirl(q, pairs, massDiagonal);
    (isReal ? real : oscillating).push_back(std::move(mode));
  }
  std::sort(oscillating.begin(), oscillating.end(),
            [](const ComplexMode& a, const ComplexMode& b) { return a.dampedFrequency < b.dampedFrequency; });
  std::sort(real.begin(), real.end(),
            [](const ComplexMode& a, const ComplexMode& b) { return a.naturalFrequency < b.naturalFrequency; });
  oscillating.insert(oscillating.end(), real.begin(), real.end());
  return oscillating;
}

std::vector<ComplexMode> calcSpinningModes(const SystemMatrices& s, double spin) {
  return calcStateSpaceModes(s.M, s.C + spin * s.G, s.K, lateralPairs(s));
}

}  // namespace flexmech
