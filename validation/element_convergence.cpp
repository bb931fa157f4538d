// Frequency convergence of the Timoshenko element under every mass
// representation, against exact frequency equations (flexmech_analytic's
// Wittrick-Williams solver on the exact dynamic stiffness; independent of the
// plugin). Writes a CSV of errors per element count and a Markdown table with the
// observed convergence orders.
//
//   element_convergence OUTDIR
//
// Cases: pinned-pinned, clamped-free, free-free, and the quick-return rod's
// in-plane support (pinned at A, simple support at l_g, free overhang), for
// Timoshenko and Euler-Bernoulli theory, slenderness L/r = 10, 30, 100 (solid
// steel circle) and the paper's rod.
#include <algorithm>
#include <cmath>
#include <filesystem>
#include <fstream>
#include <iomanip>
#include <iostream>
#include <string>
#include <vector>

#include "flexmech/element/Element.h"
#include "flexmech_analytic/ExactBeam.h"
#include "support/BeamCases.h"

namespace fm = flexmech;
namespace an = flexmech::analytic;

namespace {

struct Beam {
  std::string name;
  double length;
  fm::BeamProperties props;
};

// Smallest element count (doubling from 2 up to 512) with the first three modes
// within 0.1 % of exact; "> 512" if none.
std::string elementsForTarget(const Beam& b, const fm::validation::SupportCase& c, fm::MassRepresentation rep,
                              const std::vector<double>& exact) {
  for (int n = 2; n <= 512; n *= 2) {
    const auto e = fm::validation::calcRelativeErrors(
        fm::validation::calcElasticFrequencies(fm::validation::makePlanarModel(b.length, b.props, c, n), rep, 3),
        exact);
    if (std::all_of(e.begin(), e.end(), [](double x) { return std::abs(x) < 1e-3; })) return std::to_string(n);
  }
  return "> 512";
}

}  // namespace

int main(int argc, char** argv) {
  const std::filesystem::path outDir = argc > 1 ? argv[1] : "results/element_convergence";
  std::filesystem::create_directories(outDir);

  const fm::Material steel = fm::Material::fromModuli(207e9, 79.5e9, 7800, "steel");
  const double r = 0.0185;
  const fm::CrossSection circle = fm::CrossSection::solidCircle(r, steel.calcPoissonRatio());
  const fm::Material rodMat = fm::Material::fromModuli(70e9, 80e9, 7.15 / 0.0025, "rod");
  const fm::CrossSection rodSec = fm::CrossSection::general(0.0025, 0.5208e-6, 0.5208e-6, 0.88e-6, 0.886);

  std::vector<Beam> beams;
  for (double slender : {10.0, 30.0, 100.0})
    for (auto theory : {fm::BeamTheory::Timoshenko, fm::BeamTheory::EulerBernoulli})
      beams.push_back({"steel L/r=" + std::to_string(int(slender)) +
                           (theory == fm::BeamTheory::Timoshenko ? " Timoshenko" : " Euler-Bernoulli"),
                       slender * r, fm::BeamProperties::from(steel, circle, theory)});
  beams.push_back({"paper rod Timoshenko", 1.0, fm::BeamProperties::from(rodMat, rodSec)});

  const auto& cases = fm::validation::standardSupportCases();
  const std::vector<int> counts{2, 4, 6, 8, 16, 32};
  const fm::MassRepresentation reps[] = {fm::MassRepresentation::Consistent, fm::MassRepresentation::RowSum,
                                         fm::MassRepresentation::HRZ, fm::MassRepresentation::RigidHalfElements};

  std::ofstream csv(outDir / "frequency_errors.csv");
  csv << "beam,case,mass,elements,mode,exact_rad_s,fe_rad_s,relative_error\n";
  std::ofstream md(outDir / "element_convergence.md");
  md << "# Element convergence against exact frequency equations\n\n"
     << "Relative frequency error (FE - exact)/exact of the first three bending modes, and the observed "
        "order log2(e(16)/e(32)) per mode. Exact: Wittrick-Williams on the exact Timoshenko dynamic "
        "stiffness (validation/analytic).\n\n";
  csv << std::setprecision(12);
  for (const Beam& b : beams) {
    for (const auto& c : cases) {
      const std::vector<double> exact = fm::validation::calcExactPlanarFrequencies(b.length, b.props, c, 3);
      md << "## " << b.name << ", " << c.name << "\n\nexact: " << std::setprecision(7) << exact[0] << ", " << exact[1]
         << ", " << exact[2] << " rad/s\n\n| mass | ";
      for (int n : counts) md << n << " el | ";
      md << "order 16->32 | elements for 0.1 % |\n|---|";
      for (size_t i = 0; i <= counts.size() + 1; ++i) md << "---|";
      md << "\n";
      for (auto rep : reps) {
        std::vector<std::vector<double>> err;
        for (int n : counts) {
          const std::vector<double> fe =
              fm::validation::calcElasticFrequencies(fm::validation::makePlanarModel(b.length, b.props, c, n), rep, 3);
          std::vector<double> e(3, NAN);
          for (size_t k = 0; k < 3 && k < fe.size(); ++k) {
            e[k] = (fe[k] - exact[k]) / exact[k];
            csv << '"' << b.name << "\"," << c.name << ',' << fm::toString(rep) << ',' << n << ',' << k + 1 << ','
                << exact[k] << ',' << fe[k] << ',' << e[k] << '\n';
          }
          err.push_back(e);
        }
        md << "| " << fm::toString(rep) << " | ";
        for (const auto& e : err)
          md << std::showpos << std::fixed << std::setprecision(3) << 100 * e[0] << ", " << 100 * e[1] << ", "
             << 100 * e[2] << " % | " << std::noshowpos << std::defaultfloat;
        const auto& a = err[err.size() - 2];
        const auto& z = err.back();
        md << std::setprecision(2);
        for (int k = 0; k < 3; ++k) md << std::log2(std::abs(a[k] / z[k])) << (k < 2 ? ", " : " | ");
        md << std::defaultfloat << elementsForTarget(b, c, rep, exact) << " |\n";
      }
      md << "\n";
    }
  }
  std::cout << "wrote " << (outDir / "frequency_errors.csv") << " and " << (outDir / "element_convergence.md") << "\n";
}
