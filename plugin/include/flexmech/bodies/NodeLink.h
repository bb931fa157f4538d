#pragma once
/** @file
The map from a beam node's physical dofs (Dofs.h: Ux Uy Uz Rx Ry Rz, i.e. the
paper's u V W phi B Gamma) to Simbody coordinates. Shared by the shafts and the
rod, their elastic forces and every force or constraint that acts on nodes.

Two representations of a flexible beam (FlexibleShaft.h, FlexibleRod.h) use it:

  node bodies  the dof is one coordinate of the node's own mobilizer,
                   d = sign[d] * q[mobility[d]]      (mobility[d] = -1: none);
  modal        the dof is a combination of modal coordinates, each the q of a
               mobility of a carrier body (ModalCarriers.h), plus at most one
               coordinate of a reference body (a modal shaft's spin):
                   d = sign[d] * q_body[mobility[d]] + sum_k c_k q_k.

All flexmech mobilizers have qdot = u, so the same map serves speeds, and a
generalized force f on dof d enters the mobility forces as sign[d] f on the
body's mobility and c_k f on each carrier: the map is linear, its transpose
carries forces.

NodeLink's own getQ/getU/addForce go through MobilizedBody's per-coordinate
accessors, which look the mobilizer up in the State on every call. Force elements
evaluated at every integrator stage use NodeLinkSet instead: the links resolved
once per State into flat q and u indices (ResolvedNodeLink), so each evaluation
is a few multiply-adds on State::getQ()/getU() and on the mobility forces.
*/
#include <array>
#include <vector>

#include "flexmech/SimbodyHeaders.h"

namespace flexmech {

/// One modal coordinate's share of a node dof: dof += coefficient * q, q the
/// mobility `mobility` of a carrier body (ModalCarriers.h).
struct ModalTerm {
  SimTK::MobilizedBody carrier;
  int mobility = 0;
  double coefficient = 0;
  /// The carrier moves on Ground along Ground's axis `mobility` from Ground's
  /// origin (q = that coordinate of its origin), so a constraint can read q, its
  /// rates and its force from the body's kinematics instead of its mobilizer.
  bool alongGroundAxis = false;
};

struct NodeLink {
  SimTK::MobilizedBody body;  ///< the node body, or a modal shaft's reference body
  int mobility[6] = {-1, -1, -1, -1, -1, -1};
  double sign[6] = {1, 1, 1, 1, 1, 1};
  std::vector<ModalTerm> modal[6];  ///< empty for node bodies

  bool isModal() const {
    for (const auto& terms : modal)
      if (!terms.empty()) return true;
    return false;
  }
  bool carries(int dof) const { return mobility[dof] >= 0 || !modal[dof].empty(); }
  /// The dof is exactly one coordinate of `body` (so it can be set or prescribed alone).
  bool isSingleCoordinate(int dof) const { return mobility[dof] >= 0 && modal[dof].empty(); }
  /// Displacement of dof (0 if not carried). Stage::Position not needed: reads q.
  double getQ(const SimTK::State& s, int dof) const {
    double v = mobility[dof] >= 0 ? sign[dof] * body.getOneQ(s, SimTK::MobilizerQIndex(mobility[dof])) : 0.0;
    for (const ModalTerm& t : modal[dof]) v += t.coefficient * t.carrier.getOneQ(s, SimTK::MobilizerQIndex(t.mobility));
    return v;
  }
  double getU(const SimTK::State& s, int dof) const {
    double v = mobility[dof] >= 0 ? sign[dof] * body.getOneU(s, SimTK::MobilizerUIndex(mobility[dof])) : 0.0;
    for (const ModalTerm& t : modal[dof]) v += t.coefficient * t.carrier.getOneU(s, SimTK::MobilizerUIndex(t.mobility));
    return v;
  }
  /// Adds generalized force f conjugate to dof (ignored if not carried).
  void addForce(const SimTK::State& s, int dof, double f, SimTK::Vector& mobilityForces) const {
    if (mobility[dof] >= 0)
      body.applyOneMobilityForce(s, SimTK::MobilizerUIndex(mobility[dof]), sign[dof] * f, mobilityForces);
    for (const ModalTerm& t : modal[dof])
      t.carrier.applyOneMobilityForce(s, SimTK::MobilizerUIndex(t.mobility), t.coefficient * f, mobilityForces);
  }
};

/// One coordinate of a resolved link: dof += c * q[q], its rate c * u[u], and a
/// force f on the dof adds c * f to mobilityForces[u]. Flat State indices.
struct ResolvedCoordinate {
  SimTK::QIndex q;
  SimTK::UIndex u;
  double c = 0;
};

/// A NodeLink resolved against a State's coordinate layout (Stage::Model fixes it).
class ResolvedNodeLink {
 public:
  ResolvedNodeLink() = default;
  ResolvedNodeLink(const NodeLink& link, const SimTK::State& s);
  double getQ(const SimTK::Vector& q, int dof) const {
    double v = 0;
    for (const ResolvedCoordinate& c : dofs_[dof]) v += c.c * q[c.q];
    return v;
  }
  double getU(const SimTK::Vector& u, int dof) const {
    double v = 0;
    for (const ResolvedCoordinate& c : dofs_[dof]) v += c.c * u[c.u];
    return v;
  }
  void addForce(int dof, double f, SimTK::Vector& mobilityForces) const {
    for (const ResolvedCoordinate& c : dofs_[dof]) mobilityForces[c.u] += c.c * f;
  }
  const std::vector<ResolvedCoordinate>& getCoordinates(int dof) const { return dofs_[dof]; }

 private:
  std::array<std::vector<ResolvedCoordinate>, 6> dofs_;
};

/// The node links one force element reads, with their resolved form kept in
/// each State (a lazy cache entry of the matter subsystem, allocated by
/// allocate() from the element's realizeTopology and filled on first use after
/// Stage::Instance). Two States, or two threads, never share a resolution.
class NodeLinkSet {
 public:
  NodeLinkSet() = default;
  explicit NodeLinkSet(std::vector<NodeLink> links);
  /// Call from realizeTopology of the element that owns the set.
  void allocate(SimTK::State& s) const;
  /// The resolved links, in the order given (State realized through Stage::Instance).
  const std::vector<ResolvedNodeLink>& resolve(const SimTK::State& s) const;
  const NodeLink& operator[](size_t i) const { return links_[i]; }
  size_t size() const { return links_.size(); }

 private:
  std::vector<NodeLink> links_;
  SimTK::MobilizedBody anchor_;  // any body of the links: the way to their matter subsystem
  // Set once by realizeTopology: an index into every State's cache, not State data.
  mutable SimTK::CacheEntryIndex cache_;
};

}  // namespace flexmech
