// The between-sample check of a translation-invariant table (successors.cpp; README "Safety
// between samples"): recorded paths shifted to every node, and the pruning of the shifts
// that provably cannot meet a constraint.
//
// An invariant table integrates one flow per (sub-node, action) and records its internal
// step ends relative to the start (FlowIntegrator::StepRecorded). A node x of the sub-node
// meets a constraint between samples iff some h_i > 0 at x + p_j for a recorded point p_j
// but the last (the end point is classified as the successor), wrapped into the box: the
// exact check (Meets).
//
// Pruning: most positions on the drift-free axes (the shifts) put the whole path far from
// every obstacle. Per flow (Finish), the lattice of shifts is bisected into blocks: over a
// block the points the check evaluates lie in the box
//   [node(i_lo) + min_j p_j, node(i_hi) + max_j p_j]  on each drift-free axis,
//   [min_j x_j, max_j x_j]                             on the others (the wrapped points),
// and where the model's interval bounds (model/interval_bounds.h, ConstraintEnclosureOf)
// put h_i below -kMargin·max(1, |lower end|) on that box, no shift of the block meets
// constraint i, which its sub-blocks then skip; a block with every constraint ruled out is
// pruned, a single shift not proven safe is a candidate, where the exact check runs (so does
// every shift of a block whose exact checks are cheaper than splitting it, kLeafPoints). So
// the classification is the unpruned one, pair for pair. Why the box holds every point:
// rounded addition is monotone, so fl(x + p) lies between fl(x_lo + p_min) and
// fl(x_hi + p_max) (and the wrapped coordinates are the check's own). Shapes (outside_circle, outside_box, ...) are
// enclosed by the operations their point evaluation performs, outward rounded, so the
// enclosure holds the computed value itself; an expression's enclosure holds the exact real
// value, and the margin covers the rounding of its point evaluation (an expression whose
// point evaluation loses more than 1e-9 of that magnitude to rounding is not covered).
// Without interval bounds (a model giving none, a file whose expressions have none) every
// shift is a candidate. A periodic drift-free axis is taken whole (not split).
//
//   ShiftedPaths sp(model, grid, layout.drift_free_axes, num_flows, prune);
//   flow.StepRecorded(x, u, dt, x1, sp.path(f));   // per canonical flow, in parallel
//   sp.Finish(f, c, x0);                            // every flow f, its path from flow c
//   if (sp.Meets(f, x, multi, ws)) ...              // per node x (multi-index `multi`)
#pragma once

#include <cstdint>
#include <vector>

#include "grid/grid.h"
#include "model/model.h"

namespace frdp {

class ShiftedPaths {
 public:
  /// Margin below 0 an enclosure's upper end must reach for a block to be pruned.
  static constexpr double kMargin = 1e-9;
  /// A block is not split further once its shifts' exact checks evaluate h at no more than
  /// this many points (about the cost of enclosing a few constraints); its shifts are all
  /// candidates.
  static constexpr std::int64_t kLeafPoints = 24;

  /// `drift_free`: the grid's (uniform) drift-free axes, sorted. `prune` false makes every
  /// shift a candidate (the unpruned check, for comparison).
  ShiftedPaths(const ContinuousModel& model, const Grid& grid, const std::vector<int>& drift_free,
               std::int64_t num_flows, bool prune = true);

  /// Where StepRecorded appends flow f's path.
  std::vector<double>* path(std::int64_t f) { return &paths_[f]; }
  /// Flow f uses the path recorded for flow `source` (f itself, or the flow it is copied
  /// from along a non-uniform drift-free axis) from its own start x0 (the sub-node's point;
  /// the drift-free coordinates are not read), and its candidate shifts are marked. Distinct
  /// f may run in parallel, after every path is recorded.
  void Finish(std::int64_t f, std::int64_t source, const double* x0);
  /// The exact check: whether the path of flow f from node x (multi-index `multi`) has some
  /// h_i > 0 at a recorded point before the last; false without evaluating h where the
  /// shift is pruned.
  bool Meets(std::int64_t f, const double* x, const int* multi, ModelWorkspace* ws) const;

  /// Whether shifts are pruned (the model has interval bounds and pruning is on).
  bool pruning() const { return bounds_ != nullptr; }
  /// Whether flow f's shift to the node `multi` is a candidate (true without pruning).
  bool MayMeet(std::int64_t f, const int* multi) const;
  /// Candidate shifts of flow f, of num_shifts() (after Finish).
  std::int64_t Candidates(std::int64_t f) const;
  /// Positions on the drift-free axes.
  std::int64_t num_shifts() const { return num_shifts_; }
  /// Bytes of candidate bits per flow.
  static std::int64_t BytesPerFlow(std::int64_t num_shifts) { return (num_shifts + 63) / 64 * 8; }
  /// Frees the paths and candidate bits once the table is classified (Meets is then invalid).
  void Release() {
    std::vector<std::vector<double>>().swap(paths_);
    std::vector<std::int64_t>().swap(source_);
    std::vector<std::uint64_t>().swap(bits_);
  }

 private:
  const ContinuousModel& model_;
  const Grid& grid_;
  const IntervalBounds* bounds_ = nullptr;
  int n_ = 0, nc_ = 0;
  std::vector<int> df_;
  std::vector<bool> is_df_;
  std::vector<std::int64_t> stride_;  // per drift-free axis j: its step in the shift index
  std::int64_t num_shifts_ = 1, words_ = 0;
  std::vector<std::vector<double>> paths_;
  std::vector<std::int64_t> source_;  // per flow: whose path it uses
  std::vector<std::uint64_t> bits_;   // per flow, words_ words: bit s set = shift s a candidate
};

}  // namespace frdp
