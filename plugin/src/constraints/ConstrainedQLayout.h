#pragma once
// Where each constrained mobilizer's coordinates sit in a Constraint::Custom's
// constrained-q arrays (private to the library). Simbody's per-coordinate
// accessors (getOneQ(state, array, mobilizer, which) and friends) look the
// index up in the constraint's instance cache on every call, which dominated
// the cost of constraints that read many coordinates. The arrays hold the
// constrained mobilizers' q in the order they were added, each mobilizer's q
// in its own order; the offsets are computed once per Model stage into a lazy
// cache entry. test_LinearCoordinateConstraint checks the layout against
// Simbody's own accessors.
#include <vector>

#include "flexmech/SimbodyHeaders.h"

namespace flexmech::detail {

class ConstrainedQLayout {
 public:
  /// Call with each body right after addConstrainedMobilizer(body).
  void add(const SimTK::MobilizedBody& body) { bodies_.push_back(body); }
  /// From the constraint's realizeTopology.
  void allocate(const SimTK::Subsystem& matter, SimTK::State& state) {
    cache_ = matter.allocateLazyCacheEntry(state, SimTK::Stage::Model, new SimTK::Value<std::vector<int>>());
  }
  /// First constrained-q index of each constrained mobilizer (by ConstrainedMobilizerIndex).
  const std::vector<int>& getOffsets(const SimTK::Subsystem& matter, const SimTK::State& state) const {
    if (!matter.isCacheValueRealized(state, cache_)) {
      std::vector<int>& offsets =
          SimTK::Value<std::vector<int>>::updDowncast(matter.updCacheEntry(state, cache_)).upd();
      offsets.clear();
      int next = 0;
      for (const SimTK::MobilizedBody& b : bodies_) {
        offsets.push_back(next);
        next += b.getNumQ(state);
      }
      matter.markCacheValueRealized(state, cache_);
    }
    return SimTK::Value<std::vector<int>>::downcast(matter.getCacheEntry(state, cache_)).get();
  }

 private:
  std::vector<SimTK::MobilizedBody> bodies_;
  SimTK::CacheEntryIndex cache_;
};

}  // namespace flexmech::detail
