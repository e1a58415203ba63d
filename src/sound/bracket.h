// The certified bracket of the FR region of the sampled-time system (cells as in
// sound/cell_image.h): an inner region whose every state is FR, and an outer region outside
// which no state is, each with step bounds on F.
//
// Inner region W, the least fixed point of (tube semantics: the constraints hold on the
// whole interval [0, dt] of every step)
//   C ∈ W  ⇔  C ⊆ Safe, and  C ⊆ Goal  (N = 0),
//             or for some action a the tube T(C, a) ⊆ Safe ∩ B and either the image
//             I(C, a) ⊆ Goal (N = 1) or every cell I(C, a) meets is in W (N = 1 + their max).
// Every x ∈ C ∈ W reaches the goal within N(C) steps under the controller "play the cell's
// winning action", never violating a constraint in between samples or at them, so
// F(x) ≥ γ^N(C) (SPEC §1: F = γ^{N_g} when the goal comes first). W is computed by layers
// (N = 0, 1, 2, …), so N is the least such count.
//
// Outer region O, the least fixed point of (sample semantics: constraints at the instants)
//   C ∈ O  ⇔  C meets Safe, and  C meets Goal  (M = 0),
//             or for some action a the image I(C, a) meets Goal ∩ Safe (M = 1) or meets a
//             cell of O (M = 1 + the least M met).
// A state that reaches the goal safely in k steps lies in a cell with M ≤ k (induction on k),
// so F(x) ≤ γ^M(C) on C, and F ≤ 0 on every cell outside O. Both conditions are
// over-approximated (meets Goal and meets Safe separately), which only enlarges O.
//
// Since tube-safety implies sample-safety, W ⊆ (FR, tube semantics) ⊆ (FR, sample semantics)
// ⊆ O: the bracket holds for both readings of "safe between samples".
//
// Both fixed points run on a worklist: the predecessors of each cell (the (cell, action)
// pairs whose image meets it, in pair order) are visited once, when the cell is won; a
// pair's counter of unwon cells met reaches zero when its last cell is won. Where the
// images are translation invariant (drift-free axes) the predecessors are enumerated from
// per-key lists of source offsets (sound/predecessors.h) and the pairs that cannot win a
// cell are filtered as they come; otherwise explicit CSR tables are filled in parallel with
// every list in pair order: the inner table with only the pairs that can win a cell and
// their cells outside the goal, a small extra table with the other single steps for the
// outer fixed point. Both give the same lists in the same order, so the same arrays.
#pragma once

#include <cstdint>
#include <vector>

#include "common/progress.h"
#include "dynamics/table_layout.h"
#include "sound/cell_image.h"

namespace frdp::sound {

struct Bracket {
  /// Per node's cell: N ≥ 0 if in the inner region (F ≥ γ^N on the cell), else −1.
  std::vector<std::int32_t> inner_steps;
  /// The action that won the inner cell (−1 on goal cells and outside the inner region),
  /// and how many steps it is held (0 there): the inner region's controller.
  std::vector<std::int32_t> inner_action, inner_hold;
  /// M ≥ 0 if in the outer region (F ≤ γ^M on the cell), else −1 (F ≤ 0 on the cell).
  std::vector<std::int32_t> outer_steps;
  std::int64_t inner_cells = 0, outer_cells = 0;
  double inner_volume = 0, outer_volume = 0;
  /// Whether the predecessors were enumerated from the invariant lists
  /// (sound/predecessors.h) instead of the explicit tables.
  bool invariant = false;
  /// Entries of the inner and the extra outer table, or of the invariant lists.
  std::int64_t predecessor_entries = 0;
  int inner_layers = 0, outer_layers = 0;
  double seconds = 0;
  /// Wall seconds per phase: cell and pair checks, predecessor table (or invariant lists),
  /// inner and outer fixed points.
  double checks_seconds = 0, table_seconds = 0, inner_seconds = 0, outer_seconds = 0;
  /// The same phases in process CPU seconds (all threads; std::clock).
  double checks_cpu_seconds = 0, table_cpu_seconds = 0, inner_cpu_seconds = 0,
         outer_cpu_seconds = 0;
};

/// Bytes SolveBracket needs at peak besides the images, an upper bound: for the explicit
/// tables every pair meeting images.max_cells_met() cells, for the invariant lists every
/// (key, move) (`invariant`: Bracket::invariant of the run).
double EstimateBracketBytes(const Grid& grid, const CellImages& images, bool invariant);

/// Both fixed points. The predecessors (the pairs whose image meets a cell) come from the
/// invariant lists of sound/predecessors.h where the images are translation invariant
/// (storage auto or invariant: a drift-free axis, and every node's cell range on it the same
/// offset of the node) and from explicit tables otherwise (or with storage explicit); both
/// visit them in the same order, so all four arrays are the same. Throws UserError (naming
/// the grid, the estimate and the limit) when an array or table would not fit in
/// `memory_limit` bytes (0 = MemAvailable), before allocating it, and when storage is
/// invariant where it does not apply.
Bracket SolveBracket(const ContinuousModel& model, const Grid& grid, const CellImages& images,
                     std::uint64_t memory_limit, Progress& progress,
                     TableStorage storage = TableStorage::kAuto);

}  // namespace frdp::sound
