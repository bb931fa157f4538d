#pragma once
// Planar beam cases shared by the validation programs and the tests: a support
// pattern, the finite-element model that imposes it, and its elastic frequencies.
#include <string>
#include <vector>

#include "flexmech/element/BeamModel.h"
#include "flexmech/element/ModalSolver.h"
#include "flexmech_analytic/ExactBeam.h"

namespace flexmech::validation {

struct SupportCase {
  std::string name;
  analytic::EndCondition left, right;
  std::vector<double> interiorFractions;  ///< interior simple supports, as fractions of L
};

inline const std::vector<SupportCase>& standardSupportCases() {
  using E = analytic::EndCondition;
  static const std::vector<SupportCase> cases{
      {"pinned-pinned", E::Pinned, E::Pinned, {}},
      {"clamped-free", E::Clamped, E::Free, {}},
      {"free-free", E::Free, E::Free, {}},
      // The quick-return rod's in-plane support: pinned at A, simple support at the
      // joint (l_g = 0.59997 m of L = 1 m), free overhang.
      {"pinned+support+overhang", E::Pinned, E::Free, {0.59997}},
  };
  return cases;
}

inline std::vector<double> interiorStations(double L, const SupportCase& c) {
  std::vector<double> x;
  for (double f : c.interiorFractions) x.push_back(f * L);
  return x;
}

/// In-plane (x-y) bending model: dofs Uy, Rz, supports eliminated, a node on each support.
inline BeamModel makePlanarModel(double L, const BeamProperties& p, const SupportCase& c, int elements) {
  const std::vector<double> interior = interiorStations(L, c);
  const std::vector<double> x = BeamModel::calcMeshStations(L, elements, interior);
  BeamModel model(x, std::vector<BeamProperties>(x.size() - 1, p));
  model.setCarriedDofs({Uy, Rz});
  auto apply = [&](int node, analytic::EndCondition e) {
    if (e != analytic::EndCondition::Free) model.fix(node, Uy);
    if (e == analytic::EndCondition::Clamped) model.fix(node, Rz);
  };
  apply(0, c.left);
  apply(model.getNumNodes() - 1, c.right);
  for (double xi : interior) model.fix(model.findNode(xi), Uy);
  return model;
}

/// Exact frequencies [rad/s] of the same case (x-y plane rigidities).
inline std::vector<double> calcExactPlanarFrequencies(double L, const BeamProperties& p, const SupportCase& c,
                                                      int count) {
  return analytic::calcExactBendingFrequencies(
      {{L, p.EIz, p.kGAy, p.rhoA, p.rhoIz}, c.left, c.right, interiorStations(L, c)}, count);
}

/// Lowest `count` elastic frequencies [rad/s]: rigid-body modes (below 1e-7 of the
/// highest frequency) are skipped.
inline std::vector<double> calcElasticFrequencies(const BeamModel& model, MassRepresentation rep, int count,
                                                  double* highest = nullptr) {
  const SystemMatrices s = model.assemble(rep);
  const UndampedModes modes = calcUndampedModes(s.M, s.K);
  const double top = modes.omega.maxCoeff();
  if (highest) *highest = top;
  std::vector<double> out;
  for (Eigen::Index i = 0; i < modes.omega.size() && static_cast<int>(out.size()) < count; ++i)
    if (modes.omega(i) > 1e-7 * top) out.push_back(modes.omega(i));
  return out;
}

inline std::vector<double> calcRelativeErrors(const std::vector<double>& fe, const std::vector<double>& exact) {
  std::vector<double> e;
  for (size_t k = 0; k < exact.size() && k < fe.size(); ++k) e.push_back((fe[k] - exact[k]) / exact[k]);
  return e;
}

}  // namespace flexmech::validation
