// The quick-return rod's natural frequencies with every node-mass representation,
// against the exact Timoshenko frequency equation: the main job until the coupled
// scene exists.
//
//   rod_modes OUTDIR [ELEMENTS]
//
// The paper's rod (L = 1 m, E = 70 GPa, G = 80 GPa, K' = 0.886, I = 0.5208e-6 m^4,
// rhoA = 7.15 kg/m) with the crank held still at the pivot distance l_g = 0.59997 m:
// in-plane it is pinned at A, simply supported at the joint and free at B.
// Assumption (the paper does not give the split): elements are shared between the two
// regions in proportion to their lengths, with a node on the joint.
//
// Writes OUTDIR/frequencies.csv, OUTDIR/shapes.csv and OUTDIR/record.json.
#include <algorithm>
#include <array>
#include <cmath>
#include <ctime>
#include <filesystem>
#include <fstream>
#include <iostream>
#include <nlohmann/json.hpp>
#include <string>

#include "flexmech/Version.h"
#include "flexmech/element/Element.h"
#include "flexmech_analytic/ExactBeam.h"

namespace fm = flexmech;

namespace {

constexpr double kPi = 3.14159265358979323846;

struct Rod {
  double length = 1.0, pivotDistance = 0.59997;
  fm::BeamProperties properties = fm::BeamProperties::from(
      fm::Material::fromModuli(70e9, 80e9, 7.15 / 0.0025, "rod"),
      fm::CrossSection::general(0.0025, 0.5208e-6, 0.5208e-6, 0.88e-6, 0.886, "rod square 50 mm"));
};

fm::BeamModel buildInPlaneModel(const Rod& rod, int elements) {
  const auto x = fm::BeamModel::calcMeshStations(rod.length, elements, {rod.pivotDistance});
  fm::BeamModel model(x, std::vector<fm::BeamProperties>(x.size() - 1, rod.properties));
  model.setCarriedDofs({fm::Uy, fm::Rz});
  model.fix(0, fm::Uy);                                  // pin at A
  model.fix(model.findNode(rod.pivotDistance), fm::Uy);  // joint held still
  return model;
}

double cpuSeconds() { return static_cast<double>(std::clock()) / CLOCKS_PER_SEC; }

}  // namespace

int main(int argc, char** argv) {
  if (argc < 2) {
    std::cerr << "usage: rod_modes OUTDIR [ELEMENTS]\n";
    return 2;
  }
  const std::filesystem::path out = argv[1];
  int elements = 6;
  if (argc > 2) {
    try {
      elements = std::stoi(argv[2]);
    } catch (const std::exception&) {
      elements = 0;
    }
    if (elements < 2) {
      std::cerr << "rod_modes: ELEMENTS must be a whole number of at least 2 (got '" << argv[2] << "')\n";
      return 2;
    }
  }
  std::filesystem::create_directories(out);
  const double cpu0 = cpuSeconds();
  const Rod rod;
  const int count = 4;

  const fm::BeamProperties& p = rod.properties;
  const std::vector<double> exact =
      flexmech::analytic::calcExactBendingFrequencies({{rod.length, p.EIz, p.kGAy, p.rhoA, p.rhoIz},
                                                       flexmech::analytic::EndCondition::Pinned,
                                                       flexmech::analytic::EndCondition::Free,
                                                       {rod.pivotDistance}},
                                                      count);

  const fm::MassRepresentation reps[] = {fm::MassRepresentation::Consistent, fm::MassRepresentation::RowSum,
                                         fm::MassRepresentation::HRZ, fm::MassRepresentation::RigidHalfElements};
  const fm::BeamModel model = buildInPlaneModel(rod, elements);
  nlohmann::json results = nlohmann::json::object();
  std::ofstream csv(out / "frequencies.csv");
  csv.precision(10);
  csv << "mode,exact_hz";
  for (auto r : reps) csv << ',' << fm::toString(r) << "_hz";
  csv << '\n';
  std::vector<fm::UndampedModes> modes;
  for (auto r : reps) {
    const fm::SystemMatrices s = model.assemble(r);
    modes.push_back(fm::calcUndampedModes(s.M, s.K));
    results[fm::toString(r)]["highest_hz"] = modes.back().omega.maxCoeff() / (2 * kPi);
  }
  for (int k = 0; k < count; ++k) {
    csv << k + 1 << ',' << exact[k] / (2 * kPi);
    for (size_t r = 0; r < modes.size(); ++r) {
      const double f = modes[r].omega(k) / (2 * kPi);
      csv << ',' << f;
      results[fm::toString(reps[r])]["frequencies_hz"].push_back(f);
      results[fm::toString(reps[r])]["relative_errors"].push_back(modes[r].omega(k) / exact[k] - 1);
    }
    csv << '\n';
  }

  // Mode shapes of the default representation, drawn through the elements'
  // own interpolation (not straight lines between nodes).
  const fm::MassRepresentation shown = fm::MassRepresentation::RigidHalfElements;
  const fm::SystemMatrices s = model.assemble(shown);
  const fm::UndampedModes& m = modes[3];
  std::vector<double> xs;
  std::vector<std::array<double, 3>> vs;
  std::array<double, 3> peak{};
  for (int e = 0; e < model.getNumElements(); ++e) {
    const int points = e + 1 == model.getNumElements() ? 11 : 10;  // close the curve at B
    for (int i = 0; i < points; ++i) {
      const double a = i / 10.0;
      xs.push_back(model.getStation(e) + a * model.getElement(e).getLength());
      std::array<double, 3> v{};
      for (int k = 0; k < 3; ++k) {
        const fm::MatrixXd nodal = s.expandToNodes(m.shapes.col(k), model.getNumNodes());
        Eigen::Matrix<double, 12, 1> q;
        q << nodal.row(e).transpose(), nodal.row(e + 1).transpose();
        v[k] = model.getElement(e).interpolate(a, q).v;
        peak[k] = std::max(peak[k], std::abs(v[k]));
      }
      vs.push_back(v);
    }
  }
  std::ofstream shapes(out / "shapes.csv");
  shapes << "x_m,mode1,mode2,mode3\n";
  for (size_t i = 0; i < xs.size(); ++i)
    shapes << xs[i] << ',' << vs[i][0] / peak[0] << ',' << vs[i][1] / peak[1] << ',' << vs[i][2] / peak[2] << '\n';

  nlohmann::json record = {{"program", "rod_modes"},
                           {"flexmech_version", FLEXMECH_VERSION_STRING},
                           {"parameters",
                            {{"length_m", rod.length},
                             {"pivot_distance_m", rod.pivotDistance},
                             {"E_Pa", 70e9},
                             {"G_Pa", 80e9},
                             {"shear_factor", 0.886},
                             {"I_m4", 0.5208e-6},
                             {"rhoA_kg_per_m", 7.15},
                             {"elements", elements},
                             {"stations_m", model.getStations()},
                             {"supports", "pinned at A (x=0), simple support at the joint (x=l_g), free at B"}}},
                           {"exact_hz", nlohmann::json::array()},
                           {"representations", results},
                           {"cpu_time_s", cpuSeconds() - cpu0}};
  for (double w : exact) record["exact_hz"].push_back(w / (2 * kPi));
  std::ofstream(out / "record.json") << record.dump(2) << '\n';

  std::cout << "rod in-plane frequencies, " << elements << " elements (Hz)\n";
  std::cout << "mode    exact      consistent  row-sum     hrz         rigid-half\n";
  for (int k = 0; k < count; ++k) {
    std::printf("%-4d %10.3f", k + 1, exact[k] / (2 * kPi));
    for (const auto& md : modes) std::printf("  %10.3f", md.omega(k) / (2 * kPi));
    std::printf("\n");
  }
  std::cout << "wrote " << out / "frequencies.csv"
            << ", " << out / "shapes.csv"
            << ", " << out / "record.json"
            << "\n";
  return 0;
}
