#include "flexmech/element/BeamModel.h"

#include <algorithm>
#include <stdexcept>
#include <string>

#include "Checks.h"

namespace flexmech {

int SystemMatrices::indexOf(int node, int dof) const {
  for (size_t i = 0; i < coordinates.size(); ++i)
    if (coordinates[i].node == node && coordinates[i].dof == dof) return static_cast<int>(i);
  return -1;
}

MatrixXd SystemMatrices::expandToNodes(const Eigen::VectorXd& reduced, int numNodes) const {
  MatrixXd full = MatrixXd::Zero(numNodes, kDofsPerNode);
  for (size_t i = 0; i < coordinates.size(); ++i)
    full(coordinates[i].node, coordinates[i].dof) = reduced(static_cast<Eigen::Index>(i));
  return full;
}

BeamModel::BeamModel(std::vector<double> stations, std::vector<BeamProperties> props) : stations_(std::move(stations)) {
  if (stations_.size() < 2)
    throw std::invalid_argument("beam: at least two stations are needed (got " + std::to_string(stations_.size()) +
                                ")");
  if (props.size() != stations_.size() - 1)
    throw std::invalid_argument("beam: " + std::to_string(stations_.size()) + " stations need " +
                                std::to_string(stations_.size() - 1) + " element properties (got " +
                                std::to_string(props.size()) + ")");
  for (size_t i = 0; i + 1 < stations_.size(); ++i) {
    const double l = stations_[i + 1] - stations_[i];
    if (!(l > 0))
      throw std::invalid_argument("beam: stations must increase; station " + std::to_string(i + 1) + " (" +
                                  detail::formatValue(stations_[i + 1]) + " m) is not beyond station " +
                                  std::to_string(i) + " (" + detail::formatValue(stations_[i]) + " m)");
    elements_.emplace_back(l, props[i]);
  }
}

BeamModel BeamModel::uniform(double length, int n, const BeamProperties& p) {
  detail::requirePositive(length, "length [m]", "beam");
  if (n < 1) throw std::invalid_argument("beam: number of elements must be at least 1 (got " + std::to_string(n) + ")");
  std::vector<double> x(n + 1);
  for (int i = 0; i <= n; ++i) x[i] = length * i / n;
  return BeamModel(std::move(x), std::vector<BeamProperties>(n, p));
}

std::vector<double> BeamModel::calcMeshStations(double length, int n, std::vector<double> required) {
  detail::requirePositive(length, "length [m]", "beam mesh");
  std::sort(required.begin(), required.end());
  std::vector<double> cuts{0.0};
  for (double x : required) {
    if (!(x > 0 && x < length))
      throw std::invalid_argument("beam mesh: required station " + detail::formatValue(x) +
                                  " m lies outside the open interval (0, " + detail::formatValue(length) + ")");
    if (x > cuts.back()) cuts.push_back(x);
  }
  cuts.push_back(length);
  const int spans = static_cast<int>(cuts.size()) - 1;
  if (n < spans)
    throw std::invalid_argument("beam mesh: " + std::to_string(n) + " elements cannot put a node on each of " +
                                std::to_string(spans - 1) + " required stations (need at least " +
                                std::to_string(spans) + ")");
  std::vector<double> x{0.0};
  int used = 0;
  for (int s = 0; s < spans; ++s) {
    const double span = cuts[s + 1] - cuts[s];
    const int left = spans - s - 1;  // spans still to mesh after this one, one element each at least
    int ns = s + 1 == spans ? n - used : std::max(1, static_cast<int>(std::lround(n * span / length)));
    ns = std::min(ns, n - used - left);
    used += ns;
    for (int i = 1; i <= ns; ++i) x.push_back(i == ns ? cuts[s + 1] : cuts[s] + span * i / ns);
  }
  return x;
}

int BeamModel::findNode(double x, double tol) const {
  for (int i = 0; i < getNumNodes(); ++i)
    if (std::abs(stations_[i] - x) <= tol) return i;
  return -1;
}

void BeamModel::checkNode(int node, const char* what) const {
  if (node < 0 || node >= getNumNodes())
    throw std::out_of_range(std::string("beam: ") + what + " at node " + std::to_string(node) +
                            ", but the beam has nodes 0.." + std::to_string(getNumNodes() - 1));
}

void BeamModel::addDisk(int node, const RigidDisk& disk) {
  checkNode(node, "disk");
  disk.validate();
  disks_.emplace_back(node, disk);
}

void BeamModel::addSpring(int node, int dof, double k, double c) {
  checkNode(node, "spring");
  if (dof < 0 || dof >= kDofsPerNode) throw std::out_of_range("beam: spring dof must be 0..5");
  detail::requireNonNegative(k, "spring stiffness", "beam spring at node " + std::to_string(node));
  detail::requireNonNegative(c, "spring damping", "beam spring at node " + std::to_string(node));
  NodeSpring s{node, Matrix6::Zero(), Matrix6::Zero()};
  s.K(dof, dof) = k;
  s.C(dof, dof) = c;
  springs_.push_back(s);
}

void BeamModel::addBearing(int node, const Eigen::Matrix2d& K, const Eigen::Matrix2d& C) {
  checkNode(node, "bearing");
  if (!K.allFinite() || !C.allFinite())
    throw std::invalid_argument("beam: bearing at node " + std::to_string(node) +
                                " has a non-finite stiffness or damping coefficient");
  NodeSpring s{node, Matrix6::Zero(), Matrix6::Zero()};
  s.K.block<2, 2>(Uy, Uy) = K;
  s.C.block<2, 2>(Uy, Uy) = C;
  springs_.push_back(s);
}

void BeamModel::fix(int node, int dof) {
  checkNode(node, "fixed dof");
  if (dof < 0 || dof >= kDofsPerNode) throw std::out_of_range("beam: fixed dof must be 0..5");
  fixed_.push_back({node, dof});
}

void BeamModel::fix(int node, const std::vector<int>& dofs) {
  for (int d : dofs) fix(node, d);
}

void BeamModel::setCarriedDofs(std::vector<int> dofs) {
  for (int d : dofs)
    if (d < 0 || d >= kDofsPerNode) throw std::out_of_range("beam: carried dof must be 0..5");
  carried_ = std::move(dofs);
}

SystemMatrices BeamModel::assembleFull(MassRepresentation rep) const {
  const int n = kDofsPerNode * getNumNodes();
  SystemMatrices s;
  s.M = s.K = s.C = s.G = MatrixXd::Zero(n, n);
  for (int e = 0; e < getNumElements(); ++e) {
    const int o = kDofsPerNode * e;  // element e joins nodes e and e+1: contiguous block
    s.K.block<12, 12>(o, o) += elements_[e].calcStiffness();
    s.M.block<12, 12>(o, o) += calcElementMass(elements_[e], rep);
    s.G.block<12, 12>(o, o) += calcElementGyroscopic(elements_[e], rep);
  }
  for (const auto& [node, disk] : disks_) {
    const int o = kDofsPerNode * node;
    s.M.block<6, 6>(o, o) += disk.calcMass();
    s.G.block<6, 6>(o, o) += disk.calcGyroscopic();
  }
  for (const NodeSpring& sp : springs_) {
    const int o = kDofsPerNode * sp.node;
    s.K.block<6, 6>(o, o) += sp.K;
    s.C.block<6, 6>(o, o) += sp.C;
  }
  for (int node = 0; node < getNumNodes(); ++node)
    for (int d = 0; d < kDofsPerNode; ++d) s.coordinates.push_back({node, d});
  return s;
}

SystemMatrices BeamModel::assemble(MassRepresentation rep) const {
  const SystemMatrices full = assembleFull(rep);
  std::vector<int> keep;
  SystemMatrices s;
  for (size_t i = 0; i < full.coordinates.size(); ++i) {
    const NodeDof c = full.coordinates[i];
    const bool carried = std::find(carried_.begin(), carried_.end(), c.dof) != carried_.end();
    const bool fixed = std::find(fixed_.begin(), fixed_.end(), c) != fixed_.end();
    if (carried && !fixed) {
      keep.push_back(static_cast<int>(i));
      s.coordinates.push_back(c);
    }
  }
  const int m = static_cast<int>(keep.size());
  auto reduce = [&](const MatrixXd& A) {
    MatrixXd R(m, m);
    for (int i = 0; i < m; ++i)
      for (int j = 0; j < m; ++j) R(i, j) = A(keep[i], keep[j]);
    return R;
  };
  s.M = reduce(full.M);
  s.K = reduce(full.K);
  s.C = reduce(full.C);
  s.G = reduce(full.G);
  return s;
}

}  // namespace flexmech
