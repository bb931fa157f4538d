#include "flexmech/element/ModalBasis.h"

#include <Eigen/Eigenvalues>
#include <cmath>
#include <stdexcept>
#include <string>

#include "flexmech/element/ModalSolver.h"

namespace flexmech {

void ModalBasisOptions::validate() const {
  if (!std::isfinite(cutoff) || cutoff < 0)
    throw std::invalid_argument("modal basis: cutoff must be a finite frequency >= 0");
  if ((numModes >= 0) == (cutoff > 0))
    throw std::invalid_argument("modal basis: give exactly one of modes (a count) and cutoff (a frequency)");
}

double rigidModeThreshold(double omegaMax) { return 1e-6 * omegaMax; }

namespace {
// Columns of X made M-orthonormal and then K-diagonal among themselves; columns
// that are (numerically) dependent are dropped. Frequencies ascending.
void diagonalize(const MatrixXd& X, const MatrixXd& M, const MatrixXd& K, MatrixXd& shapes, Eigen::VectorXd& omega) {
  if (X.cols() == 0) {
    shapes = MatrixXd(X.rows(), 0);
    omega = Eigen::VectorXd(0);
    return;
  }
  Eigen::SelfAdjointEigenSolver<MatrixXd> gram(X.transpose() * M * X);
  const Eigen::VectorXd& s = gram.eigenvalues();
  const double keep = 1e-9 * s.maxCoeff();
  std::vector<int> independent;
  for (Eigen::Index i = 0; i < s.size(); ++i)
    if (s(i) > keep) independent.push_back(static_cast<int>(i));
  MatrixXd T(X.cols(), static_cast<Eigen::Index>(independent.size()));
  for (size_t j = 0; j < independent.size(); ++j)
    T.col(j) = gram.eigenvectors().col(independent[j]) / std::sqrt(s(independent[j]));
  const MatrixXd Y = X * T;  // M-orthonormal
  Eigen::SelfAdjointEigenSolver<MatrixXd> stiff(Y.transpose() * K * Y);
  shapes = Y * stiff.eigenvectors();
  omega = stiff.eigenvalues().cwiseMax(0.0).cwiseSqrt();
}

// As diagonalize, with independence judged in the energy norm, on columns scaled
// to unit strain energy (the columns are residual static shapes: no rigid
// content, so x^T K x > 0 unless x = 0). Static shapes of loads at nearby
// stations differ mostly by a local kink, small in displacement but not in
// energy: measured for forces and moments at three stations 6 mm apart on a 1 m
// rod, the M-Gram matrix's smallest eigenvalue is 3e-10 of its largest (one of
// the six shapes would be dropped) and the scaled K-Gram's is 4e-3 of the
// largest. Columns below 1e-9 of the largest scaled K-Gram eigenvalue are
// dependent and dropped, as are zero columns (a load the kept modes represent
// exactly). In the K-orthonormal span Z the mass Z^T M Z = W mu W^T gives the
// shapes Z W mu^-1/2 with omega^2 = 1/mu.
void diagonalizeByEnergy(const MatrixXd& X, const MatrixXd& M, const MatrixXd& K, MatrixXd& shapes,
                         Eigen::VectorXd& omega) {
  const Eigen::VectorXd energy = (X.transpose() * K * X).diagonal();
  const double largest = X.cols() ? energy.maxCoeff() : 0.0;
  std::vector<int> nonzero;
  for (Eigen::Index j = 0; j < X.cols(); ++j)
    if (energy(j) > 1e-24 * largest && energy(j) > 0) nonzero.push_back(static_cast<int>(j));
  MatrixXd Xs(X.rows(), static_cast<Eigen::Index>(nonzero.size()));
  for (size_t j = 0; j < nonzero.size(); ++j) Xs.col(j) = X.col(nonzero[j]) / std::sqrt(energy(nonzero[j]));
  std::vector<int> independent;
  Eigen::SelfAdjointEigenSolver<MatrixXd> gram;
  if (Xs.cols() > 0) {
    gram.compute(Xs.transpose() * K * Xs);
    const Eigen::VectorXd& s = gram.eigenvalues();
    for (Eigen::Index i = 0; i < s.size(); ++i)
      if (s(i) > 1e-9 * s.maxCoeff()) independent.push_back(static_cast<int>(i));
  }
  MatrixXd T(Xs.cols(), static_cast<Eigen::Index>(independent.size()));
  for (size_t j = 0; j < independent.size(); ++j)
    T.col(j) = gram.eigenvectors().col(independent[j]) / std::sqrt(gram.eigenvalues()(independent[j]));
  const MatrixXd Z = Xs * T;  // K-orthonormal
  const Eigen::Index n = Z.cols();
  shapes.resize(Z.rows(), n);
  omega.resize(n);
  if (n == 0) return;
  Eigen::SelfAdjointEigenSolver<MatrixXd> mass(Z.transpose() * M * Z);
  for (Eigen::Index i = 0; i < n; ++i) {  // mu descending: omega ascending
    const Eigen::Index k = n - 1 - i;
    const double mu = mass.eigenvalues()(k);
    if (!(mu > 0)) throw std::runtime_error("modal basis: a static-correction shape without mass");
    shapes.col(i) = Z * mass.eigenvectors().col(k) / std::sqrt(mu);
    omega(i) = 1 / std::sqrt(mu);
  }
}
}  // namespace

ModalBasis::ModalBasis(const SystemMatrices& system, const ModalBasisOptions& options)
    : coordinates_(system.coordinates) {
  options.validate();
  const MatrixXd& M = system.M;
  const MatrixXd& K = system.K;
  const UndampedModes all = calcUndampedModes(M, K);
  const Eigen::Index n = all.omega.size();
  if (n == 0) throw std::invalid_argument("modal basis: the basis model has no coordinates");
  const double rigid = rigidModeThreshold(all.omega.maxCoeff());

  int rigidCount = 0;
  while (rigidCount < n && all.omega(rigidCount) <= rigid) ++rigidCount;
  int elastic = 0;
  if (options.numModes >= 0) {
    if (options.numModes > n - rigidCount)
      throw std::invalid_argument("modal basis: modes = " + std::to_string(options.numModes) +
                                  " but the basis model has only " + std::to_string(n - rigidCount) +
                                  " elastic modes (refine basis_elements)");
    elastic = options.numModes;
  } else {
    while (rigidCount + elastic < n && all.omega(rigidCount + elastic) <= options.cutoff) ++elastic;
  }
  const int first = options.keepRigidModes ? 0 : rigidCount;
  const int kept = rigidCount + elastic;  // modes [first, kept) join the basis
  if (kept == first && options.staticCorrections.empty())
    throw std::invalid_argument(
        "modal basis: cutoff " + std::to_string(options.cutoff) + " rad/s is below the first elastic mode (" +
        std::to_string(all.omega(std::min<Eigen::Index>(rigidCount, n - 1))) + " rad/s): the basis would be empty");
  numNormal_ = kept - first;

  // Residual static shapes of the listed unit loads, from the dropped elastic modes.
  MatrixXd residual(M.rows(), static_cast<Eigen::Index>(options.staticCorrections.size()));
  for (size_t j = 0; j < options.staticCorrections.size(); ++j) {
    const NodeDof& at = options.staticCorrections[j];
    const int i = system.indexOf(at.node, at.dof);
    if (i < 0)
      throw std::invalid_argument("modal basis: static correction at node " + std::to_string(at.node) + " dof " +
                                  dofName(at.dof) + ", which the basis model does not carry or holds fixed");
    residual.col(j).setZero();
    for (Eigen::Index k = kept; k < n; ++k)
      if (all.omega(k) > rigid)
        residual.col(j) += all.shapes.col(k) * (all.shapes(i, k) / (all.omega(k) * all.omega(k)));
  }
  MatrixXd correction;
  Eigen::VectorXd correctionOmega;
  if (options.energyIndependence)
    diagonalizeByEnergy(residual, M, K, correction, correctionOmega);
  else
    diagonalize(residual, M, K, correction, correctionOmega);

  shapes_.resize(M.rows(), numNormal_ + correction.cols());
  shapes_.leftCols(numNormal_) = all.shapes.middleCols(first, numNormal_);
  shapes_.rightCols(correction.cols()) = correction;
  omega_.resize(shapes_.cols());
  omega_.head(numNormal_) = all.omega.segment(first, numNormal_);
  omega_.tail(correction.cols()) = correctionOmega;
  G_ = system.G.size() ? MatrixXd(shapes_.transpose() * system.G * shapes_)
                       : MatrixXd::Zero(shapes_.cols(), shapes_.cols());
  C_ = system.C.size() ? MatrixXd(shapes_.transpose() * system.C * shapes_)
                       : MatrixXd::Zero(shapes_.cols(), shapes_.cols());
}

double ModalBasis::getMaxFrequency() const { return omega_.size() ? omega_.maxCoeff() : 0.0; }

MatrixXd ModalBasis::calcReducedStiffness() const { return omega_.cwiseAbs2().asDiagonal(); }

Eigen::RowVectorXd ModalBasis::getRow(int node, int dof) const {
  for (size_t i = 0; i < coordinates_.size(); ++i)
    if (coordinates_[i].node == node && coordinates_[i].dof == dof) return shapes_.row(static_cast<Eigen::Index>(i));
  return Eigen::RowVectorXd::Zero(shapes_.cols());
}

Eigen::VectorXd ModalBasis::calcStaticResponse(const Eigen::VectorXd& f) const {
  const double rigid = rigidModeThreshold(getMaxFrequency());
  Eigen::VectorXd eta = shapes_.transpose() * f;
  for (Eigen::Index k = 0; k < eta.size(); ++k) eta(k) = omega_(k) > rigid ? eta(k) / (omega_(k) * omega_(k)) : 0.0;
  return eta;
}

}  // namespace flexmech
