#include "regions/set_comparison.h"

#include <nlohmann/json.hpp>

#include "common/error.h"
#include "regions/regions.h"

namespace frdp {

nlohmann::json SetComparison::ToJson() const {
  return {{"count", count},
          {"reference_count", reference_count},
          {"symmetric_difference", SymmetricDifference()},
          {"iou", Iou()},
          {"outside_reference", OutsideReference()}};
}

SetComparison CompareSets(const std::vector<bool>& a, const std::vector<bool>& reference) {
  FRDP_ASSERT(a.size() == reference.size());
  SetComparison c;
  for (std::size_t i = 0; i < a.size(); ++i) c.Add(a[i], reference[i]);
  return c;
}

RegionChange CompareRegions(const std::vector<std::int8_t>& before,
                            const std::vector<std::int8_t>& after, std::size_t max_listed) {
  FRDP_ASSERT(before.size() == after.size());
  constexpr auto kFr = static_cast<std::int8_t>(RegionLabel::kFr);
  SetComparison c;  // the new region against the old one
  RegionChange r;
  for (std::size_t i = 0; i < before.size(); ++i) {
    const bool was = before[i] == kFr, is = after[i] == kFr;
    c.Add(is, was);
    if (was && !is && r.lost_nodes.size() < max_listed)
      r.lost_nodes.push_back(static_cast<std::int64_t>(i));
  }
  r.gained = c.OutsideReference();
  r.lost = c.MissedReference();
  return r;
}

}  // namespace frdp
