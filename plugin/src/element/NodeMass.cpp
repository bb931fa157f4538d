#include "flexmech/element/NodeMass.h"

#include <algorithm>
#include <cmath>
#include <sstream>
#include <stdexcept>
#include <string>

namespace flexmech {
namespace {

Eigen::Matrix3d skew(const Eigen::Vector3d& c) {
  Eigen::Matrix3d S;
  S << 0, -c.z(), c.y(), c.z(), 0, -c.x(), -c.y(), c.x(), 0;
  return S;
}

// Node blocks of an element's lumped matrix: node 1 at rows/cols 0..5, node 2 at 6..11.
Matrix12 blockDiagonal(const Matrix6& node1, const Matrix6& node2) {
  Matrix12 M = Matrix12::Zero();
  M.topLeftCorner<6, 6>() = node1;
  M.bottomRightCorner<6, 6>() = node2;
  return M;
}

NodeInertia rowSumInertia(const TimoshenkoElement& e) {
  const BeamProperties& p = e.getProperties();
  const double half = e.getLength() / 2;
  NodeInertia n;
  n.mass = p.rhoA * half;
  n.inertiaAboutNode.diagonal() << p.torsionalInertia * half, p.rhoIy * half, p.rhoIz * half;
  return n;
}

// HRZ: the consistent diagonal, each group scaled to its true total.
Matrix12 hrzMass(const TimoshenkoElement& e) {
  const Matrix12 Mc = e.calcConsistentMass();
  const BeamProperties& p = e.getProperties();
  const double l = e.getLength(), m = p.rhoA * l;
  const int n2 = kDofsPerNode;
  Eigen::Matrix<double, 12, 1> d = Mc.diagonal();
  const double fAxial = m / (d(Ux) + d(n2 + Ux));
  const double fXY = m / (d(Uy) + d(n2 + Uy));  // v with gamma (Rz)
  const double fXZ = m / (d(Uz) + d(n2 + Uz));  // w with beta (Ry)
  const double torsionSum = d(Rx) + d(n2 + Rx);
  const double fTorsion = torsionSum > 0 ? p.torsionalInertia * l / torsionSum : 0.0;
  for (int n : {0, n2}) {
    d(n + Ux) *= fAxial;
    d(n + Uy) *= fXY;
    d(n + Rz) *= fXY;
    d(n + Uz) *= fXZ;
    d(n + Ry) *= fXZ;
    d(n + Rx) *= fTorsion;
  }
  return d.asDiagonal();
}

// The rigid half of the element next to the node: centroid l/4 into the element.
NodeInertia rigidHalfInertia(const TimoshenkoElement& e, int end) {
  const BeamProperties& p = e.getProperties();
  const double half = e.getLength() / 2;
  NodeInertia n;
  n.mass = p.rhoA * half;
  n.centroid = Eigen::Vector3d((end == 0 ? 1.0 : -1.0) * half / 2, 0, 0);
  const double bar = p.rhoA * half * half * half / 3;  // rhoA Int_0^{l/2} x^2 dx
  n.inertiaAboutNode.diagonal() << p.torsionalInertia * half, p.rhoIy * half + bar, p.rhoIz * half + bar;
  return n;
}

}  // namespace

const char* toString(MassRepresentation r) {
  switch (r) {
    case MassRepresentation::Consistent: return "consistent";
    case MassRepresentation::RowSum: return "row-sum";
    case MassRepresentation::HRZ: return "hrz";
    case MassRepresentation::RigidHalfElements: return "rigid-half-elements";
  }
  return "?";
}

MassRepresentation massRepresentationFromString(const std::string& name) {
  for (auto r : {MassRepresentation::Consistent, MassRepresentation::RowSum, MassRepresentation::HRZ,
                 MassRepresentation::RigidHalfElements})
    if (name == toString(r)) return r;
  throw std::invalid_argument("unknown mass representation '" + name +
                              "' (allowed: consistent, row-sum, hrz, rigid-half-elements)");
}

Matrix6 NodeInertia::calcBlock() const {
  Matrix6 B = Matrix6::Zero();
  B.topLeftCorner<3, 3>() = mass * Eigen::Matrix3d::Identity();
  B.topRightCorner<3, 3>() = -mass * skew(centroid);
  B.bottomLeftCorner<3, 3>() = mass * skew(centroid);
  B.bottomRightCorner<3, 3>() = inertiaAboutNode;
  return B;
}

NodeInertia NodeInertia::fromBlock(const Matrix6& B) {
  NodeInertia n;
  n.mass = B(0, 0);
  if (n.mass > 0) {
    const Eigen::Matrix3d S = B.bottomLeftCorner<3, 3>() / n.mass;
    n.centroid = Eigen::Vector3d(S(2, 1), S(0, 2), S(1, 0));
  }
  n.inertiaAboutNode = B.bottomRightCorner<3, 3>();
  const double scale = B.cwiseAbs().maxCoeff();
  if ((n.calcBlock() - B).cwiseAbs().maxCoeff() > 1e-12 * scale)
    throw std::invalid_argument(
        "NodeInertia::fromBlock: the 6x6 block is not the inertia of a rigid body "
        "(unequal translational masses or a coupling that is not a cross product)");
  return n;
}

NodeInertia& NodeInertia::operator+=(const NodeInertia& o) {
  const double total = mass + o.mass;
  if (total > 0) centroid = (mass * centroid + o.mass * o.centroid) / total;
  mass = total;
  inertiaAboutNode += o.inertiaAboutNode;
  return *this;
}

NodeInertia calcNodeInertia(const TimoshenkoElement& e, int end, MassRepresentation r) {
  if (end != 0 && end != 1)
    throw std::out_of_range("calcNodeInertia: end must be 0 or 1 (got " + std::to_string(end) + ")");
  switch (r) {
    case MassRepresentation::RowSum: return rowSumInertia(e);
    case MassRepresentation::RigidHalfElements: return rigidHalfInertia(e, end);
    case MassRepresentation::HRZ: {
      const Matrix12 M = hrzMass(e);
      return NodeInertia::fromBlock(M.block<6, 6>(6 * end, 6 * end));
    }
    case MassRepresentation::Consistent: break;
  }
  throw std::invalid_argument(
      "calcNodeInertia: the consistent mass matrix couples the two nodes and has no node-body form");
}

Matrix12 calcElementMass(const TimoshenkoElement& e, MassRepresentation r) {
  switch (r) {
    case MassRepresentation::Consistent: return e.calcConsistentMass();
    case MassRepresentation::HRZ: return hrzMass(e);
    default: return blockDiagonal(calcNodeInertia(e, 0, r).calcBlock(), calcNodeInertia(e, 1, r).calcBlock());
  }
}

Matrix12 calcElementGyroscopic(const TimoshenkoElement& e, MassRepresentation r) {
  if (r == MassRepresentation::Consistent) return e.calcGyroscopic();
  // A node body spinning about x couples its tilts through its polar inertia;
  // the lumped polar inertia is rhoIp l/2 per node (zero for Euler-Bernoulli).
  const double polar = e.getProperties().rhoIp * e.getLength() / 2;
  Matrix12 G = Matrix12::Zero();
  for (int n : {0, kDofsPerNode}) {
    G(n + Ry, n + Rz) = polar;
    G(n + Rz, n + Ry) = -polar;
  }
  return G;
}

std::vector<NodeInertia> calcBeamNodeInertias(const std::vector<double>& stations,
                                              const std::vector<BeamProperties>& elements,
                                              MassRepresentation representation) {
  std::vector<NodeInertia> nodes(stations.size());
  for (size_t e = 0; e + 1 < stations.size() && e < elements.size(); ++e) {
    const TimoshenkoElement element(stations[e + 1] - stations[e], elements[e]);
    nodes[e] += calcNodeInertia(element, 0, representation);
    nodes[e + 1] += calcNodeInertia(element, 1, representation);
  }
  return nodes;
}

namespace {

// Simbody's Inertia::isValidInertiaMatrix with a smaller slop (1e-14 of the
// trace, Simbody's is about 1.8e-14 of at least 1), so what passes here passes there.
std::string describeInvalidMatrix(const Eigen::Matrix3d& I, const char* about) {
  const Eigen::Vector3d d = I.diagonal();
  const double slop = 1e-14 * std::max(d.sum(), 0.0);
  std::ostringstream out;
  out.precision(6);
  out << "moments " << d(0) << ", " << d(1) << ", " << d(2) << " kg m^2 about " << about;
  if (!(d.array() >= 0).all() || !I.allFinite()) return out.str() + " are not all zero or positive";
  for (int i = 0; i < 3; ++i)
    if (d(i) > d((i + 1) % 3) + d((i + 2) % 3) + slop)
      return out.str() + ": the " + std::string(i == 0 ? "polar" : "tilt") +
             " moment exceeds the sum of the other two (no rigid body has such an inertia)";
  for (int i = 0; i < 3; ++i)
    for (int j = i + 1; j < 3; ++j)
      if (2 * std::abs(I(i, j)) > d(3 - i - j) + slop)
        return out.str() + ": a product of inertia exceeds half a moment (no rigid body has such an inertia)";
  return "";
}

}  // namespace

std::string describeNonRigidInertia(const NodeInertia& n) {
  if (const std::string why = describeInvalidMatrix(n.inertiaAboutNode, "the node"); !why.empty()) return why;
  // About the centroid: I_C = I_N - m (|c|^2 1 - c c^T).
  const Eigen::Vector3d& c = n.centroid;
  const Eigen::Matrix3d central =
      n.inertiaAboutNode - n.mass * (c.squaredNorm() * Eigen::Matrix3d::Identity() - c * c.transpose());
  return describeInvalidMatrix(central, "the centroid");
}

}  // namespace flexmech
