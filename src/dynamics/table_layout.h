// How a successor table is stored (SPEC §2), decided once per model, grid and options by
// PlanTableLayout: BuildSuccessors allocates by it, EstimateTableBytes counts it, and the
// solver plans on it (solve/memory_estimate.h, solve/column_sweep.h).
//
// Two storages. Explicit: every (node, action) pair keeps its absolute stencil. Translation
// invariant, for models with drift-free axes (the dynamics do not depend on them): the
// successor offset, and on a uniform grid the stencil's node offsets and weights, depend
// only on the sub-node s of a node i (its coordinates on the other axes, in C order over
// those axes) and the action, so the table keeps one relative stencil per (s, a) and one
// 2-bit class per pair. The sub-node is found from i in one of three ways (sub_div):
//   sub_div = 1   the drift-free axes lead: s = i % sub_size;
//   sub_div > 1   the other axes are one contiguous block ending at an axis of stride
//                 sub_div: s = (i / sub_div) % sub_size;
//   sub_div = 0   scattered: s from sub_axes.
// A periodic drift-free axis (a wrap axis) lets a stencil cross its seam, where the relative
// offset is not the neighbour's index; those pairs are marked and read with the crossing
// entries one period back (SuccessorTable::WrappedIndices).
//
//   TableLayout l = PlanTableLayout(model, grid, options);
//   if (l.invariant()) ...;               // l.sub_size stencils per action
#pragma once

#include <cstdint>
#include <string>
#include <vector>

#include "common/enum_names.h"
#include "dynamics/integrator.h"
#include "grid/grid.h"
#include "model/model.h"

namespace frdp {

enum class TableStorage { kAuto, kExplicit, kInvariant };
template <>
struct EnumNames<TableStorage> {
  static constexpr std::string_view kWhat = "table storage";
  static constexpr EnumName<TableStorage> kTable[] = {{TableStorage::kAuto, "auto"},
                                                      {TableStorage::kExplicit, "explicit"},
                                                      {TableStorage::kInvariant, "invariant"}};
};

/// A slab of an invariant table whose drift-free axes lead (sub_div = 1, none periodic): the
/// table holds the grid's sub-nodes ("columns") [lo, hi) only, at local node r · (hi - lo) +
/// s - lo for the grid's node r · sub_size + s; of those only the owned ones [own_lo, own_hi)
/// get successors and free-node entries, the others carry node kinds and values only (a
/// distributed solve's halo, src/distributed/). Default: the whole grid.
struct ColumnRange {
  std::int64_t lo = 0, hi = -1, own_lo = 0, own_hi = -1;  // hi < 0: the whole grid
  bool whole() const { return hi < 0; }
};

struct SuccessorOptions {
  IntegratorOptions integrator;
  std::uint64_t memory_limit = 0;              // bytes; 0 = MemAvailable
  TableStorage storage = TableStorage::kAuto;  // auto: invariant where the model allows it
  bool rewards = true;  // store r(x, u) per pair (FRPI needs it, F* does not)
  ColumnRange columns;  // the slab to build (default: the whole grid)
  // A diagnostic, not SPEC §2's semantics: bit f (face 2·axis + (0 lo, 1 hi)) set makes a
  // successor that leaves the box through face f count as reaching the goal instead of as
  // a violation, unless it violates a constraint there (the constraint functions are
  // evaluated outside the box) or its step meets one between samples. The FR region then
  // grows by at most what box exits through those faces decide: bench/box_exits.cpp.
  // 0: SPEC §2.
  std::uint64_t exit_goal_faces = 0;
  // Between samples on an invariant table: skip the shifts of a path that an enclosure of
  // the constraints proves safe (dynamics/shifted_paths.h; the same table). False checks
  // every shift, for comparison.
  bool prune_shifts = true;
  // Continuous models: nodes in the goal (and safe) are free nodes holding the value of
  // continuing, γ max_a E[F(x')], instead of the terminal +1. Arrival is still decided at each
  // exact successor (one in the goal goes to the +1 sink); a node's value is read only by
  // interpolation at points outside the goal, whose F is that of continuing, so a goal smaller
  // than a cell is not widened to the cells around its nodes. F at such a node then holds the
  // continuation value, not 1. False: SPEC §2's terminal goal nodes.
  bool goal_nodes_continue = false;
};

struct TableLayout {
  std::int64_t num_nodes = 0;
  int num_actions = 0;
  int K = 0;  // stencil entries per (node, action)
  bool rewards = true;
  TableStorage storage = TableStorage::kExplicit;  // kExplicit or kInvariant

  // Invariant storage only.
  struct SubAxis {
    std::int64_t stride;      // grid stride of the axis
    std::int64_t n;           // nodes on it
    std::int64_t sub_stride;  // stride in the sub-node index
  };
  struct WrapAxis {
    std::int64_t stride;  // grid stride of the periodic drift-free axis
    std::int32_t n;       // nodes on it
  };
  std::vector<int> drift_free_axes;      // sorted
  std::vector<int> sub_node_axes;        // the other axes, sorted
  std::int64_t sub_size = 0;             // sub-nodes: nodes per drift-free position
  std::int64_t sub_div = 1;              // how a node's sub-node is found, see above
  std::vector<SubAxis> sub_axes;         // sub_div = 0: the sub-node axes
  std::vector<WrapAxis> wrap_axes;       // the periodic drift-free axes
  ColumnRange columns;                   // a slab: sub_size = hi - lo of grid_sub_size columns
  std::int64_t last_row_axis_nodes = 1;  // nodes on the last non-periodic drift-free axis
  std::int64_t grid_sub_size = 0;        // sub-nodes of the whole grid

  // Safety between samples (BetweenSamples on, the model has constraints): with drift-free
  // axes each (sub-node, action) keeps its recorded path while the table is built, about
  // between_path_doubles values (substeps + 1 internal step ends) and a bit per position on
  // the drift-free axes (between_shifts: the candidate shifts); without them one flag.
  bool between = false;
  std::int64_t between_path_doubles = 0;
  std::int64_t between_shifts = 0;

  // Held actions (IntegratorOptions::samples): the build keeps samples - 1 offsets per flow
  // besides the successor's, while the table is built.
  int samples = 1;

  bool invariant() const { return storage == TableStorage::kInvariant; }
  /// Invariant storage: bytes of 2-bit pair classes per node (four actions per byte).
  std::int64_t ClassBytesPerNode() const { return (num_actions + 3) / 4; }
  /// Invariant storage with the drift-free axes leading and none periodic (sub_div = 1): node
  /// i is row r = i / sub_size of column (sub-node) s = i % sub_size. Such a table holds its
  /// pair classes and node kinds as runs along the rows (dynamics/row_runs.h), not per node.
  bool RowsLead() const { return invariant() && sub_div == 1 && wrap_axes.empty(); }
  std::int64_t rows() const { return sub_size > 0 ? num_nodes / sub_size : 0; }
  /// Nodes of the trailing periodic drift-free axis when it is the only wrap axis and the
  /// sub-node block is followed by it alone (sub_div = its nodes, stride 1), else 0.
  std::int64_t TrailingPeriod() const {
    if (sub_div <= 1 || wrap_axes.size() != 1) return 0;
    return wrap_axes[0].stride == 1 && wrap_axes[0].n == sub_div ? wrap_axes[0].n : 0;
  }
  /// Lines of a column: its rows divided by the nodes of the innermost row axis (the trailing
  /// periodic axis if there is one). Pair classes and node kinds change along a column where
  /// a line enters or leaves the goal or the constraint set, a few times per line.
  double RowLines() const {
    if (!invariant() || sub_size <= 0) return 0.0;
    const std::int64_t P = TrailingPeriod();
    return double(rows()) / double(P > 0 ? P : last_row_axis_nodes);
  }
  /// Run budgets, which the memory estimate counts before anything is built: runs of sink
  /// pairs per (sub-node, action), 2 + RowLines / 4 (the quadrotor hover and ACC grids have
  /// 1–6), and runs of terminal nodes per column, 2 + RowLines. Runs beyond them (a model
  /// whose goal or constraint set crosses each line many times) are kept only if the excess
  /// and the solve's value arrays fit in the memory left (UserError otherwise).
  double SinkRunBudget() const { return 2.0 + 0.25 * RowLines(); }
  double TerminalRunBudget() const { return 2.0 + RowLines(); }
  /// The grid's node of local node i (the identity for a whole-grid table).
  std::int64_t GridNode(std::int64_t i) const {
    if (columns.whole()) return i;
    return i / sub_size * grid_sub_size + i % sub_size + columns.lo;
  }
  /// Whether local node i's column is owned (always for a whole-grid table).
  bool Owned(std::int64_t i) const {
    if (columns.whole()) return true;
    const std::int64_t s = i % sub_size + columns.lo;
    return s >= columns.own_lo && s < columns.own_hi;
  }
  std::int64_t pairs() const { return num_nodes * num_actions; }
};

/// The model's drift-free axes on this grid that are uniform, sorted: a translation along
/// a drift-free axis maps nodes onto nodes (and so a stencil onto a stencil, or a cell's
/// image onto the image of the translated cell, sound/cell_image.h) only where the spacing
/// is uniform; a non-uniform drift-free axis counts as a sub-node axis.
std::vector<int> UniformDriftFreeAxes(const ContinuousModel& model, const Grid& grid);

/// Whether a continuous model on this grid admits translation-invariant storage: it has a
/// drift-free axis on which the grid is uniform (non-uniform ones count as sub-node axes).
bool InvariantStorageApplies(const ContinuousModel& model, const Grid& grid);

/// The layout BuildSuccessors will use for this model, grid and options. Throws UserError if
/// the grid's axes are not the model's, the model has no actions, or invariant storage is
/// asked for where it does not apply.
TableLayout PlanTableLayout(const ContinuousModel& model, const Grid& grid,
                            const SuccessorOptions& options);

/// Bytes a table of this layout holds once built: stencils (int32 index, float64 weight per
/// entry), pair classes and wrap steps (invariant; as runs at their budgets where the rows
/// lead), rewards, node kinds (runs where the rows lead) and the free nodes (a bit per node).
double EstimateHeldTableBytes(const TableLayout& layout);
/// Bytes the build holds at its peak: the above, plus what is freed when it is done — the
/// successor offsets of every flow (and of its held samples), where the rows lead the per-node
/// classes and kinds the runs are made from, and what the between-sample check keeps (recorded
/// paths or flags).
double EstimateTableBytes(const TableLayout& layout);

/// "grid 'NAME' (N nodes x A actions, invariant table)": what a memory refusal names.
std::string DescribeTableRequest(const Grid& grid, const TableLayout& layout);

}  // namespace frdp
