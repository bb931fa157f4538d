#include "flexmech/analyses/StaticAnalysis.h"

#include <Eigen/SVD>
#include <algorithm>
#include <cmath>
#include <sstream>
#include <stdexcept>

namespace flexmech {

namespace {

// Generalized applied force of every force subsystem at a state with zero
// speeds: Simbody's residual with udot = 0 is M 0 + c(q, 0) - f = -f.
SimTK::Vector appliedForce(const SimTK::MultibodySystem& system, const SimTK::State& s) {
  system.realize(s, SimTK::Stage::Dynamics);
  SimTK::Vector r;
  system.getMatterSubsystem().calcResidualForceIgnoringConstraints(
      s, system.getMobilityForces(s, SimTK::Stage::Dynamics), system.getRigidBodyForces(s, SimTK::Stage::Dynamics),
      SimTK::Vector(s.getNU(), 0.0), r);
  return -r;
}

Eigen::VectorXd onCoordinates(const LinearizedRotor& lin, const SimTK::Vector& f) {
  const int n = static_cast<int>(lin.coordinates.size());
  Eigen::VectorXd out(n);
  for (int i = 0; i < n; ++i) out(i) = lin.coordinates[i].mobility.sign * f[lin.coordinates[i].uIndex];
  return out;
}

std::string describe(const RotorModel& rotor, const RotorCoordinate& c) {
  std::ostringstream out;
  if (c.shaft >= 0 && c.node >= 0)
    out << "shaft '" << rotor.getShaft(c.shaft).getName() << "' node " << c.node << " " << dofName(c.dof);
  else
    out << "mobility " << c.mobility.mobility << " of body " << int(c.mobility.body);
  return out.str();
}

}  // namespace

void addDeflectionToState(const LinearizedRotor& lin, const Eigen::VectorXd& x, const SimTK::MultibodySystem& system,
                          SimTK::State& state) {
  const SimTK::SimbodyMatterSubsystem& matter = system.getMatterSubsystem();
  for (size_t i = 0; i < lin.coordinates.size(); ++i) {
    const MobilityRef& m = lin.coordinates[i].mobility;
    // linearize requires qdot = u on every mobilizer, so mobility k is q k of its body.
    const int q = int(matter.getMobilizedBody(m.body).getFirstQIndex(state)) + m.mobility;
    state.updQ()[q] += m.sign * x(static_cast<Eigen::Index>(i));
  }
}

StaticDeflection calcStaticDeflection(const RotorModel& rotor) {
  const SimTK::MultibodySystem& system = rotor.getSystem();
  StaticDeflection out;
  out.linearization = rotor.linearize(0.0, LinearizationMethod::FiniteDifference);
  const LinearizedRotor& lin = out.linearization;
  const SimTK::State reference = rotor.calcSteadySpinState(0.0);
  out.load = onCoordinates(lin, appliedForce(system, reference));
  const int n = static_cast<int>(lin.coordinates.size());
  const MatrixXd N = lin.basis.size() ? lin.basis : MatrixXd::Identity(n, n);
  const MatrixXd Kr = N.transpose() * lin.K * N;
  const Eigen::VectorXd fr = N.transpose() * out.load;
  // Free directions (a spin that nothing holds) have zero stiffness up to
  // differencing noise: singular values below 1e-9 of the largest are taken as
  // zero, and the solution has no component along them (pseudo-inverse).
  Eigen::BDCSVD<MatrixXd> svd(Kr, Eigen::ComputeFullU | Eigen::ComputeFullV);
  const Eigen::VectorXd& sv = svd.singularValues();
  const double cut = 1e-9 * (sv.size() ? sv(0) : 0.0);
  Eigen::Index rank = 0;
  while (rank < sv.size() && sv(rank) > cut) ++rank;
  const MatrixXd& U = svd.matrixU();
  const MatrixXd& V = svd.matrixV();
  const Eigen::VectorXd ut = U.leftCols(rank).transpose() * fr;
  const Eigen::VectorXd eta = V.leftCols(rank) * (ut.array() / sv.head(rank).array()).matrix();
  const double fNorm = fr.norm();
  const Eigen::VectorXd unheld = U.rightCols(Kr.rows() - rank).transpose() * fr;
  if (fNorm > 0 && unheld.norm() > 1e-6 * fNorm) {
    // The load has a component along a direction nothing holds: name the
    // coordinates that direction moves most.
    const Eigen::VectorXd along = N * (V.rightCols(Kr.cols() - rank) * unheld);
    std::vector<std::pair<double, int>> moved;
    for (int i = 0; i < n; ++i) moved.emplace_back(std::abs(along(i)), i);
    std::sort(moved.rbegin(), moved.rend());
    std::string names;
    for (size_t k = 0; k < moved.size() && k < 3 && moved[k].first > 1e-3 * moved[0].first; ++k)
      names += (names.empty() ? "" : ", ") + describe(rotor, lin.coordinates[moved[k].second]);
    throw std::invalid_argument(
        "static analysis: the loads move a coordinate that no bearing, drive or constraint holds (" + names +
        "); a static deflection needs every loaded direction supported");
  }
  out.deflection = N * eta;
  out.state = reference;
  addDeflectionToState(lin, out.deflection, system, out.state);
  system.realize(out.state, SimTK::Stage::Velocity);
  const Eigen::VectorXd left = N.transpose() * onCoordinates(lin, appliedForce(system, out.state));
  out.residualNorm = fNorm > 0 ? left.norm() / fNorm : 0.0;
  system.realize(out.state, SimTK::Stage::Dynamics);
  return out;
}

}  // namespace flexmech
