#include "flexmech/bodies/FlexibleBeam.h"

#include <stdexcept>

namespace flexmech {

const NodeLink& FlexibleBeam::getNodeLink(int node) const {
  if (node < 0 || node >= static_cast<int>(links_.size()))
    throw std::out_of_range(describe() + ": node " + std::to_string(node) + " does not exist (nodes 0.." +
                            std::to_string(static_cast<int>(links_.size()) - 1) + ")");
  return links_[node];
}

const NodeLink& FlexibleBeam::checkedLink(int node, int dof) const {
  const NodeLink& l = getNodeLink(node);
  if (dof < 0 || dof >= kDofsPerNode)
    throw std::out_of_range(describe() + ": dof must be 0..5 (got " + std::to_string(dof) + ")");
  return l;
}

bool FlexibleBeam::carries(int node, int dof) const { return checkedLink(node, dof).carries(dof); }

double FlexibleBeam::getNodeDisplacement(const SimTK::State& s, int node, int dof) const {
  return checkedLink(node, dof).getQ(s, dof);
}

double FlexibleBeam::getNodeVelocity(const SimTK::State& s, int node, int dof) const {
  return checkedLink(node, dof).getU(s, dof);
}

Eigen::MatrixXd FlexibleBeam::getNodeDisplacements(const SimTK::State& s) const {
  Eigen::MatrixXd q = Eigen::MatrixXd::Zero(static_cast<Eigen::Index>(links_.size()), kDofsPerNode);
  for (size_t i = 0; i < links_.size(); ++i)
    for (int dof = 0; dof < kDofsPerNode; ++dof) q(static_cast<Eigen::Index>(i), dof) = links_[i].getQ(s, dof);
  return q;
}

namespace {
// The single coordinate behind (node, dof), or a message saying why there is none.
const NodeLink& ownCoordinate(const NodeLink& l, int node, int dof, const std::string& beam, bool modal) {
  if (!l.carries(dof))
    throw std::invalid_argument(beam + ": node " + std::to_string(node) + " does not carry " + dofName(dof));
  if (!l.isSingleCoordinate(dof))
    throw std::invalid_argument(beam + ": " + dofName(dof) + " of node " + std::to_string(node) +
                                (modal ? " of a modal body" : "") +
                                " is a combination of modal coordinates, not one coordinate of its own (a modal "
                                "body's deflection is set through its modal blocks)");
  return l;
}
}  // namespace

void FlexibleBeam::setNodeDisplacement(SimTK::State& s, int node, int dof, double value) const {
  const NodeLink& l = ownCoordinate(checkedLink(node, dof), node, dof, describe(), isModal());
  l.body.setOneQ(s, SimTK::MobilizerQIndex(l.mobility[dof]), l.sign[dof] * value);
}

void FlexibleBeam::setNodeVelocity(SimTK::State& s, int node, int dof, double value) const {
  const NodeLink& l = ownCoordinate(checkedLink(node, dof), node, dof, describe(), isModal());
  l.body.setOneU(s, SimTK::MobilizerUIndex(l.mobility[dof]), l.sign[dof] * value);
}

void FlexibleBeam::addInNodeForce(const SimTK::State& s, int node, int dof, double force,
                                  SimTK::Vector& mobilityForces) const {
  checkedLink(node, dof).addForce(s, dof, force, mobilityForces);
}

}  // namespace flexmech
