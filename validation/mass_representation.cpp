// How the node-body inertia is chosen: every mass representation of NodeMass.h on
// the paper's rod (in-plane and out-of-plane) and shaft (lateral on bearings with
// the gear, and torsion), against exact or converged references. Reports the errors
// of the lowest modes and the highest frequency of the discrete model, which bounds
// the step of an explicit integrator.
//
//   mass_representation OUTDIR     writes OUTDIR/mass_representation.{csv,md}
#include <algorithm>
#include <cmath>
#include <filesystem>
#include <fstream>
#include <functional>
#include <iomanip>
#include <iostream>
#include <sstream>

#include "flexmech/element/Element.h"
#include "support/BeamCases.h"

namespace fm = flexmech;
namespace an = flexmech::analytic;

namespace {

constexpr double kPi = 3.14159265358979323846;
const fm::MassRepresentation kReps[] = {fm::MassRepresentation::Consistent, fm::MassRepresentation::RowSum,
                                        fm::MassRepresentation::HRZ, fm::MassRepresentation::RigidHalfElements};

struct Study {
  std::string name;
  std::vector<double> reference;  // rad/s
  std::string referenceNote;
  std::function<fm::BeamModel(int)> build;
  std::vector<int> meshes;
};

const fm::BeamProperties& rodProperties() {
  static const fm::BeamProperties p =
      fm::BeamProperties::from(fm::Material::fromModuli(70e9, 80e9, 7.15 / 0.0025),
                               fm::CrossSection::general(0.0025, 0.5208e-6, 0.5208e-6, 0.88e-6, 0.886));
  return p;
}
const fm::BeamProperties& shaftProperties() {
  static const fm::Material steel = fm::Material::fromModuli(207e9, 79.5e9, 7800);
  static const fm::BeamProperties p =
      fm::BeamProperties::from(steel, fm::CrossSection::solidCircle(0.0185, steel.calcPoissonRatio()));
  return p;
}

const double kRodLength = 1.0, kPivot = 0.59997, kShaftLength = 0.254;

// Out of plane the hinge at A holds w and beta (the paper: u1 = v1 = w1 = beta1 = 0)
// and the still joint holds w and beta too (Eqs. 32-33 with the shaft at rest): the
// rod is a clamped-clamped span and a clamped-free overhang.
fm::BeamModel rodOutOfPlane(int n) {
  const auto x = fm::BeamModel::calcMeshStations(kRodLength, n, {kPivot});
  fm::BeamModel m(x, std::vector<fm::BeamProperties>(x.size() - 1, rodProperties()));
  m.setCarriedDofs({fm::Uz, fm::Ry});
  m.fix(0, {fm::Uz, fm::Ry});
  m.fix(m.findNode(kPivot), {fm::Uz, fm::Ry});
  return m;
}

// The paper's driving shaft: bearings (k = 1e6 N/m, undamped here) at stations 1 and
// 5, the gear (1.84 kg, I_D = 0.0009 kg m^2, I_P = 0.0018) at station 3.
fm::BeamModel drivingShaft(int n, std::vector<int> dofs) {
  const auto x = fm::BeamModel::calcMeshStations(kShaftLength, n, {kShaftLength / 2});
  fm::BeamModel m(x, std::vector<fm::BeamProperties>(x.size() - 1, shaftProperties()));
  m.setCarriedDofs(std::move(dofs));
  m.addDisk(m.findNode(kShaftLength / 2), fm::RigidDisk{1.84, 0.0018, 0.0009});
  m.addBearing(0, Eigen::Matrix2d::Identity() * 1e6, Eigen::Matrix2d::Zero());
  m.addBearing(n, Eigen::Matrix2d::Identity() * 1e6, Eigen::Matrix2d::Zero());
  return m;
}

std::vector<double> converged(const std::function<fm::BeamModel(int)>& build, int count) {
  return fm::validation::calcElasticFrequencies(build(512), fm::MassRepresentation::Consistent, count);
}

}  // namespace

int main(int argc, char** argv) {
  const std::filesystem::path out = argc > 1 ? argv[1] : "results/mass_representation";
  std::filesystem::create_directories(out);
  const auto& cases = fm::validation::standardSupportCases();

  std::vector<Study> studies;
  {
    Study s{"rod in-plane (pinned A, joint support, free B)",
            fm::validation::calcExactPlanarFrequencies(kRodLength, rodProperties(), cases[3], 3),
            "exact Timoshenko (Wittrick-Williams)",
            [&](int n) { return fm::validation::makePlanarModel(kRodLength, rodProperties(), cases[3], n); },
            {6, 8, 16}};
    studies.push_back(s);
  }
  {
    const fm::BeamProperties& p = rodProperties();
    const an::UniformBeam span{kPivot, p.EIy, p.kGAz, p.rhoA, p.rhoIy};
    const an::UniformBeam overhang{kRodLength - kPivot, p.EIy, p.kGAz, p.rhoA, p.rhoIy};
    std::vector<double> exact =
        an::calcExactBendingFrequencies({span, an::EndCondition::Clamped, an::EndCondition::Clamped, {}}, 3);
    for (double w :
         an::calcExactBendingFrequencies({overhang, an::EndCondition::Clamped, an::EndCondition::Free, {}}, 3))
      exact.push_back(w);
    std::sort(exact.begin(), exact.end());
    exact.resize(3);
    studies.push_back({"rod out-of-plane (clamped A and joint, free B)",
                       exact,
                       "exact Timoshenko: clamped-clamped span and clamped-free overhang",
                       rodOutOfPlane,
                       {6, 8, 16}});
  }
  {
    auto build = [](int n) { return drivingShaft(n, {fm::Uy, fm::Rz}); };
    studies.push_back({"driving shaft lateral (bearings 1e6 N/m, gear at station 3)",
                       converged(build, 3),
                       "consistent mass, 512 elements",
                       build,
                       {4, 8, 16}});
  }
  {
    auto build = [](int n) { return drivingShaft(n, {fm::Rx}); };
    studies.push_back({"driving shaft torsion, free-free, gear at station 3",
                       converged(build, 3),
                       "consistent mass, 512 elements",
                       build,
                       {4, 8, 16}});
  }
  {
    const fm::BeamProperties& p = shaftProperties();
    const double c = std::sqrt(p.GJ / p.torsionalInertia);
    std::vector<double> exact;
    for (int k = 1; k <= 3; ++k) exact.push_back(k * kPi * c / kShaftLength);
    auto build = [&](int n) {
      fm::BeamModel m = fm::BeamModel::uniform(kShaftLength, n, p);
      m.setCarriedDofs({fm::Rx});
      return m;
    };
    studies.push_back({"bare shaft torsion, free-free", exact, "exact: n pi/L sqrt(GJ/(rho Ip))", build, {4, 8, 16}});
  }

  std::ofstream csv(out / "mass_representation.csv");
  csv << std::setprecision(10) << "study,mass,elements,mode,reference_hz,fe_hz,relative_error,highest_hz\n";
  std::ofstream md(out / "mass_representation.md");
  md << "# Node mass representations\n\nErrors of the lowest three modes (%) and the highest frequency of the "
        "discrete model (kHz, which caps an explicit integrator's step). Generated by "
        "`validation/mass_representation`.\n\n";
  for (const Study& s : studies) {
    md << "## " << s.name << "\n\nreference (" << s.referenceNote << "): " << std::fixed << std::setprecision(3);
    for (double w : s.reference) md << w / (2 * kPi) << " ";
    md << "Hz\n\n| elements | consistent | row-sum | hrz | rigid-half-elements |\n|---|---|---|---|---|\n";
    for (int n : s.meshes) {
      md << "| " << n << " |";
      const fm::BeamModel model = s.build(n);
      for (auto rep : kReps) {
        double highest = 0;
        const auto fe = fm::validation::calcElasticFrequencies(model, rep, 3, &highest);
        const auto err = fm::validation::calcRelativeErrors(fe, s.reference);
        md << std::showpos << std::setprecision(2);
        for (size_t k = 0; k < err.size(); ++k) {
          md << ' ' << 100 * err[k] << (k + 1 < err.size() ? "," : ";");
          csv << '"' << s.name << "\"," << fm::toString(rep) << ',' << n << ',' << k + 1 << ','
              << s.reference[k] / (2 * kPi) << ',' << fe[k] / (2 * kPi) << ',' << err[k] << ',' << highest / (2 * kPi)
              << '\n';
        }
        md << std::noshowpos << std::setprecision(1) << ' ' << highest / (2 * kPi) / 1000 << " kHz |";
      }
      md << "\n";
    }
    md << "\n";
  }
  std::cout << "wrote " << out / "mass_representation.md"
            << "\n";
}
