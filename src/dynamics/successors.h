// Successor tables (SPEC §2): for every node x and action u, the expectation
// E[F(x') | x, u] as a fixed-size stencil Σ_k w_k F[idx_k] over node values.
//
// g and c are evaluated at the exact successor x' = Φ(x, u), not at nodes: a successor in
// the goal points at the goal sink (value +1), one that violates a constraint or leaves the
// box on a non-periodic axis points at the violation sink (value -1), and only the others
// use the interpolation stencil of x'. Value arrays therefore have num_nodes + 2 entries,
// the two sinks last. The storage (dynamics/table_layout.h) is private; a pair is read
// through its stencil view or copied out by PairStencil.
//
//   SuccessorTable t = BuildSuccessors(model, grid, {}, progress);
//   std::vector<std::int32_t> idx(t.stencil_size());
//   std::vector<double> w(t.stencil_size());
//   t.PairStencil(i, a, idx.data(), w.data());
//   double q = 0;                       // E[F(x') | node i, action a]
//   for (int k = 0; k < t.stencil_size(); ++k) q += w[k] * F[idx[k]];
#pragma once

#include <cstdint>
#include <vector>

#include "common/progress.h"
#include "dynamics/free_nodes.h"
#include "dynamics/row_runs.h"
#include "dynamics/table_layout.h"
#include "grid/grid.h"
#include "model/model.h"

namespace frdp {

enum class NodeKind : std::uint8_t { kFree = 0, kGoal = 1, kViolation = 2 };

/// How a pair's successor is stored. Explicit tables store every pair as kStencil (a sink is
/// then an entry of weight 1 naming it); invariant tables classify each pair at its exact
/// successor. Stored in two bits per pair (TableLayout::ClassBytesPerNode), or where the
/// rows lead (TableLayout::RowsLead) as runs along the rows of each (sub-node, action); the
/// values are part of the interface.
enum class PairClass : std::uint8_t {
  kStencil = 0,    // K entries: node (or sink) base + idx[k] with weight w[k]
  kGoal = 1,       // the goal sink
  kViolation = 2,  // the violation sink (a violating or out-of-box successor)
  kWraps = 3,      // a stencil across the seam of a periodic drift-free axis: its absolute
                   // indices come from WrappedIndices, its weights from SubStencil
};

/// The stored successor of one (node, action) pair; idx and w are set for kStencil only.
struct StencilView {
  PairClass cls;
  const std::int32_t* idx;
  const double* w;
  std::int64_t base;
};

/// Counts over the pairs of free nodes, and the cost of building the table.
struct SuccessorStats {
  std::int64_t pairs_to_goal = 0;             // exact successor in the goal
  std::int64_t pairs_to_violation = 0;        // exact successor violates (incl. out of box)
  std::int64_t out_of_box = 0;                // exact successor left the box
  std::vector<std::int64_t> out_of_box_face;  // per face 2*axis + (0 lo, 1 hi)
  std::int64_t pairs_wrapping = 0;            // invariant: pairs of class kWraps
  std::int64_t invariant_fallbacks = 0;       // invariant: in-box pairs whose relative stencil left
                                              // the grid (rounding at a box face), treated as
                                              // violations (conservative)
  std::int64_t pairs_between_samples = 0;     // with BetweenSamples on: pairs whose exact
                                              // successor is safe but whose step meets a
                                              // constraint before dt (counted as violations)
  std::int64_t integrations = 0;              // ODE solves performed
  double runs_beyond_budget_bytes = 0;        // invariant, rows leading: bytes of the row runs
                                              // beyond the budgets the memory estimate counted
                                              // (dynamics/table_layout.h), checked against the
                                              // memory left before they were kept
  double seconds = 0;
};

class SuccessorTable {
 public:
  SuccessorTable() = default;
  /// An explicit table from its parts: the kind of each node, and per (node, action) at
  /// (i · num_actions + a) · K its K node or sink indices and weights (≥ 0, summing to 1);
  /// `reward` (r(x, u) per pair) may be empty.
  static SuccessorTable Explicit(std::vector<NodeKind> kind, int num_actions, int K,
                                 std::vector<std::int32_t> idx, std::vector<double> w,
                                 std::vector<double> reward = {});

  std::int64_t num_nodes() const { return layout_.num_nodes; }
  int num_actions() const { return layout_.num_actions; }
  /// Stencil entries per (node, action).
  int stencil_size() const { return layout_.K; }
  const TableLayout& layout() const { return layout_; }
  bool invariant() const { return layout_.invariant(); }
  std::int32_t goal_sink() const { return static_cast<std::int32_t>(num_nodes()); }
  std::int32_t violation_sink() const { return static_cast<std::int32_t>(num_nodes() + 1); }

  /// g(x)(1+c(x)) = 1 → goal, c(x) = -1 → violation, else free.
  NodeKind kind(std::int64_t node) const {
    if (!runs_) return kind_[node];
    const std::int64_t S = layout_.sub_size;
    return static_cast<NodeKind>(kind_runs_.At(node % S, node / S));
  }
  /// Nodes of kind k.
  std::int64_t count(NodeKind k) const;
  /// Where the rows lead (TableLayout::RowsLead): the runs of non-kStencil pair classes per
  /// (sub-node s, action a), sequence s · num_actions + a, and of terminal nodes per
  /// sub-node (code = NodeKind), which are the table's only record of classes and kinds;
  /// nullptr for tables stored per node.
  const RowRuns* class_runs() const { return runs_ ? &class_runs_ : nullptr; }
  const RowRuns* kind_runs() const { return runs_ ? &kind_runs_ : nullptr; }
  /// The nodes that are neither goal nor violation, ascending (one bit per node).
  const FreeNodes& free_nodes() const { return free_nodes_; }
  /// Whether r(x, u) is stored (SuccessorOptions::rewards).
  bool has_rewards() const { return !reward_.empty(); }
  /// r(x, u) of a pair (the expected reward for tabular models).
  double reward(std::int64_t node, int a) const { return reward_[node * num_actions() + a]; }
  const SuccessorStats& stats() const { return stats_; }

  /// The sub-node of `node` (its index over the non-drift-free axes; 0 in an explicit table),
  /// shared by the View of all its actions.
  std::int64_t SubNode(std::int64_t node) const {
    if (!invariant()) return 0;
    const std::int64_t sub_div = layout_.sub_div, sub_size = layout_.sub_size;
    if (sub_div == 1) return node % sub_size;
    // Node indices fit in 31 bits (RequireIndexable): 32-bit division is cheaper.
    if (sub_div > 1)
      return static_cast<std::uint32_t>(node) / static_cast<std::uint32_t>(sub_div) %
             static_cast<std::uint32_t>(sub_size);
    return SubNodeScattered(node);
  }
  /// The stored successor of (node, a); `sub` = SubNode(node).
  StencilView View(std::int64_t node, std::int64_t sub, int a) const {
    if (!invariant()) {
      const std::int64_t e = Entry(node, a);
      return {PairClass::kStencil, &idx_[e], &w_[e], 0};
    }
    const PairClass c = StoredClass(node, a);
    if (c != PairClass::kStencil) return {c, nullptr, nullptr, node};
    const std::int64_t e = SubEntry(sub, a);
    return {c, &idx_[e], &w_[e], node};
  }
  StencilView View(std::int64_t node, int a) const { return View(node, SubNode(node), a); }
  /// The class of (node, a) (kStencil for every pair of an explicit table).
  PairClass pair_class(std::int64_t node, int a) const { return View(node, 0, a).cls; }

  /// Invariant storage: the relative stencil of (sub, a), K offsets and weights. The stencils
  /// lie contiguously in (sub, a) order, entry k of (sub, a) at (sub · num_actions + a) · K + k.
  StencilView SubStencil(std::int64_t sub, int a) const {
    const std::int64_t e = SubEntry(sub, a);
    return {PairClass::kStencil, &idx_[e], &w_[e], 0};
  }
  /// Invariant storage: per entry of SubStencil(sub, a) and wrap axis p (layout().wrap_axes),
  /// at [k · P + p], the node step of the entry along that axis, in [0, n_p].
  const std::int32_t* WrapSteps(std::int64_t sub, int a) const {
    return &wrap_step_[SubEntry(sub, a) * static_cast<std::int64_t>(layout_.wrap_axes.size())];
  }
  /// Invariant storage, a pair of class kWraps: its K absolute node indices. An entry whose
  /// step along wrap axis p (n_p nodes, stride_p) takes the node's coordinate m_p to
  /// m_p + step ≥ n_p crosses the seam: its index is node + offset - n_p · stride_p.
  void WrappedIndices(std::int64_t node, std::int64_t sub, int a, std::int32_t* idx_out) const;
  /// The absolute stencil of (node, a) in either storage: K node/sink indices and weights
  /// (a sink pair: the sink with weight 1, then zero-weight entries naming it).
  void PairStencil(std::int64_t node, int a, std::int32_t* idx_out, double* w_out) const;
  /// A value array of num_nodes + 2 entries: 0 on free nodes, +1 on goal nodes and the goal
  /// sink, -1 on violation nodes and the violation sink.
  std::vector<double> InitialValues() const;

 private:
  friend class SuccessorBuilder;

  std::int64_t Entry(std::int64_t node, int a) const {
    return (node * num_actions() + a) * static_cast<std::int64_t>(layout_.K);
  }
  std::int64_t SubEntry(std::int64_t sub, int a) const {
    return (sub * num_actions() + a) * static_cast<std::int64_t>(layout_.K);
  }
  std::int64_t SubNodeScattered(std::int64_t node) const;
  void ListFreeNodes();  // free_nodes_ from kind_
  // Where the rows lead: class_runs_ and kind_runs_ from pair_class_ and kind_, which are
  // freed. Runs beyond the layout's budgets must fit in the memory left with the solve's
  // value arrays (UserError otherwise).
  void EncodeRuns();
  // Invariant storage: the 2-bit class of (node, a), four actions per byte, each node's
  // classes in its own ClassBytesPerNode() bytes (so that threads writing different nodes
  // never share a byte).
  PairClass StoredClass(std::int64_t node, int a) const {
    if (runs_) {
      const std::int64_t S = layout_.sub_size;
      return static_cast<PairClass>(class_runs_.At(node % S * num_actions() + a, node / S));
    }
    const std::uint8_t b = pair_class_[node * class_bytes_ + (a >> 2)];
    return static_cast<PairClass>((b >> ((a & 3) * 2)) & 3);
  }

  TableLayout layout_;
  std::vector<std::int32_t> idx_;         // explicit: node or sink indices; invariant: offsets
  std::vector<double> w_;                 // matching weights, ≥ 0, summing to 1 per pair
  std::vector<double> reward_;            // per pair; empty when built without rewards
  std::vector<std::uint8_t> pair_class_;  // invariant: 2-bit PairClass per (node, action)
  std::int64_t class_bytes_ = 0;          // invariant: bytes of pair_class_ per node
  std::vector<std::int32_t> wrap_step_;   // invariant: per (s, a, k, wrap axis)
  std::vector<NodeKind> kind_;            // per node (empty once runs_)
  bool runs_ = false;                     // classes and kinds held as the runs below
  RowRuns class_runs_, kind_runs_;
  FreeNodes free_nodes_;
  SuccessorStats stats_;
};

/// Integrates every (node, action) of a continuous model with SUNDIALS, exploiting
/// drift-free axes, in the layout PlanTableLayout gives. Refuses (UserError) grids whose
/// table (EstimateTableBytes) exceeds options.memory_limit.
SuccessorTable BuildSuccessors(const ContinuousModel& model, const Grid& grid,
                               const SuccessorOptions& options, Progress& progress);
/// The table of a tabular model on its own grid.
SuccessorTable BuildSuccessors(const TabularModel& model, const SuccessorOptions& options);

}  // namespace frdp
