#pragma once
/** @file
The translating/rotating joint of the quick-return mechanism (paper Eqs. (30)-(33)):
a Constraint::Custom keeping a point P of one body (the crank pin J) on the
deformed centreline of a FlexibleRod, at the material station s where the two
meet; s moves along the rod and may cross element boundaries.

Formulation (rod frame F of FlexibleRod.h, centreline fields of RodCenterline.h)
------------------------------------------------------------------------------
Let X = (X, Y, Z) be P's position relative to A expressed in F, and n = (n_x,
n_y, n_z) the pin body's axis (the crank axis) expressed in F. The station s is
defined implicitly by matching the axial position,

    g(s) = s + u(s) - X = 0        (solved by Newton; 1 + u' > 0),

i.e. the joint slides freely along F_x: the paper's u~_{n+1} of Eq. (30) "is not
constrained by the joint". The position errors are

    e1 = v(s) - Y                  (Eq. (31): in-plane transverse)
    e2 = w(s) - Z                  (Eq. (32): out-of-plane transverse)
    e3 = beta(s) - n_x             (Eq. (33), optional: the rod's slope beta follows
                                    the crank's tilt about F_y; small-angle form)

Velocity errors (exact time derivatives; every u-, v-, w-, beta-field f is linear
in the node values q, f_s = df/ds, fdot_s = sum N_k' qdot_k):

    sdot  = (Xdot - u(qdot)) / (1 + u_s)
    e1dot = v_s sdot + v(qdot) - Ydot,     Xdot = R_AF^T (pdot - odot - w_F x d)
    e3dot = beta_s sdot + beta(qdot) - n_x dot,  ndot = R_AF^T ((w_C - w_F) x z_C)

and acceleration errors (d = P - A in the ancestor frame, z_C the pin axis):

    Xddot = R_AF^T (dddot - alpha_F x d - 2 w_F x ddot + w_F x (w_F x d))
    sddot = (Xddot - u(qddot) - u_ss sdot^2 - 2 udot_s sdot) / (1 + u_s)
    e1ddot = v_ss sdot^2 + 2 vdot_s sdot + v_s sddot + v(qddot) - Yddot
    nddot = R_AF^T (zddot - alpha_F x z - 2 w_F x zdot + w_F x (w_F x z))

There is no explicit time dependence. The constraint forces are G^T lambda with
G = d(edot)/d(speeds): a force R_AF c at P on the pin body and its opposite on
the rod frame at the same point, with c = sum_i lambda_i c_i,
c_1 = (v_s/(1+u_s), -1, 0), c_2 = (w_s/(1+u_s), 0, -1), c_3 = (beta_s/(1+u_s), 0, 0),
the moment -+ lambda_3 (z_C x x_F) on pin body / rod frame, and q-forces
lambda_i (N^f_k - f_s/(1+u_s) N^u_k) on the node coordinates.

Crossing nodes. With the plain C0 interpolation the slopes v_s, w_s, beta_s and
the second derivatives jump at a node, so the velocity and acceleration errors
jump as s crosses it. The centreline is therefore smoothed over a window of
+-smoothing x (shorter neighbouring element) around every interior node
(RodCenterline.h; default 0.25, 0 switches it off); the position errors then
are C2 in s. Measured (test_SlidingJoint, RK-Merson, accuracy 1e-5, constraint
tolerance 1e-8, l_c = 0.1 l_g, 4 elements with a node at l_g, 2 revolutions,
4 crossings): error-test failures 767 smoothed / 729 plain, i.e. 1.04 / 0.96
per report interval while the station is within 5 mm of the node against
0.95 / 0.91 elsewhere; projections 0 / 5; largest residual 5.8e-11 / 2.9e-9.
Crossing a node thus costs no measurable step rejections either way (the
step size is set by the rod's stiffest modes); the smoothing keeps the
integrator from having to project at crossings and keeps the residual two
orders lower, so it stays on by default.

Mesh note. With Eq. (33) the joint clamps the rod out of plane (w = beta = 0)
at a station inside an element, which one cubic cannot follow as the exact
solution does (the spans decouple): the first out-of-plane mode with the crank
held still came out 4.7 % stiff at 16 elements, and exact to 0.1 % with a node
at the joint (test_QuickReturnMechanism). The in-plane support (v only) shows
no such effect (0.004 % mid-element).

Constrained bodies: the rod's root body (frame F) and the pin body, plus every
coordinate the rod's node dofs read (node bodies, or a modal rod's carriers:
NodeLink.h), since s can reach any element. Node-body coordinates are read as
constrained mobilizers; modal carriers as constrained bodies (a carrier on
Ground along a Ground axis: that coordinate of its origin; a Slider carrier on
the rocker: its origin's offset from the rocker's along the slider axis, and a
force on the coordinate as equal and opposite body forces). Simbody converts
each constrained mobilizer's forces and reads its coordinates through
per-mobilizer look-ups in every column of the constraint matrix; the body form
avoids that. The per-configuration work (the station, and each centreline
field as a row over the coordinates) is computed once per Position stage, so
the velocity- and acceleration-level calls are dot products (measured gain:
validation/reports/work_precision/bench_step_lean.md).

Pin on a modal shaft's station (the second constructor). A modal shaft has no
body at its nodes (FlexibleShaft.h); the pin's frame C then moves with the
node's dofs (V, W, phi, B, Gamma), fixed in the node frame by R_BC, and the
joint reads and forces the shaft's coordinates directly (Ground is the second
constrained body, so the ancestor frame is Ground). That saves the station
body and its six slaving equations: Simbody's constrained dynamics costs about
one O(n) pass per constraint equation. The crank then has no body of its own;
QuickReturnMechanism.h puts its inertia on the shaft.
*/
#include "flexmech/SimbodyHeaders.h"
#include "flexmech/bodies/FlexibleRod.h"
#include "flexmech/bodies/RodCenterline.h"
#include "flexmech/bodies/FlexibleShaft.h"

namespace flexmech {

struct SlidingJointState {
  double station = 0;      ///< s [m]
  double stationRate = 0;  ///< sdot [m/s] (needs Stage::Velocity)
  SimTK::Vec3 pinInRod;    ///< X, Y, Z [m]
  SimTK::Vec3 errors;      ///< e1, e2, e3 (e3 = 0 when not used)
};

class SlidingJoint : public SimTK::Constraint::Custom {
 public:
  SlidingJoint() = default;
  /// pinStation: P in the pin body's frame; pinAxis: the crank axis in the pin body's
  /// frame (unit; used only by the rotational condition). Throws std::invalid_argument
  /// for a rod without a Pin/Weld root or a bad smoothing.
  SlidingJoint(SimTK::SimbodyMatterSubsystem& matter, const FlexibleRod& rod, const SimTK::MobilizedBody& pinBody,
               const SimTK::Vec3& pinStation, const SimTK::Vec3& pinAxis, bool rotationalCondition = true,
               double smoothing = 0.25);

  /// The pin on node `node` of a modal shaft, C at R_BC in the node frame.
  SlidingJoint(SimTK::SimbodyMatterSubsystem& matter, const FlexibleRod& rod, const FlexibleShaft& shaft, int node,
               const SimTK::Rotation& R_BC, const SimTK::Vec3& pinStation, const SimTK::Vec3& pinAxis,
               bool rotationalCondition = true, double smoothing = 0.25);

  bool hasRotationalCondition() const;
  /// X_GC: the pin body's frame, or the modal station's crank frame (Stage::Position).
  SimTK::Transform calcPinFrame(const SimTK::State& state) const;
  /// Velocity of the pin point P in Ground (Stage::Velocity).
  SimTK::Vec3 calcPinVelocity(const SimTK::State& state) const;
  const RodCenterline& getCenterline() const;
  /// Station, rate, pin position in F and the position errors (Stage::Position; the
  /// rate needs Stage::Velocity and is 0 before).
  SlidingJointState calcState(const SimTK::State& state) const;
  /// Force [N] the joint applies to the pin body at P and to the rod, in Ground
  /// (Stage::Acceleration). Equal and opposite; returned is the one on the rod.
  SimTK::Vec3 calcForceOnRod(const SimTK::State& state) const;

 private:
  class Impl;
  const Impl& getImpl() const;
};

}  // namespace flexmech
