#pragma once
/** @file
The deformed centreline of a flexible rod as a function of the material station s,
for constraints that act at a station which moves along the rod (SlidingJoint.h).
Pure Eigen, no Simbody.

Fields (rod frame F: x along the undeformed rod, y in the mechanism plane, z
normal to it; Dofs.h names u = Ux, v = Uy, w = Uz, beta = Ry, gamma = Rz):

    f(s) = sum_k N_k(s) q_k,   f in {u, v, w, beta}

with q_k the node displacements and N_k the element's static-unit-displacement
shape functions (ShapeFunctions.h, the paper's Eqs. (8), (24), (26)): linear for
u, cubic Timoshenko for v (with gamma) and w (with beta). Every field is linear
in the node values, so the result is a short list of coefficients per node dof:
value, d/ds and d^2/ds^2 (the second derivative is what the acceleration-level
constraint needs).

Smoothing across nodes. The element interpolation is C0 at a node: v'(s) jumps by
the difference of the two elements' shear strains and v''(s) by the jump of the
bending moment, so a constraint that follows a moving station sees its velocity
error jump when the station crosses a node (the integrator then rejects steps).
With smoothing half-width delta > 0, inside [x_n - delta, x_n + delta] around
every interior node n the field is the blend

    f = (1 - w) f_left + w f_right,     w = 10 t^3 - 15 t^4 + 6 t^5,
    t = (s - x_n + delta) / (2 delta),

of the two neighbouring elements' polynomials (each extended past the node;
they agree at the node). w', w'' vanish at the window's edges, so the blended
field is C2 in s everywhere. Outside the windows it is the plain element
interpolation. delta is given as a fraction of the shorter neighbouring element
(at most 0.5); 0 gives the plain C0 interpolation.
*/
#include <Eigen/Core>
#include <vector>

#include "flexmech/element/BeamProperties.h"
#include "flexmech/element/Dofs.h"

namespace flexmech {

/// One term of a field: coefficient of node `node`'s dof `dof` (Dofs.h index).
struct CenterlineTerm {
  int node = 0;
  int dof = 0;
  double n = 0;    ///< value coefficient
  double ds = 0;   ///< d/ds coefficient [1/m]
  double dss = 0;  ///< d^2/ds^2 coefficient [1/m^2]
};

/// The fields u, v, w, beta at one station, as terms over node dofs.
struct CenterlineSample {
  enum Field { U = 0, V = 1, W = 2, Beta = 3 };
  std::vector<CenterlineTerm> terms[4];
  int element = 0;  ///< element that contains s (the left one inside a window)
};

class RodCenterline {
 public:
  RodCenterline() = default;
  /// stations strictly increasing; one BeamProperties per element;
  /// smoothing in [0, 0.5]. Throws std::invalid_argument otherwise.
  RodCenterline(std::vector<double> stations, std::vector<BeamProperties> elements, double smoothing = 0);

  int getNumNodes() const { return static_cast<int>(stations_.size()); }
  double getLength() const { return stations_.back() - stations_.front(); }
  const std::vector<double>& getStations() const { return stations_; }
  double getSmoothing() const { return smoothing_; }

  /// Terms at station s (clamped to the rod's ends).
  CenterlineSample sample(double s) const;

  /// Evaluate a sample's field against nodal values q(node, dof) (6 per node).
  static double value(const std::vector<CenterlineTerm>& terms, const Eigen::MatrixXd& q, int order);

 private:
  // Adds element e's polynomial at s times the weight W(s) (with W', W'').
  void addElement(int e, double s, double W, double dW, double ddW, CenterlineSample& out) const;
  std::vector<double> stations_;
  std::vector<BeamProperties> elements_;
  double smoothing_ = 0;
};

}  // namespace flexmech
