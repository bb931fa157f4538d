#pragma once
/** @file
Degree-of-freedom conventions of the element layer.

Every beam node carries up to six small displacements, measured in the beam's
local frame B whose x axis runs along the undeformed centreline:

    index  name  meaning                          paper's shaft  paper's rod
    0      Ux    axial displacement               (not carried)  u
    1      Uy    lateral displacement along y     V              v
    2      Uz    lateral displacement along z     W              w
    3      Rx    torsion angle about x            alpha          (not carried)
    4      Ry    small rotation about y           B              beta
    5      Rz    small rotation about z           Gamma          gamma

Signs follow the right-hand rule, so that for a slender (Euler-Bernoulli) beam
Rz = dUy/dx and Ry = -dUz/dx, exactly as the paper's shear strains
(V' - Gamma) and (W' + B) of Eq. (5) and (v' - gamma), (w' + beta) of Eq. (23).

A two-node element's 12 coordinates are node 1's six followed by node 2's six.
The paper orders the shaft element as Eq. (7), [V W B Gamma alpha] per node,
and the rod element as Eq. (25), [u v w beta gamma] per node; kPaperShaftOrder
and kPaperRodOrder give those orders so that a 12x12 matrix can be reduced to the
paper's 10x10 by selectElementDofs().
*/
#include <Eigen/Core>
#include <array>
#include <string>
#include <vector>

namespace flexmech {

// Eigen-style names on purpose: plain Vector/Matrix would be ambiguous with
// SimTK::Vector/Matrix for a user with both using-directives.
using VectorXd = Eigen::VectorXd;
using MatrixXd = Eigen::MatrixXd;
using Matrix12 = Eigen::Matrix<double, 12, 12>;
using Matrix6 = Eigen::Matrix<double, 6, 6>;

namespace detail {
// Simbody users write `using namespace SimTK;` at global scope. SimTKcommon then
// makes its unconstrained `template<class L, class R> bool operator!=(const L&, const R&)`
// (common.h) visible from everywhere, and GCC resolves the `SizeAtCompileTime != 2`
// in the declarations of Eigen's PlainObjectBase (a constant expression) where a
// matrix class is first instantiated: the template beats the built-in comparison of
// an enum with int, is not constexpr, and the user sees an error deep in Eigen.
// A class template is instantiated once per translation unit, so instantiating here,
// before any user code, every Eigen matrix type that flexmech's API takes or returns
// makes that API usable under the directive (test_PublicApiUnderUsingNamespaceSimTK).
// A new Eigen type in a public signature belongs in this list. Eigen types a user
// introduces after the directive are still subject to the clash.
template <class... T>
constexpr bool allComplete = ((sizeof(T) > 0) && ...);
static_assert(allComplete<Eigen::VectorXd, Eigen::MatrixXd, Eigen::RowVectorXd, Eigen::VectorXcd, Eigen::MatrixXcd,
                          Eigen::Vector2d, Eigen::Matrix2d, Eigen::Vector3d, Eigen::Matrix3d,
                          Eigen::Matrix<double, 6, 1>, Matrix6, Eigen::Matrix<double, 12, 1>, Matrix12>,
              "instantiates the Eigen types of flexmech's API before any using-directive");
}  // namespace detail

enum Dof : int { Ux = 0, Uy = 1, Uz = 2, Rx = 3, Ry = 4, Rz = 5 };
constexpr int kDofsPerNode = 6;

/// Name of a dof as used in messages and CSV headers ("ux", "uy", ...).
std::string dofName(int dof);

/// Per-node dof order of the paper's shaft element, Eq. (7): V, W, B, Gamma, alpha.
inline const std::vector<int> kPaperShaftOrder{Uy, Uz, Ry, Rz, Rx};
/// Per-node dof order of the paper's rod element, Eq. (25): u, v, w, beta, gamma.
inline const std::vector<int> kPaperRodOrder{Ux, Uy, Uz, Ry, Rz};
/// All six, in the element layer's own order.
inline const std::vector<int> kAllDofs{Ux, Uy, Uz, Rx, Ry, Rz};

/// Reduce a 12x12 two-node element matrix to the listed per-node dofs (in that
/// order), node 1 first: the result is (2n)x(2n) for n listed dofs.
MatrixXd selectElementDofs(const Matrix12& full, const std::vector<int>& perNodeOrder);

}  // namespace flexmech
