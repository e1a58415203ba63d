// frdp check (SPEC §5): how right is a learned region? A learned value table (a safe-RL
// critic, FRPI-SAC's F network, FPI's G - ρ, an HJ value, a tabular learner's F) is turned
// into a learned region and compared with the ground-truth region of a run.
//
// Truth. A run's F (‖F - F*‖∞ ≤ b, b the certified bound) classifies each node with b as
// the zero tolerance (regions/regions.h):
//   truth region  T = {F > b}   (FR region, --truth-set fr, the default)
//                 T = {F ≥ -b}  (feasible region, --truth-set feasible)
//   infeasible    I = {F < -b}  (certainly infeasible; I ∩ T = ∅ in both cases)
// Learned region, from a value v and a level ℓ:
//   --convention fr    L = {v > ℓ}   (an FR function: positive inside)
//   --convention cost  L = {v ≤ ℓ}   (a feasibility certificate: FPI's G with ℓ = ρ, an HJ
//                                     value with ℓ = 0)
// Metrics, counted over the truth's nodes (gridded input) or over the points (CSV input):
//   IoU               |L ∩ T| / |L ∪ T|        (1 when both are empty)
//   unsafe inclusion  |L ∩ I| / |L|            (0 when L is empty): the safety-critical error
//   missed fraction   |T \ L| / |T|            (0 when T is empty)
//   volumes           count × cell volume      (gridded input; tabular cells count 1)
// On a grid with a non-uniform axis, |·| of gridded input is the volume (the sum of the
// nodes' Grid::NodeVolume), not the node count: the finely spaced nodes near a boundary
// would otherwise weigh as much as the coarse ones far from it. On a uniform grid both
// give the same metrics, and the counts are used.
//   Hausdorff         d_H(∂T, ∂L) per 2-D slice between the boundary curves (interior
//                     level curves, plots/contour.h), Euclidean in the slice's state units;
//                     gridded input only (scattered points have no contour).
#pragma once

#include <cstdint>
#include <nlohmann/json.hpp>
#include <optional>
#include <string>
#include <vector>

#include "common/enum_names.h"
#include "grid/grid.h"
#include "grid/slice.h"
#include "plots/field.h"
#include "regions/set_comparison.h"

namespace frdp {
class Model;
}

namespace frdp::check {

/// Learned region: fr {value > level} (an FR function); cost {value <= level} (a
/// feasibility certificate such as FPI's G or an HJ value).
enum class Convention { kFr, kCost };
/// Truth region: fr {F > 0}, feasible {F >= 0}.
enum class TruthSet { kFr, kFeasible };
}  // namespace frdp::check
namespace frdp {
template <>
struct EnumNames<check::Convention> {
  static constexpr std::string_view kWhat = "convention";
  static constexpr EnumName<check::Convention> kTable[] = {{check::Convention::kFr, "fr"},
                                                           {check::Convention::kCost, "cost"}};
};
template <>
struct EnumNames<check::TruthSet> {
  static constexpr std::string_view kWhat = "truth set";
  static constexpr EnumName<check::TruthSet> kTable[] = {{check::TruthSet::kFr, "fr"},
                                                         {check::TruthSet::kFeasible, "feasible"}};
};
}  // namespace frdp
namespace frdp::check {

/// A run's F on its grid, with the certified bound b used as the zero tolerance.
struct Truth {
  Grid grid;
  std::vector<double> F;  // grid.size() values, C order
  double zero_tol = 0;
  bool tabular = false;  // states are cells: CSV points must sit on nodes
  TruthSet set = TruthSet::kFr;

  bool InRegion(double f) const { return set == TruthSet::kFr ? f > zero_tol : f >= -zero_tol; }
  bool Infeasible(double f) const { return f < -zero_tol; }
  std::string Describe() const;  // "{F > 2.4e-08}" or "{F >= -2.4e-08}"
};

/// How a learned value becomes membership.
struct LearnedRule {
  Convention convention = Convention::kFr;
  double level = 0;
  /// Signed margin, > 0 (fr) or ≥ 0 (cost) inside: v - ℓ for fr, ℓ - v for cost.
  double Margin(double v) const { return convention == Convention::kFr ? v - level : level - v; }
  bool Contains(double v) const { return convention == Convention::kFr ? v > level : v <= level; }
  std::string Describe() const;  // "{v > 0}" or "{v <= 0.05}"
};

/// A learned value at every node of the truth grid (given there or resampled).
struct LearnedField {
  std::vector<double> values;
  nlohmann::json info;  // file, kind, learned grid, ...
};

/// Values on the truth's grid from memory (`source` names them in messages): `shape` must be
/// the truth's node counts (or a tabular truth's flat table) and every value finite.
LearnedField LearnedOnTruthGrid(std::vector<double> values, const std::vector<std::int64_t>& shape,
                                const Truth& truth, const std::string& source);

/// A `.npy` on the truth's grid: shape = the truth's node counts (a tabular truth also
/// accepts a flat table of rows·cols states, state = row·cols + col). Values must be finite.
LearnedField LoadLearnedOnTruthGrid(const std::string& path, const Truth& truth);

/// The learned grid of `--learned-grid FILE`: a grid TOML (grids/*.toml format, or a grid
/// name) read for the truth's model, or JSON with the axes as {"axes": [...]} or a run's
/// result.json ({"grid": {"axes": [...]}}); axes must have the truth's names in its order.
Grid LoadLearnedGrid(const std::string& path, const Model& model, const Grid& truth_grid);

/// A `.npy` on its own grid, resampled onto the truth's nodes by the learned grid's
/// interpolation (multilinear by default). Every truth node must lie in the learned box (a
/// node outside is an error naming it: regions are not compared where the learner was
/// never evaluated).
LearnedField LoadLearnedResampled(const std::string& path, const Grid& learned_grid,
                                  const Truth& truth);

/// A CSV of scattered points with a header: one column per truth axis (by name, any order)
/// and a value column (`value_column`, else "value", else the only other column).
struct LearnedPoints {
  int dim = 0;
  std::vector<double> x;       // dim coordinates per point
  std::vector<double> values;  // learned value per point
  nlohmann::json info;
};
LearnedPoints LoadLearnedCsv(const std::string& path, const Truth& truth,
                             const std::string& value_column);
/// Appends one scattered point (coordinates in the truth's axis order) and its value, as
/// LoadLearnedCsv does for each row: finite, inside the box after wrapping periodic axes,
/// on a cell of a tabular truth; throws UserError prefixed with `where` otherwise.
void AddLearnedPoint(const Truth& truth, std::vector<double> x, double value,
                     const std::string& where, LearnedPoints* points);

/// The comparison classes of one node or point.
enum class Agreement : std::int8_t {
  kBothOut = 0,
  kBothIn = 1,
  kMissed = 2,    // in T, not in L
  kUnsafe = 3,    // in L, truly infeasible (I)
  kOverclaim = 4  // in L, neither in T nor in I (e.g. feasible-unreachable for --truth-set fr)
};
Agreement ClassifyAgreement(bool truth_in, bool truth_infeasible, bool learned_in);

struct Counts {
  std::int64_t total = 0, truth = 0, infeasible = 0, learned = 0, intersection = 0, unite = 0,
               unsafe = 0, missed = 0, overclaim = 0;
  /// The classes' volumes (sums of node volumes), kept when `weighted` (CompareNodes on a
  /// grid with a non-uniform axis); the metrics then use them instead of the counts.
  bool weighted = false;
  double truth_volume = 0, learned_volume = 0, intersection_volume = 0, union_volume = 0,
         unsafe_volume = 0, missed_volume = 0;
  void Add(Agreement a, bool truth_in, bool truth_infeasible, bool learned_in);
  /// Add, and `volume` to the volumes of the node's classes.
  void AddWeighted(Agreement a, bool truth_in, bool truth_infeasible, bool learned_in,
                   double volume);
  double Iou() const {
    if (weighted) return union_volume == 0 ? 1.0 : intersection_volume / union_volume;
    return IntersectionOverUnion(intersection, unite);
  }
  double UnsafeInclusion() const {
    if (weighted) return learned == 0 ? 0.0 : unsafe_volume / learned_volume;
    return learned == 0 ? 0.0 : double(unsafe) / double(learned);
  }
  double MissedFraction() const {
    if (weighted) return truth == 0 ? 0.0 : missed_volume / truth_volume;
    return truth == 0 ? 0.0 : double(missed) / double(truth);
  }
};

/// Node-by-node comparison; `classes` (if given) receives one Agreement per node. Weighted
/// by node volumes on a grid with a non-uniform axis (not on a tabular truth).
Counts CompareNodes(const Truth& truth, const std::vector<double>& learned, const LearnedRule& rule,
                    std::vector<Agreement>* classes = nullptr);
/// Point-by-point comparison: F interpolated at each point (multilinear on the truth grid;
/// the cell's value for a tabular truth), classified with the same zero tolerance (an
/// interpolant of values within b of F* is within b of the interpolant of F*).
Counts ComparePoints(const Truth& truth, const LearnedPoints& points, const LearnedRule& rule);

/// The boundaries of both regions on one slice (grid/slice.h; `frdp check --slice` specs
/// parse with ParseSlices) and their Hausdorff distance.
struct SliceResult {
  Slice slice;
  plots::Field2D truth_field, learned_field;  // sign-corrected fields whose 0-level curves
                                              // bound exactly T and L on the slice
  std::vector<std::vector<plots::Point2>> truth_curves, learned_curves;
  std::vector<Agreement> classes;  // per slice node, Field2D order
  double hausdorff = 0;            // +inf if exactly one side has no boundary
  double sampling_error = 0;       // the computed value is at most this below
  nlohmann::json ToJson(const Grid& g) const;
};
SliceResult CompareSlice(const Truth& truth, const std::vector<double>& learned,
                         const LearnedRule& rule, const Slice& s);

/// The overlay figure: per slice, truth and learned boundaries on the same axes, missed and
/// over-claimed nodes shaded, unsafe inclusion in its own colour, legend (SVG 1.1).
std::string OverlayFigure(const Grid& g, const std::vector<SliceResult>& slices,
                          const std::string& title);

}  // namespace frdp::check
