// Comparisons of node sets: a region A against a reference region B (IoU, symmetric
// difference), one iteration's FR region against the previous one (Theorem 5.5's check),
// and the sweep from which a sequence of region estimates stays near its final region.
//
//   IoU(A, B)                |A ∩ B| / |A ∪ B|   (1 when both are empty)
//   symmetric difference     |A Δ B| = |A ∪ B| - |A ∩ B|
//   outside the reference    |A \ B|
//
//   SetComparison c = CompareSets(frpi_region, maximum_fr_region);
//   c.Iou();  c.ToJson();   // {"count", "reference_count", "symmetric_difference", ...}
#pragma once

#include <cstdint>
#include <nlohmann/json_fwd.hpp>
#include <utility>
#include <vector>

namespace frdp {

/// |A ∩ B| / |A ∪ B| from the two counts, 1 when the union is empty.
inline double IntersectionOverUnion(std::int64_t intersection, std::int64_t unite) {
  return unite == 0 ? 1.0 : double(intersection) / double(unite);
}

/// A set A (count nodes) against a reference set B (reference_count nodes).
struct SetComparison {
  std::int64_t count = 0, reference_count = 0, intersection = 0;
  std::int64_t Union() const { return count + reference_count - intersection; }
  std::int64_t SymmetricDifference() const { return Union() - intersection; }
  std::int64_t OutsideReference() const { return count - intersection; }           // |A \ B|
  std::int64_t MissedReference() const { return reference_count - intersection; }  // |B \ A|
  double Iou() const { return IntersectionOverUnion(intersection, Union()); }
  void Add(bool in_a, bool in_reference) {
    count += in_a;
    reference_count += in_reference;
    intersection += in_a && in_reference;
  }
  /// {"count", "reference_count", "symmetric_difference", "iou", "outside_reference"}.
  nlohmann::json ToJson() const;
};

/// A (mask) against the reference B (mask of the same size).
SetComparison CompareSets(const std::vector<bool>& a, const std::vector<bool>& reference);

/// How the FR region changed from one iteration to the next.
struct RegionChange {
  std::int64_t gained = 0, lost = 0;
  std::vector<std::int64_t> lost_nodes;  // the first max_listed nodes that left the FR region
  bool shrank() const { return lost > 0; }
};
/// Compares two label arrays (RegionLabel values: 1 FR, 0, -1): a node with label 1 in
/// `before` and not in `after` was lost. Sizes must match.
RegionChange CompareRegions(const std::vector<std::int8_t>& before,
                            const std::vector<std::int8_t>& after, std::size_t max_listed = 100);

/// The sweep from which a region estimate stays within `agreement` (symmetric difference /
/// final size; the paper's "within 1%" is 0.01) of the final region. Estimates may be
/// observed at some sweeps only (FRPI: its F^pi sweeps, not the V^pi sweeps and improvement
/// passes in between), so the answer is the first observed sweep after the last one outside.
struct RegionTracker {
  std::vector<bool> final_region;
  double agreement = 0.01;
  std::int64_t final_size = 0, first_within = -1, stay_from = -1;
  RegionTracker(std::vector<bool> final, double agreement_fraction)
      : final_region(std::move(final)), agreement(agreement_fraction) {
    for (bool b : final_region) final_size += b;
  }
  template <typename InRegion>
  void Observe(std::int64_t sweep, InRegion in) {
    std::int64_t sym = 0;
    for (std::size_t i = 0; i < final_region.size(); ++i) sym += in(i) != final_region[i];
    if (static_cast<double>(sym) > agreement * static_cast<double>(final_size)) {
      stay_from = -1;
    } else {
      if (first_within < 0) first_within = sweep;
      if (stay_from < 0) stay_from = sweep;
    }
  }
  /// -1 if the last observation was outside.
  std::int64_t SweepsToRegion() const { return stay_from; }
};

}  // namespace frdp
