#include "flexmech/bodies/ModalCarriers.h"

#include <algorithm>
#include <cmath>
#include <stdexcept>
#include <string>

#include "../element/Checks.h"

namespace flexmech {

int BasisMesh::findNode(double x) const {
  for (size_t i = 0; i < stations.size(); ++i)
    if (std::abs(stations[i] - x) <= 1e-9) return static_cast<int>(i);
  return -1;
}

BasisMesh makeBasisMesh(const std::vector<double>& stations, const std::vector<BeamProperties>& elements,
                        int basisElements, const std::vector<double>& extra) {
  const double x0 = stations.front(), length = stations.back() - x0;
  std::vector<double> required;
  for (size_t i = 1; i + 1 < stations.size(); ++i) required.push_back(stations[i] - x0);
  for (double x : extra)
    if (x - x0 > 1e-9 && x - x0 < length - 1e-9) required.push_back(x - x0);
  std::sort(required.begin(), required.end());
  required.erase(
      std::unique(required.begin(), required.end(), [](double a, double b) { return std::abs(a - b) <= 1e-9; }),
      required.end());
  BasisMesh mesh;
  try {
    mesh.stations = BeamModel::calcMeshStations(length, basisElements, required);
  } catch (const std::invalid_argument& e) {
    throw ModalOptionError("basis_elements", e.what());
  }
  for (double& x : mesh.stations) x += x0;
  for (size_t e = 0; e + 1 < mesh.stations.size(); ++e) {
    const double mid = 0.5 * (mesh.stations[e] + mesh.stations[e + 1]);
    size_t k = 0;
    while (k + 2 < stations.size() && mid > stations[k + 1]) ++k;
    mesh.elements.push_back(elements[k]);
  }
  for (double x : stations) mesh.nodeOf.push_back(mesh.findNode(x));
  return mesh;
}

std::vector<int> selectModeCounts(const std::vector<Eigen::VectorXd>& w, const ModalOptions& o,
                                  const std::string& where) {
  std::vector<int> counts(w.size(), 0);
  if (o.cutoff > 0) {
    double lowest = INFINITY;
    for (size_t b = 0; b < w.size(); ++b) {
      while (counts[b] < w[b].size() && w[b](counts[b]) <= o.cutoff) ++counts[b];
      if (w[b].size()) lowest = std::min(lowest, w[b](0));
    }
    int total = 0;
    for (int c : counts) total += c;
    if (total == 0)
      throw ModalOptionError("cutoff", where + ": cutoff " + detail::formatValue(o.cutoff) +
                                           " rad/s lies below the first mode (" + detail::formatValue(lowest) +
                                           " rad/s)");
    return counts;
  }
  int available = 0;
  for (const auto& f : w) available += static_cast<int>(f.size());
  if (o.modes > available)
    throw ModalOptionError("modes", where + ": modes = " + std::to_string(o.modes) + " but the basis model (" +
                                        std::to_string(o.basisElements) + " elements) has only " +
                                        std::to_string(available) + " modes; refine basis_elements");
  for (int k = 0; k < o.modes; ++k) {  // take the lowest remaining across blocks
    int best = -1;
    for (size_t b = 0; b < w.size(); ++b)
      if (counts[b] < w[b].size() && (best < 0 || w[b](counts[b]) < w[best](counts[best]))) best = static_cast<int>(b);
    ++counts[best];
  }
  return counts;
}

GroundCarrierPool::GroundCarrierPool(SimTK::SimbodyMatterSubsystem& matter, int numCoordinates)
    : ground_(matter.Ground()), size_(numCoordinates) {
  if (numCoordinates < 0) throw std::invalid_argument("GroundCarrierPool: negative number of coordinates");
}

CarrierCoordinate GroundCarrierPool::take(double scale) {
  if (taken_ == size_) throw std::logic_error("GroundCarrierPool: all " + std::to_string(size_) + " slots are taken");
  // Mass-normalised coordinates on unit-mass bodies at Ground's origin.
  const SimTK::Body::Rigid unitMass(SimTK::MassProperties(1, SimTK::Vec3(0), SimTK::Inertia(0)));
  const int slot = taken_++;
  const bool onTranslation = slot < size_ - size_ % 3;
  if (!onTranslation || slot % 3 == 0)
    bodies_.push_back(onTranslation ? SimTK::MobilizedBody(SimTK::MobilizedBody::Translation(ground_, unitMass))
                                    : SimTK::MobilizedBody(SimTK::MobilizedBody::Slider(ground_, unitMass)));
  return {bodies_.back(), onTranslation ? slot % 3 : 0, scale, true};
}

void ModalCarriers::setModalMass(double limit) {
  const int n = basis_.getNumCoordinates();
  mass_ = Eigen::VectorXd::Ones(n);
  for (int k = basis_.getNumNormalModes(); k < n; ++k) {
    const double w = basis_.getFrequencies()(k);
    if (limit > 0 && w > limit) mass_(k) = (w / limit) * (w / limit);
  }
}

void ModalCarriers::takeFrom(GroundCarrierPool& pool) {
  for (int k = 0; k < basis_.getNumCoordinates(); ++k) {
    coordinates_.push_back(pool.take(1 / std::sqrt(mass_(k))));
    const SimTK::MobilizedBody& body = coordinates_.back().body;
    if (bodies_.empty() || bodies_.back().getMobilizedBodyIndex() != body.getMobilizedBodyIndex())
      bodies_.push_back(body);
  }
}

ModalCarriers::ModalCarriers(ModalBasis basis, GroundCarrierPool& pool, double limit) : basis_(std::move(basis)) {
  setModalMass(limit);
  takeFrom(pool);
}

ModalCarriers::ModalCarriers(SimTK::SimbodyMatterSubsystem& matter, ModalBasis basis,
                             const SimTK::MobilizedBody& parentIn, const std::function<SimTK::Transform(int)>& X_PF,
                             double limit)
    : basis_(std::move(basis)) {
  setModalMass(limit);
  if (parentIn.isGround()) {
    GroundCarrierPool own(matter, basis_.getNumCoordinates());
    takeFrom(own);
    return;
  }
  SimTK::MobilizedBody parent = parentIn;
  for (int k = 0; k < basis_.getNumCoordinates(); ++k) {
    SimTK::MobilizedBody body = SimTK::MobilizedBody::Slider(
        parent, X_PF(k), SimTK::Body::Rigid(SimTK::MassProperties(mass_(k), SimTK::Vec3(0), SimTK::Inertia(0))),
        SimTK::Transform());
    coordinates_.push_back({body, 0, 1.0, false});
    bodies_.push_back(body);
  }
}

double calcStaticCorrectionLimit(const std::vector<Eigen::VectorXd>& w, const std::vector<int>& counts,
                                 const ModalOptions& o) {
  if (!o.scaleStaticCorrections) return 0;  // ModalCarriers: 0 means no scaling
  if (o.staticCorrectionFrequency > 0) return o.staticCorrectionFrequency;
  double highest = o.cutoff, lowest = INFINITY;
  for (size_t b = 0; b < w.size(); ++b) {
    if (counts[b] > 0) highest = std::max(highest, w[b](counts[b] - 1));
    if (w[b].size()) lowest = std::min(lowest, w[b](0));
  }
  return highest > 0 ? highest : lowest;
}

Eigen::VectorXd ModalCarriers::calcCarrierFrequencies() const {
  return (basis_.getFrequencies().cwiseAbs2().array() / mass_.array()).sqrt().matrix();
}

std::vector<ModalTerm> ModalCarriers::calcTerms(int basisNode, int dof) const {
  std::vector<ModalTerm> terms;
  const Eigen::RowVectorXd row = basis_.getRow(basisNode, dof);
  const double scale = row.cwiseAbs().maxCoeff();
  for (int k = 0; k < row.size(); ++k)
    if (row(k) != 0 && std::abs(row(k)) > 1e-14 * scale) {
      const CarrierCoordinate& c = coordinates_[k];
      terms.push_back({c.body, c.mobility, row(k) * c.scale, c.alongGroundAxis});
    }
  return terms;
}

Eigen::VectorXd ModalCarriers::getQ(const SimTK::State& s) const {
  Eigen::VectorXd eta(coordinates_.size());
  for (size_t k = 0; k < coordinates_.size(); ++k) {
    const CarrierCoordinate& c = coordinates_[k];
    eta(k) = c.scale * c.body.getOneQ(s, SimTK::MobilizerQIndex(c.mobility));
  }
  return eta;
}

Eigen::VectorXd ModalCarriers::getU(const SimTK::State& s) const {
  Eigen::VectorXd etaDot(coordinates_.size());
  for (size_t k = 0; k < coordinates_.size(); ++k) {
    const CarrierCoordinate& c = coordinates_[k];
    etaDot(k) = c.scale * c.body.getOneU(s, SimTK::MobilizerUIndex(c.mobility));
  }
  return etaDot;
}

void ModalCarriers::setQ(SimTK::State& s, const Eigen::VectorXd& eta) const {
  for (size_t k = 0; k < coordinates_.size(); ++k) {
    const CarrierCoordinate& c = coordinates_[k];
    c.body.setOneQ(s, SimTK::MobilizerQIndex(c.mobility), eta(k) / c.scale);
  }
}

void ModalCarriers::setU(SimTK::State& s, const Eigen::VectorXd& etaDot) const {
  for (size_t k = 0; k < coordinates_.size(); ++k) {
    const CarrierCoordinate& c = coordinates_[k];
    c.body.setOneU(s, SimTK::MobilizerUIndex(c.mobility), etaDot(k) / c.scale);
  }
}

class ModalElasticForce::Impl : public SimTK::Force::Custom::Implementation {
 public:
  // Forces on eta map to the carriers' q by the transpose of eta = scale q.
  struct Block {
    std::vector<CarrierCoordinate> carriers;
    Eigen::VectorXd stiffness;  // omega^2
    MatrixXd C, G;
    bool gyroscopic = false;
  };
  Impl(std::vector<Block> blocks, SimTK::MobilizedBody spin, int mobility)
      : blocks_(std::move(blocks)), spin_(std::move(spin)), mobility_(mobility), links_(makeLinks()) {}
  void realizeTopology(SimTK::State& s) const override { links_.allocate(s); }

  // One link per block whose dof 0 lists the block's coordinates (coefficient =
  // scale), and a last one for the spin: all read through flat State indices.
  std::vector<NodeLink> makeLinks() const {
    std::vector<NodeLink> links;
    for (const Block& b : blocks_) {
      NodeLink l;
      for (const CarrierCoordinate& c : b.carriers)
        l.modal[0].push_back({c.body, c.mobility, c.scale, c.alongGroundAxis});
      links.push_back(std::move(l));
    }
    NodeLink spin;
    if (!spin_.isEmptyHandle()) {
      spin.body = spin_;
      spin.mobility[0] = mobility_;
    }
    links.push_back(std::move(spin));
    return links;
  }
  double spinRate(const SimTK::State& s) const {
    return spin_.isEmptyHandle() ? 0.0 : links_.resolve(s).back().getU(s.getU(), 0);
  }
  Eigen::VectorXd read(const SimTK::State& s, size_t block, bool rates) const {
    const std::vector<ResolvedCoordinate>& cs = links_.resolve(s)[block].getCoordinates(0);
    const SimTK::Vector& x = rates ? s.getU() : s.getQ();
    Eigen::VectorXd v(cs.size());
    for (size_t k = 0; k < cs.size(); ++k) v(k) = cs[k].c * (rates ? x[cs[k].u] : x[cs[k].q]);
    return v;
  }

  void calcForce(const SimTK::State& s, SimTK::Vector_<SimTK::SpatialVec>&, SimTK::Vector_<SimTK::Vec3>&,
                 SimTK::Vector& mobilityForces) const override {
    const double omega = spinRate(s);
    for (size_t i = 0; i < blocks_.size(); ++i) {
      const Block& b = blocks_[i];
      const Eigen::VectorXd q = read(s, i, false), u = read(s, i, true);
      Eigen::VectorXd f = -b.stiffness.cwiseProduct(q) - b.C * u;
      if (b.gyroscopic && omega != 0) f -= omega * (b.G * u);
      const std::vector<ResolvedCoordinate>& cs = links_.resolve(s)[i].getCoordinates(0);
      for (size_t k = 0; k < cs.size(); ++k) mobilityForces[cs[k].u] += cs[k].c * f(k);
    }
  }
  SimTK::Real calcPotentialEnergy(const SimTK::State& s) const override {
    double U = 0;
    for (size_t i = 0; i < blocks_.size(); ++i) {
      const Eigen::VectorXd q = read(s, i, false);
      U += 0.5 * q.dot(blocks_[i].stiffness.cwiseProduct(q));
    }
    return U;
  }
  double dissipatedPower(const SimTK::State& s) const {
    double P = 0;
    for (size_t i = 0; i < blocks_.size(); ++i) {
      const Eigen::VectorXd u = read(s, i, true);
      P += u.dot(blocks_[i].C * u);
    }
    return P;
  }

  std::vector<Block> blocks_;
  SimTK::MobilizedBody spin_;
  int mobility_;
  NodeLinkSet links_;  // after the blocks and the spin: built from them
};

ModalElasticForce::ModalElasticForce(SimTK::GeneralForceSubsystem& forces, std::vector<const ModalCarriers*> blocks,
                                     std::vector<bool> gyroscopic, const SimTK::MobilizedBody& spinBody,
                                     int spinMobility)
    : SimTK::Force::Custom(forces, [&] {
        if (gyroscopic.size() != blocks.size())
          throw std::invalid_argument("ModalElasticForce: one gyroscopic flag per block is needed");
        std::vector<Impl::Block> bs;
        for (size_t i = 0; i < blocks.size(); ++i) {
          Impl::Block b;
          for (int k = 0; k < blocks[i]->getNumCoordinates(); ++k) b.carriers.push_back(blocks[i]->getCoordinate(k));
          b.stiffness = blocks[i]->getBasis().getFrequencies().cwiseAbs2();
          b.C = blocks[i]->getBasis().getReducedDamping();
          b.G = blocks[i]->getBasis().getReducedGyroscopic();
          b.gyroscopic = gyroscopic[i];
          bs.push_back(std::move(b));
        }
        return new Impl(std::move(bs), spinBody, spinMobility);
      }()) {}

const ModalElasticForce::Impl& ModalElasticForce::getImpl() const {
  return dynamic_cast<const Impl&>(getImplementation());
}
double ModalElasticForce::calcPotentialEnergy(const SimTK::State& s) const { return getImpl().calcPotentialEnergy(s); }
double ModalElasticForce::calcDissipatedPower(const SimTK::State& s) const { return getImpl().dissipatedPower(s); }

}  // namespace flexmech
