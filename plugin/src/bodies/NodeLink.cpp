#include "flexmech/bodies/NodeLink.h"

#include <stdexcept>

namespace flexmech {

ResolvedNodeLink::ResolvedNodeLink(const NodeLink& link, const SimTK::State& s) {
  // Every flexmech mobilizer has qdot = u (NodeLink.h), so mobility m is both
  // the m-th q and the m-th u of its mobilizer.
  auto add = [&](int dof, const SimTK::MobilizedBody& body, int mobility, double c) {
    dofs_[dof].push_back(
        {SimTK::QIndex(body.getFirstQIndex(s) + mobility), SimTK::UIndex(body.getFirstUIndex(s) + mobility), c});
  };
  for (int dof = 0; dof < 6; ++dof) {
    if (link.mobility[dof] >= 0) add(dof, link.body, link.mobility[dof], link.sign[dof]);
    for (const ModalTerm& t : link.modal[dof]) add(dof, t.carrier, t.mobility, t.coefficient);
  }
}

NodeLinkSet::NodeLinkSet(std::vector<NodeLink> links) : links_(std::move(links)) {
  for (const NodeLink& l : links_) {
    if (!l.body.isEmptyHandle()) anchor_ = l.body;
    for (const auto& terms : l.modal)
      for (const ModalTerm& t : terms) anchor_ = t.carrier;
    if (!anchor_.isEmptyHandle()) break;
  }
}

void NodeLinkSet::allocate(SimTK::State& s) const {
  if (!anchor_.isEmptyHandle())
    cache_ = anchor_.getMatterSubsystem().allocateLazyCacheEntry(s, SimTK::Stage::Instance,
                                                                 new SimTK::Value<std::vector<ResolvedNodeLink>>());
}

const std::vector<ResolvedNodeLink>& NodeLinkSet::resolve(const SimTK::State& s) const {
  static const std::vector<ResolvedNodeLink> none;
  if (anchor_.isEmptyHandle()) return none;
  const SimTK::SimbodyMatterSubsystem& matter = anchor_.getMatterSubsystem();
  if (!matter.isCacheValueRealized(s, cache_)) {
    auto& out = SimTK::Value<std::vector<ResolvedNodeLink>>::updDowncast(matter.updCacheEntry(s, cache_)).upd();
    out.clear();
    for (const NodeLink& l : links_) out.emplace_back(l, s);
    matter.markCacheValueRealized(s, cache_);
  }
  return SimTK::Value<std::vector<ResolvedNodeLink>>::downcast(matter.getCacheEntry(s, cache_)).get();
}

}  // namespace flexmech
