#include "flexmech/constraints/LinearCoordinateConstraint.h"

#include "ConstrainedQLayout.h"

#include <map>
#include <stdexcept>

namespace flexmech {

class LinearCoordinateConstraint::Impl : public SimTK::Constraint::Custom::Implementation {
 public:
  struct Entry {
    SimTK::ConstrainedMobilizerIndex mobilizer;
    SimTK::MobilizerQIndex q;
    double a = 0;
  };
  Impl(SimTK::SimbodyMatterSubsystem& matter, const std::vector<std::vector<Term>>& equations)
      : Implementation(matter, static_cast<int>(equations.size()), 0, 0) {
    std::map<int, SimTK::ConstrainedMobilizerIndex> added;
    for (const auto& terms : equations) {
      std::vector<Entry> row;
      for (const Term& t : terms) {
        const int index = t.body.getMobilizedBodyIndex();
        auto it = added.find(index);
        if (it == added.end()) {
          it = added.emplace(index, addConstrainedMobilizer(t.body)).first;
          layout_.add(t.body);
        }
        row.push_back({it->second, SimTK::MobilizerQIndex(t.q), t.a});
      }
      rows_.push_back(std::move(row));
    }
  }
  Implementation* clone() const override { return new Impl(*this); }

  void realizeTopology(SimTK::State& s) const override { layout_.allocate(getMatterSubsystem(), s); }

  // e = A x for x the constrained q (or qdot, qdotdot: the same layout).
  void evaluate(const SimTK::State& s, const SimTK::Array_<SimTK::Real, SimTK::ConstrainedQIndex>& x,
                SimTK::Array_<SimTK::Real>& err) const {
    const std::vector<int>& offset = layout_.getOffsets(getMatterSubsystem(), s);
    for (size_t i = 0; i < rows_.size(); ++i) {
      double e = 0;
      for (const Entry& t : rows_[i]) e += t.a * x[SimTK::ConstrainedQIndex(offset[t.mobilizer] + t.q)];
      err[static_cast<unsigned>(i)] = e;
    }
  }
  void calcPositionErrors(const SimTK::State& s, const SimTK::Array_<SimTK::Transform, SimTK::ConstrainedBodyIndex>&,
                          const SimTK::Array_<SimTK::Real, SimTK::ConstrainedQIndex>& q,
                          SimTK::Array_<SimTK::Real>& perr) const override {
    evaluate(s, q, perr);
  }
  void calcPositionDotErrors(const SimTK::State& s,
                             const SimTK::Array_<SimTK::SpatialVec, SimTK::ConstrainedBodyIndex>&,
                             const SimTK::Array_<SimTK::Real, SimTK::ConstrainedQIndex>& qd,
                             SimTK::Array_<SimTK::Real>& pverr) const override {
    evaluate(s, qd, pverr);
  }
  void calcPositionDotDotErrors(const SimTK::State& s,
                                const SimTK::Array_<SimTK::SpatialVec, SimTK::ConstrainedBodyIndex>&,
                                const SimTK::Array_<SimTK::Real, SimTK::ConstrainedQIndex>& qdd,
                                SimTK::Array_<SimTK::Real>& paerr) const override {
    evaluate(s, qdd, paerr);
  }
  void addInPositionConstraintForces(const SimTK::State& s, const SimTK::Array_<SimTK::Real>& lambda,
                                     SimTK::Array_<SimTK::SpatialVec, SimTK::ConstrainedBodyIndex>&,
                                     SimTK::Array_<SimTK::Real, SimTK::ConstrainedQIndex>& qForces) const override {
    const std::vector<int>& offset = layout_.getOffsets(getMatterSubsystem(), s);
    for (size_t i = 0; i < rows_.size(); ++i)
      for (const Entry& t : rows_[i])
        qForces[SimTK::ConstrainedQIndex(offset[t.mobilizer] + t.q)] += t.a * lambda[static_cast<unsigned>(i)];
  }

 private:
  std::vector<std::vector<Entry>> rows_;
  // Set once by the constructor and realizeTopology: the mobilizers and a cache
  // index, not State data.
  mutable detail::ConstrainedQLayout layout_;
};

LinearCoordinateConstraint::LinearCoordinateConstraint(SimTK::SimbodyMatterSubsystem& matter,
                                                       const std::vector<std::vector<Term>>& equations)
    : SimTK::Constraint::Custom([&]() -> Implementation* {
        if (equations.empty()) throw std::invalid_argument("LinearCoordinateConstraint: no equations");
        return new Impl(matter, equations);
      }()) {}

}  // namespace flexmech
