#include "paper/PaperGearedRotor.h"

#include <cmath>
#include <stdexcept>
#include <string>

namespace flexmech {
namespace {

std::vector<double> refine(const std::vector<double>& x, int n) {
  std::vector<double> out;
  for (size_t i = 0; i + 1 < x.size(); ++i)
    for (int k = 0; k < n; ++k) out.push_back(x[i] + (x[i + 1] - x[i]) * k / n);
  out.push_back(x.back());
  return out;
}

}  // namespace

GearMeshParameters GearedRotorParameters::defaultMesh() {
  GearMeshParameters m;
  m.meshStiffness = 1e8;
  m.meshDamping = 191.8;
  m.pressureAngle = 0;
  m.baseRadius1 = m.baseRadius2 = 0.0445;
  m.teeth1 = m.teeth2 = 28;
  m.nominalSpeed1 = 100;
  return m;
}

PaperGearedRotor::PaperGearedRotor(const GearedRotorParameters& p)
    : parameters_(p), matter_(system_), forces_(system_) {
  if (p.elementsPerSpan < 1)
    throw std::invalid_argument("PaperGearedRotor: elementsPerSpan must be at least 1 (got " +
                                std::to_string(p.elementsPerSpan) + ")");
  const Material steel = Material::fromModuli(p.youngsModulus, p.shearModulus, p.density, "shaft steel");
  CrossSection section = CrossSection::solidCircle(p.shaftRadius, 0.3, "shaft");
  section.setShearFactor(p.shearFactor);
  const BeamProperties props = BeamProperties::from(steel, section);

  auto describe = [&](const std::vector<double>& stations, const char* name) {
    ShaftDescription d;
    d.name = name;
    d.stations = refine(stations, p.elementsPerSpan);
    d.elements.assign(d.stations.size() - 1, props);
    d.coordinates = p.coordinates;
    d.mass = p.mass;
    d.disks.push_back({2 * p.elementsPerSpan, p.gear});
    return d;
  };
  GearMeshParameters mesh = p.mesh;
  mesh.nominalSpeed1 = p.speed;
  mesh.validate();
  const double centre = (mesh.baseRadius1 + mesh.baseRadius2) / std::cos(mesh.pressureAngle);
  driving_ = std::make_unique<FlexibleShaft>(matter_, forces_, describe(p.drivingStations, "driving shaft"));
  driven_ = std::make_unique<FlexibleShaft>(matter_, forces_, describe(p.drivenStations, "driven shaft"),
                                            SimTK::Transform(SimTK::Vec3(0, centre * std::cos(mesh.centreLineAngle),
                                                                         centre * std::sin(mesh.centreLineAngle))));
  for (int station : {1, 5, 6, 10}) {
    const auto [shaft, node] = getStationNode(station);
    bearings_.emplace_back(forces_, shaft == 0 ? *driving_ : *driven_, node, p.bearingStiffness, p.bearingDamping);
  }
  mesh_ = GearMesh(forces_, *driving_, getStationNode(3).second, *driven_, getStationNode(8).second, mesh);
  switch (p.drive) {
    case Drive::Kind::PrescribedSpeed: drive_ = Drive::prescribedSpeed(matter_, *driving_, 0, p.speed); break;
    case Drive::Kind::ConstantTorque: drive_ = Drive::constantTorque(forces_, *driving_, 0, p.driveTorque); break;
    case Drive::Kind::Free: break;
    case Drive::Kind::SpeedProfile:
    case Drive::Kind::TorqueSpeed:
      throw std::invalid_argument(
          "PaperGearedRotor: the paper's rotor takes a prescribed speed, a constant torque or "
          "no drive (speed profiles and torque-speed curves: a scene's [[drives]])");
  }
}

std::pair<int, int> PaperGearedRotor::getStationNode(int station) const {
  const int n = parameters_.elementsPerSpan;
  const int driving = static_cast<int>(parameters_.drivingStations.size());
  const int driven = static_cast<int>(parameters_.drivenStations.size());
  if (station < 1 || station > driving + driven)
    throw std::out_of_range("PaperGearedRotor: station must be 1.." + std::to_string(driving + driven) + " (got " +
                            std::to_string(station) + ")");
  if (station <= driving) return {0, (station - 1) * n};
  return {1, (station - driving - 1) * n};
}

const RotorModel& PaperGearedRotor::getRotorModel() {
  if (!model_) {
    model_ = std::make_unique<RotorModel>(system_);
    model_->addShaft(*driving_, 1.0);
    model_->addShaft(*driven_, parameters_.mesh.calcSpeedRatio());
    for (const Bearing& b : bearings_) model_->addBearing(b);
    model_->addGearMesh(mesh_);
    model_->setDrive(drive_, 1.0);
  }
  return *model_;
}

SimTK::State PaperGearedRotor::calcNominalState() { return getRotorModel().calcSteadySpinState(parameters_.speed); }

double PaperGearedRotor::calcTotalEnergy(const SimTK::State& s) const {
  double E = matter_.calcKineticEnergy(s);
  E += driving_->getElasticForce().calcPotentialEnergy(s);
  E += driven_->getElasticForce().calcPotentialEnergy(s);
  for (const Bearing& b : bearings_) E += b.calcPotentialEnergy(s);
  E += mesh_.calcPotentialEnergy(s);
  return E;
}

double PaperGearedRotor::calcDissipatedPower(const SimTK::State& s) const {
  double P = mesh_.calcDissipatedPower(s);
  for (const Bearing& b : bearings_) P += b.calcDissipatedPower(s);
  return P;
}

}  // namespace flexmech
