// Independent analytic beam solutions -- see ExactBeam.h for equations and conventions.
#include "flexmech_analytic/ExactBeam.h"

#include <Eigen/LU>
#include <algorithm>
#include <cmath>
#include <iterator>
#include <limits>
#include <map>
#include <stdexcept>
#include <string>
#include <unsupported/Eigen/MatrixFunctions>

namespace flexmech {
namespace analytic {
namespace {

constexpr double kPi = 3.14159265358979323846;

// Largest admissible "wave measure" mu of one sub-member (see subdivision()). With
// mu <= 1 the clamped-clamped bound of the header gives omega^2 / omega_cc^2 <= 0.13,
// so J0 = 0 with a wide margin, and the balanced system matrix has norm O(1), so its
// exponential is accurate to rounding.
constexpr double kMaxWaveMeasure = 1.0;

// Bisection on the eigenvalue count stops at this relative bracket width.
constexpr double kRelTol = 1e-14;

void require(bool ok, const std::string& what) {
  if (!ok) throw std::invalid_argument("flexmech::analytic: " + what);
}

void validateBeam(const UniformBeam& b) {
  require(b.length > 0 && std::isfinite(b.length), "length must be positive and finite");
  require(b.EI > 0 && std::isfinite(b.EI), "EI must be positive and finite");
  require(b.kGA > 0, "kGA must be positive (infinity = shear-rigid)");  // also rejects NaN
  require(b.rhoA > 0 && std::isfinite(b.rhoA), "rhoA must be positive and finite");
  require(b.rhoI >= 0 && std::isfinite(b.rhoI), "rhoI must be non-negative and finite");
}

// Inverse length scale of the fastest-varying part of the solution at omega: the
// largest of the Euler-Bernoulli wavenumber beta = (rhoA omega^2/EI)^(1/4), the shear
// wavenumber omega/c_s = omega sqrt(rhoA/kGA) and the rotary wavenumber
// omega sqrt(rhoI/EI). A sub-member of length h is "short" when h * this <= 1.
double waveMeasure(const UniformBeam& b, double omega) {
  const double w2 = omega * omega;
  const double beta = std::sqrt(std::sqrt(b.rhoA * w2 / b.EI));
  const double shear = std::isinf(b.kGA) ? 0.0 : omega * std::sqrt(b.rhoA / b.kGA);
  const double rotary = omega * std::sqrt(b.rhoI / b.EI);
  return std::max(beta, std::max(shear, rotary));
}

// Number of equal sub-members for a segment of length len at omega.
int subdivision(const UniformBeam& b, double omega, double len) {
  const double n = std::ceil(len * waveMeasure(b, omega) / kMaxWaveMeasure);
  if (!(n < 1e7)) throw std::runtime_error("flexmech::analytic: frequency too high for subdivision");
  return std::max(1, static_cast<int>(n));
}

// Field transfer matrix of a sub-member of length h in the non-dimensional state
//   g = (w/Lref, psi, M Lref/EI, Q Lref^2/EI),
// g(h) = T g(0). Computed as exp() of the system matrix written in element-balanced
// variables z = (w/h, psi, M h/EI, p Q h^2/EI) over the unit interval:
//   dz0 = z1 + (sigma/p) z3           sigma = EI/(kGA h^2)
//   dz1 = z2
//   dz2 = -rhoHat z1 - z3/p            rhoHat = rhoI omega^2 h^2/EI
//   dz3 = -p mHat z0                   mHat  = rhoA omega^2 h^4/EI
// A diagonal similarity cannot change the products around the cycles of the matrix
// graph (sigma*mHat, rhoHat, mHat); p = max(1, sigma) moves the possibly huge shear
// compliance of a short member into the cycle product sigma*mHat = (omega h/c_s)^2,
// so with a short member every entry is <= 1 and expm is accurate to rounding.
Eigen::Matrix4d memberTransfer(const UniformBeam& b, double omega, double h, double Lref) {
  const double w2 = omega * omega;
  const double sigma = std::isinf(b.kGA) ? 0.0 : b.EI / (b.kGA * h * h);
  const double rhoHat = b.rhoI * w2 * h * h / b.EI;
  const double mHat = b.rhoA * w2 * h * h * h * h / b.EI;
  const double p = std::max(1.0, sigma);

  Eigen::Matrix4d A = Eigen::Matrix4d::Zero();
  A(0, 1) = 1.0;
  A(0, 3) = sigma / p;
  A(1, 2) = 1.0;
  A(2, 1) = -rhoHat;
  A(2, 3) = -1.0 / p;
  A(3, 0) = -p * mHat;
  const Eigen::Matrix4d Tz = A.exp();

  // z = diag(e) g  =>  T_g = diag(e)^-1 Tz diag(e)
  const double r = h / Lref;
  const Eigen::Vector4d e(1.0 / r, 1.0, r, p * r * r);
  Eigen::Matrix4d Tg;
  for (int i = 0; i < 4; ++i)
    for (int j = 0; j < 4; ++j) Tg(i, j) = Tz(i, j) * e(j) / e(i);
  return Tg;
}

// Exact dynamic stiffness of a sub-member in the non-dimensional variables of g:
//   (-Q0 Lref^2/EI, -M0 Lref/EI, Q1 Lref^2/EI, M1 Lref/EI) = K (w0/Lref, psi0, w1/Lref, psi1)
// Force components are ordered conjugate to the displacements (Q <-> w, M <-> psi);
// every pair carries the same work factor EI/Lref, so K is symmetric in these units.
// From the transfer matrix with d = (w, psi), f = (Q, M):
//   d1 = Tdd d0 + Tdf f0,  f1 = Tfd d0 + Tff f0
//   => f0 = Tdf^-1 (d1 - Tdd d0),  end forces F0 = -f0, F1 = f1.
// Tdf is invertible because the member is below its first clamped-clamped frequency.
// K is symmetric in exact arithmetic (reciprocity); we symmetrise the rounding.
Eigen::Matrix4d memberDynamicStiffness(const UniformBeam& b, double omega, double h, double Lref) {
  const Eigen::Matrix4d T = memberTransfer(b, omega, h, Lref);
  const int d[2] = {0, 1};  // w, psi
  const int f[2] = {3, 2};  // Q, M (conjugate order)
  Eigen::Matrix2d Tdd, Tdf, Tfd, Tff;
  for (int i = 0; i < 2; ++i)
    for (int j = 0; j < 2; ++j) {
      Tdd(i, j) = T(d[i], d[j]);
      Tdf(i, j) = T(d[i], f[j]);
      Tfd(i, j) = T(f[i], d[j]);
      Tff(i, j) = T(f[i], f[j]);
    }
  const Eigen::Matrix2d X = Tdf.inverse();
  Eigen::Matrix4d K;
  K.topLeftCorner<2, 2>() = X * Tdd;
  K.topRightCorner<2, 2>() = -X;
  K.bottomLeftCorner<2, 2>() = Tfd - Tff * X * Tdd;
  K.bottomRightCorner<2, 2>() = Tff * X;
  return 0.5 * (K + K.transpose());
}

// Sorted stations 0 = x0 < x1 < ... < xm = L (ends plus interior supports).
std::vector<double> stationsOf(const SupportedBeam& p) {
  const double L = p.beam.length;
  std::vector<double> s = p.simpleSupports;
  for (double x : s) require(x > 0 && x < L, "interior supports must satisfy 0 < x < L");
  std::sort(s.begin(), s.end());
  for (std::size_t i = 1; i < s.size(); ++i) require(s[i] > s[i - 1], "interior supports must be distinct");
  s.insert(s.begin(), 0.0);
  s.push_back(L);
  return s;
}

// Rigid-body modes w = a + b x, psi = b (they carry no strain, also with shear) that
// satisfy all constraints: 2 minus the rank of the constraints on (a, b).
int rigidModeCount(const SupportedBeam& p) {
  if (p.left == EndCondition::Clamped || p.right == EndCondition::Clamped) return 0;
  const int pinnedPoints = (p.left == EndCondition::Pinned ? 1 : 0) + (p.right == EndCondition::Pinned ? 1 : 0) +
                           static_cast<int>(p.simpleSupports.size());
  return std::max(0, 2 - pinnedPoints);
}

// Symmetric banded matrix, upper band stored row-wise: a(r, o) = K(r, r + o).
class BandMatrix {
 public:
  BandMatrix(int n, int halfBandwidth)
      : n_(n), bw_(halfBandwidth), v_(static_cast<std::size_t>(n) * (halfBandwidth + 1), 0.0) {}
  double& at(int r, int o) { return v_[static_cast<std::size_t>(r) * (bw_ + 1) + o]; }
  void add(int i, int j, double x) {
    if (i > j) std::swap(i, j);
    at(i, j - i) += x;
  }
  // Gaussian elimination without pivoting (congruence L D L^T): by Sylvester's law
  // of inertia the number of negative pivots is the number of negative eigenvalues.
  //
  // Rounding. Elimination without pivoting is backward stable as long as entries do
  // not grow: the computed inertia is then exactly that of K + E with
  // |E| ~ eps * G, G the largest entry of any Schur complement formed, so with
  // growth G/G0 = O(1) the count is exact up to an omega-perturbation at the level
  // of rounding of K itself (~1e-13 relative, inherent). Growth comes from a tiny
  // pivot, i.e. omega close to a natural frequency of a LEADING substructure (the
  // beam on one side of a node, clamped or half-clamped there). It is harmless if
  // every later pivot still exceeds its error eps * G (large margin), but together
  // with omega near a frequency of the whole beam it makes the count noisy in a band
  // up to ~1e-9 wide. Such coincidences are not rare: a high Euler-Bernoulli mode is
  // almost exactly periodic, e.g. pinned-pinned mode 10 (beta L = 10 pi) and the
  // pinned-clamped substructure [0, 5L/8] (beta x = 6.25 pi, tan = tanh to 1e-17)
  // share a frequency to rounding. The caller therefore tries other eliminations
  // when the growth is large and the margin is poor.
  // Returns the count; `margin` receives min_k |d_k| / G_k, `growth` G / G0.
  int negativePivots(double& margin, double& growth) {
    double G = 0;
    for (double x : v_) G = std::max(G, std::abs(x));
    const double G0 = G;
    margin = std::numeric_limits<double>::infinity();
    int neg = 0;
    for (int k = 0; k < n_; ++k) {
      double dk = at(k, 0);
      if (dk < 0) ++neg;
      margin = std::min(margin, std::abs(dk) / G);
      if (dk == 0) dk = std::numeric_limits<double>::epsilon() * G;  // exact zero: shows up as growth
      const int last = std::min(bw_, n_ - 1 - k);
      for (int i = 1; i <= last; ++i) {
        const double aki = at(k, i);
        if (aki == 0) continue;
        const double l = aki / dk;
        for (int j = i; j <= last; ++j) {
          double& x = at(k + i, j - i);
          x -= l * at(k, j);
          G = std::max(G, std::abs(x));
        }
      }
    }
    growth = G / G0;
    return neg;
  }

 private:
  int n_, bw_;
  std::vector<double> v_;
};

// Order in which the nodes are eliminated (see countBelow for why there are several).
enum class Elimination { FromLeft, FromRight, FromBothEnds };

// Wittrick-Williams count J(omega) = s{K(omega)} (J0 = 0 by subdivision) on the
// subdivision with `extra` more sub-members per segment than the minimum.
int countOnMesh(const SupportedBeam& p, const std::vector<double>& stations, double omega, int extra, Elimination order,
                double& margin, double& growth) {
  const UniformBeam& b = p.beam;
  const double L = b.length;
  const int nSeg = static_cast<int>(stations.size()) - 1;

  std::vector<int> nElem(nSeg);
  int nNodes = 1;
  for (int s = 0; s < nSeg; ++s) {
    nElem[s] = subdivision(b, omega, stations[s + 1] - stations[s]) + extra;
    nNodes += nElem[s];
  }
  const int last = nNodes - 1;

  // Free DOFs of each node, nodes numbered left to right.
  std::vector<char> wFree(nNodes, 1), psiFree(nNodes, 1);
  wFree[0] = (p.left == EndCondition::Free);
  psiFree[0] = (p.left != EndCondition::Clamped);
  wFree[last] = (p.right == EndCondition::Free);
  psiFree[last] = (p.right != EndCondition::Clamped);
  for (int s = 0, node = 0; s + 1 < nSeg; ++s) {
    node += nElem[s];
    wFree[node] = 0;  // interior simple support: w = 0, psi free
  }

  // Elimination sequence of the nodes.
  std::vector<int> seq(nNodes);
  if (order == Elimination::FromBothEnds && nNodes >= 3) {
    // Both ends inwards, meeting at an interior node m at ~0.382 L (not the middle,
    // so that the two remaining halves of a symmetric beam differ); nodes are
    // interleaved in proportion to their distance from the ends. m goes last.
    const int m = std::min(last - 1, std::max(1, static_cast<int>(std::lround(0.381966 * last))));
    int i = 0, jl = 0, jr = last;
    while (jl < m || jr > m) {
      const bool takeLeft = jr == m || (jl < m && double(jl) / m <= double(last - jr) / (last - m));
      seq[i++] = takeLeft ? jl++ : jr--;
    }
    seq[i] = m;
  } else {
    for (int i = 0; i < nNodes; ++i) seq[i] = (order == Elimination::FromRight) ? last - i : i;
  }
  std::vector<int> wDof(nNodes, -1), psiDof(nNodes, -1);
  int nDof = 0;
  for (int node : seq) {
    if (wFree[node]) wDof[node] = nDof++;
    if (psiFree[node]) psiDof[node] = nDof++;
  }
  margin = std::numeric_limits<double>::infinity();
  growth = 1.0;
  if (nDof == 0) return 0;

  int bandwidth = 0;
  for (int node = 0; node < last; ++node) {
    const int dofs[4] = {wDof[node], psiDof[node], wDof[node + 1], psiDof[node + 1]};
    for (int i : dofs)
      for (int j : dofs)
        if (i >= 0 && j >= 0) bandwidth = std::max(bandwidth, std::abs(i - j));
  }

  BandMatrix K(nDof, bandwidth);
  for (int s = 0, node = 0; s < nSeg; ++s) {
    const double h = (stations[s + 1] - stations[s]) / nElem[s];
    const Eigen::Matrix4d Ke = memberDynamicStiffness(b, omega, h, L);  // identical sub-members
    for (int e = 0; e < nElem[s]; ++e, ++node) {
      const int dofs[4] = {wDof[node], psiDof[node], wDof[node + 1], psiDof[node + 1]};
      for (int i = 0; i < 4; ++i) {
        if (dofs[i] < 0) continue;
        for (int j = i; j < 4; ++j)
          if (dofs[j] >= 0) K.add(dofs[i], dofs[j], Ke(i, j));
      }
    }
  }
  return K.negativePivots(margin, growth);
}

// A count is accepted without trying another elimination if the elimination was
// backward stable (growth <= kGrowthAccept) or every pivot exceeds 1e3 times its
// rounding error (margin > kMarginAccept).
constexpr double kGrowthAccept = 10.0;
constexpr double kMarginAccept = 1e3 * std::numeric_limits<double>::epsilon();
constexpr int kMeshAttempts = 4;

// J(omega), robust: the count is independent of mesh and elimination order in exact
// arithmetic, so when one elimination is unreliable we try others. The substructure
// coincidences that make an elimination unreliable come in three kinds:
//  * exact and mesh-independent: eliminating from x = 0, the leading substructure
//    "all but the last node" of a pinned-free beam is the pinned-clamped beam of the
//    same length, and tan(bL) = tanh(bL) is the frequency equation of both. Reversing
//    the order avoids that one;
//  * exponentially close, in both orders: free-free (cos cosh = 1) and free-clamped
//    (cos cosh = -1) frequencies differ by ~e^{-bL}. Eliminating from both ends
//    towards an interior node avoids substructures that span almost the whole beam;
//  * near-exact coincidences of high modes with substructures ending at a mesh node
//    (see negativePivots()); n+1, n+2, ... sub-members move every interior node.
int countBelow(const SupportedBeam& p, const std::vector<double>& stations, double omega) {
  static const Elimination orders[3] = {Elimination::FromLeft, Elimination::FromBothEnds, Elimination::FromRight};
  int best = 0;
  double bestGrowth = std::numeric_limits<double>::infinity();
  for (int extra = 0; extra < kMeshAttempts; ++extra)
    for (Elimination order : orders) {
      double margin, growth;
      const int c = countOnMesh(p, stations, omega, extra, order, margin, growth);
      if (margin > kMarginAccept || growth <= kGrowthAccept) return c;
      if (growth < bestGrowth) {
        best = c;
        bestGrowth = growth;
      }
    }
  return best;  // all twelve grew: take the most nearly backward-stable one
}

// Bisection on a bracket [a, b] with f(a), f(b) of opposite sign, to full precision.
template <class F>
double bisect(F f, double a, double b) {
  double fa = f(a);
  const double fb = f(b);
  if (fa == 0) return a;
  if (fb == 0) return b;
  if ((fa > 0) == (fb > 0)) throw std::logic_error("flexmech::analytic: bracket without sign change");
  for (int it = 0; it < 300; ++it) {
    const double m = 0.5 * (a + b);
    if (m <= a || m >= b) break;
    const double fm = f(m);
    if (fm == 0) return m;
    if ((fm > 0) == (fa > 0)) {
      a = m;
      fa = fm;
    } else {
      b = m;
    }
  }
  return 0.5 * (a + b);
}

}  // namespace

int countBendingFrequenciesBelow(const SupportedBeam& problem, double omega) {
  validateBeam(problem.beam);
  require(omega >= 0 && std::isfinite(omega), "omega must be non-negative and finite");
  const std::vector<double> st = stationsOf(problem);
  if (omega == 0) return 0;
  return countBelow(problem, st, omega);
}

std::vector<double> calcExactBendingFrequencies(const SupportedBeam& problem, int count) {
  validateBeam(problem.beam);
  require(count >= 0, "count must be non-negative");
  const std::vector<double> st = stationsOf(problem);
  std::vector<double> result;
  if (count == 0) return result;

  const UniformBeam& b = problem.beam;
  const int nRigid = rigidModeCount(problem);

  // Sampled counts. J(0+) = nRigid: rigid modes sit exactly at zero and are counted
  // analytically rather than by evaluating K at a tiny omega (where rounding of the
  // static stiffness could hide -omega^2 m).
  std::map<double, int> J;
  J[0.0] = nRigid;
  auto eval = [&](double w) {
    auto it = J.find(w);
    if (it != J.end()) return it->second;
    const int c = countBelow(problem, st, w);
    J.emplace(w, c);
    return c;
  };

  // Upper bracket: start at the pinned-pinned Euler-Bernoulli fundamental and double.
  const int targetMax = nRigid + count;
  double hi = (kPi / b.length) * (kPi / b.length) * std::sqrt(b.EI / b.rhoA);
  for (int it = 0; eval(hi) < targetMax; ++it) {
    if (it > 2000) throw std::runtime_error("flexmech::analytic: could not bracket frequencies");
    hi *= 2.0;
  }

  for (int k = 1; k <= count; ++k) {
    const int target = nRigid + k;
    // Tightest known bracket: first sample with J >= target and its predecessor
    // (which has J < target by construction, even if rounding made J locally
    // non-monotone within ~1e-15 of a root).
    auto itHi = J.begin();
    while (itHi->second < target) ++itHi;  // exists: the upper bracket
    auto itLo = std::prev(itHi);           // itHi != begin since J(0) = nRigid < target
    double lo = itLo->first, up = itHi->first;
    while (up - lo > kRelTol * up) {
      const double mid = 0.5 * (lo + up);
      if (mid <= lo || mid >= up) break;
      if (eval(mid) >= target)
        up = mid;
      else
        lo = mid;
    }
    result.push_back(0.5 * (lo + up));
  }
  return result;
}

std::vector<double> calcEulerBernoulliFrequencies(EndCondition left, EndCondition right, const UniformBeam& beam,
                                                  int count) {
  require(beam.length > 0 && std::isfinite(beam.length), "length must be positive and finite");
  require(beam.EI > 0 && std::isfinite(beam.EI), "EI must be positive and finite");
  require(beam.rhoA > 0 && std::isfinite(beam.rhoA), "rhoA must be positive and finite");
  require(count >= 0, "count must be non-negative");

  using E = EndCondition;
  auto is = [&](E a, E b) { return (left == a && right == b) || (left == b && right == a); };

  // Frequency equations divided by cosh(lambda) so they stay O(1) for any lambda.
  auto cosCoshMinus1 = [](double l) { return std::cos(l) - 1.0 / std::cosh(l); };    // cos cosh = 1
  auto cosCoshPlus1 = [](double l) { return std::cos(l) + 1.0 / std::cosh(l); };     // cos cosh = -1
  auto tanTanh = [](double l) { return std::sin(l) - std::cos(l) * std::tanh(l); };  // tan = tanh

  const double scale = std::sqrt(beam.EI / beam.rhoA) / (beam.length * beam.length);
  std::vector<double> out;
  for (int n = 1; n <= count; ++n) {
    const double dn = n;
    double lambda;
    if (is(E::Pinned, E::Pinned)) {
      lambda = dn * kPi;
    } else if (is(E::Clamped, E::Clamped) || is(E::Free, E::Free)) {
      lambda = bisect(cosCoshMinus1, dn * kPi, (dn + 1) * kPi);
    } else if (is(E::Clamped, E::Free)) {
      lambda = bisect(cosCoshPlus1, (dn - 1) * kPi, dn * kPi);
    } else {  // pinned-clamped or pinned-free
      lambda = bisect(tanTanh, dn * kPi, (dn + 0.5) * kPi);
    }
    out.push_back(lambda * lambda * scale);
  }
  return out;
}

// Spinning Rayleigh shaft, derivation.
// Two lateral displacements v(x,t), w(x,t) (along y, z), spin Spin about +x (x, y, z
// right-handed). Rayleigh shaft = Euler-Bernoulli bending + diametral rotary inertia
// rhoId + gyroscopic coupling of the polar inertia rhoIp of each spinning slice
// (section rotations are the slopes). Per unit length (e.g. Genta, Dynamics of
// Rotating Systems; Lalanne & Ferraris, Rotordynamics Prediction in Engineering):
//   rhoA v_tt - rhoId v_xxtt - Spin rhoIp w_xxt + EI v_xxxx = 0
//   rhoA w_tt - rhoId w_xxtt + Spin rhoIp v_xxt + EI w_xxxx = 0
// With u = v + i w these combine into
//   rhoA u_tt - rhoId u_xxtt + i Spin rhoIp u_xxt + EI u_xxxx = 0.
// Simply supported ends (u = u_xx = 0) admit u = sin(k x) e^{i w t}, k = n pi/L:
//   -rhoA w^2 - rhoId k^2 w^2 + Spin rhoIp k^2 w + EI k^4 = 0
//   <=> (rhoA + rhoId k^2) w^2 - rhoIp Spin k^2 w - EI k^4 = 0.
// w > 0 is a whirl turning from y to z, i.e. with the spin (forward); w < 0 is
// backward, and w_b = -w solves the same quadratic with +rhoIp Spin k^2 w. With
// a = rhoA + rhoId k^2, b = rhoIp |Spin| k^2, c = EI k^4:
//   forward  = (b + sqrt(b^2 + 4 a c)) / (2a)    (rises with spin: gyroscopic stiffening)
//   backward = (sqrt(b^2 + 4 a c) - b) / (2a) = 2c / (b + sqrt(b^2 + 4 a c))
// (second form avoids cancellation at high spin). At Spin = 0 both equal
// sqrt(EI k^4 / (rhoA + rhoId k^2)), the non-spinning Rayleigh pinned-pinned frequency.
WhirlPair calcRayleighShaftWhirl(double length, double EI, double rhoA, double rhoId, double rhoIp, double spin,
                                 int n) {
  require(length > 0 && std::isfinite(length), "length must be positive and finite");
  require(EI > 0 && std::isfinite(EI), "EI must be positive and finite");
  require(rhoA > 0 && std::isfinite(rhoA), "rhoA must be positive and finite");
  require(rhoId >= 0 && std::isfinite(rhoId), "rhoId must be non-negative and finite");
  require(rhoIp >= 0 && std::isfinite(rhoIp), "rhoIp must be non-negative and finite");
  require(std::isfinite(spin), "spin must be finite");
  require(n >= 1, "mode number n must be >= 1");
  const double k = n * kPi / length;
  const double k2 = k * k;
  const double a = rhoA + rhoId * k2;
  const double bq = rhoIp * std::abs(spin) * k2;
  const double c = EI * k2 * k2;
  const double root = std::sqrt(bq * bq + 4.0 * a * c);
  return WhirlPair{2.0 * c / (bq + root), (bq + root) / (2.0 * a)};
}

double calcCantileverTipDeflection(double P, double length, double EI, double kGA) {
  require(length > 0 && std::isfinite(length), "length must be positive and finite");
  require(EI > 0 && std::isfinite(EI), "EI must be positive and finite");
  require(kGA > 0, "kGA must be positive (infinity = shear-rigid)");
  // Q = P, M = P (L - x); psi' = M/EI, w' = psi + Q/kGA, w(0) = psi(0) = 0.
  return P * length * length * length / (3.0 * EI) + P * length / kGA;
}

Eigen::Matrix4d calcFieldTransferMatrix(const UniformBeam& beam, double omega, double x) {
  validateBeam(beam);
  require(omega >= 0 && std::isfinite(omega), "omega must be non-negative and finite");
  require(x >= 0 && std::isfinite(x), "x must be non-negative and finite");
  if (x == 0) return Eigen::Matrix4d::Identity();
  const int n = subdivision(beam, omega, x);
  const Eigen::Matrix4d piece = memberTransfer(beam, omega, x / n, x);  // g-units with Lref = x
  Eigen::Matrix4d Tg = Eigen::Matrix4d::Identity();
  for (int i = 0; i < n; ++i) Tg = piece * Tg;
  // g = diag(G) y with y = (w, psi, M, Q) in SI units.
  const Eigen::Vector4d G(1.0 / x, 1.0, x / beam.EI, x * x / beam.EI);
  Eigen::Matrix4d T;
  for (int i = 0; i < 4; ++i)
    for (int j = 0; j < 4; ++j) T(i, j) = Tg(i, j) * G(j) / G(i);
  return T;
}

}  // namespace analytic
}  // namespace flexmech
