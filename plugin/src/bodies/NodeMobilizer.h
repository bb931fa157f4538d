#pragma once
// The node bodies' mobilizer (private to the library): a Bushing with some of
// its six coordinates held at zero, written out as a MobilizedBody::Custom.
//
// Bushing kinematics (Simbody's MobilizedBody::Bushing, body-fixed X-Y-Z):
//     R_FM = Rx(a0) Ry(a1) Rz(a2),    p_FM = (t0, t1, t2) in F,   qdot = u.
// A node carries a subset of (a0 a1 a2 t0 t1 t2) (lateral-torsion: a0 a1 a2 t0 t1; the
// rod: a0 a1 t0 t1 t2; lateral-only: a0 a1 t0 t1); the others are zero. The
// carried coordinates keep the Bushing's order, so q has the same meaning as
// with the FunctionBased mobilizer this replaces (identity functions of the
// carried coordinates, constant zero for the rest), and the same dynamics.
//
// Velocity V_FM = H u (in F) with the columns of H
//     a0: (x, 0)   a1: (y1, 0)   a2: (z2, 0)   t_k: (0, e_k)
//     x = F_x,  y1 = Rx(a0) y,  z2 = Rx(a0) Ry(a1) z = R_FM z,
// and their time derivatives (H dot)
//     y1' = (x a0') x y1,   z2' = (x a0' + y1 a1') x z2,   the rest 0.
// Why: FunctionBased evaluates generic Functions and their derivatives and
// forms H and H dot numerically on every realization; for the node chain that
// was about a third of one evaluation of the coupled scene.
#include <array>

#include "flexmech/SimbodyHeaders.h"

namespace flexmech::detail {

/// carried[k]: Bushing coordinate k (a0 a1 a2 t0 t1 t2) is a coordinate of the node.
SimTK::MobilizedBody makeNodeMobilizer(SimTK::MobilizedBody& parent, const SimTK::Transform& X_PF,
                                       const SimTK::Body& body, const SimTK::Transform& X_BM,
                                       const std::array<bool, 6>& carried);

}  // namespace flexmech::detail
