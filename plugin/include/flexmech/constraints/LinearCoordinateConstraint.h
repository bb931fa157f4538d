#pragma once
/** @file
Holonomic constraints that are linear in mobilizer coordinates,

    e_i = sum_j a_ij q_j = 0,     e._i = sum_j a_ij q._j,     e.._i = sum_j a_ij q.._j,

exact at every level (no linearization, no explicit time). Every coordinate must
belong to a mobilizer with qdot = u (all of flexmech's), so that G = A and the
constraint forces are the generalized forces A^T lambda on those coordinates.
Used to slave a modal shaft's station body to its modal coordinates
(FlexibleShaft.h).
*/
#include <vector>

#include "flexmech/SimbodyHeaders.h"

namespace flexmech {

class LinearCoordinateConstraint : public SimTK::Constraint::Custom {
 public:
  struct Term {
    SimTK::MobilizedBody body;  ///< the mobilizer owning the coordinate
    int q = 0;                  ///< index of the coordinate within the mobilizer
    double a = 0;               ///< coefficient a_ij
  };
  LinearCoordinateConstraint() = default;
  /// One list of terms per equation. Throws std::invalid_argument for no
  /// equations or a term on a mobilizer with qdot != u.
  LinearCoordinateConstraint(SimTK::SimbodyMatterSubsystem& matter, const std::vector<std::vector<Term>>& equations);

 private:
  class Impl;
};

}  // namespace flexmech
