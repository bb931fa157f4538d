#pragma once
/** @file
What a force element tells the modal analysis about itself: its stiffness and
damping matrices, linearized about the steady-spin reference, on a list of
generalized coordinates of Simbody mobilizers.

A coordinate is named by the mobilized body, the index of the mobility within
its mobilizer, and the sign that maps the Simbody coordinate q onto the
physical (element-layer) dof: physical = sign * q. The matrices are expressed
in the physical dofs; a consumer working in Simbody coordinates uses
S K S with S = diag(sign).

Every mobilizer that flexmech creates has qdot = u, so one list names both a
coordinate and a speed.

    generalized force on the listed physical dofs  f = -K x - C x.
*/
#include <Eigen/Core>
#include <vector>

#include "flexmech/SimbodyHeaders.h"
#include "flexmech/element/Dofs.h"  // instantiates the Eigen types before a user's using-directive

namespace flexmech {

struct MobilityRef {
  SimTK::MobilizedBodyIndex body;  ///< the mobilized body owning the coordinate
  int mobility = 0;                ///< index of the mobility within its mobilizer
  double sign = 1;                 ///< physical dof = sign * q
};

struct LinearForceMatrices {
  std::vector<MobilityRef> dofs;
  Eigen::MatrixXd K;  ///< [N/m, N, N m] on the physical dofs
  Eigen::MatrixXd C;  ///< [N s/m, N s, N m s] on the physical dofs
};

}  // namespace flexmech
