// Successor tables (SPEC §2): for every node x and action u, the expectation
// E[F(x') | x, u] as a fixed-size stencil Σ_k w_k F[idx_k] over node values.
//
// g and c are evaluated at the exact successor x' = Φ(x, u), not at nodes: a successor in
// the goal points at the goal sink (value +1), one that violates a constraint or leaves the
// box on a non-periodic axis points at the violation sink (value -1), and only the others
// use the interpolation stencil of x'. Value arrays therefore have num_nodes + 2 entries,
// the two sinks last. Padding entries have w = 0 and point at a sink.
//
//   SuccessorTable t = BuildSuccessors(model, grid, {}, progress);
//   double q = 0;                       // E[F(x') | node i, action a]
//   for (int k = 0; k < t.K; ++k) q += t.w[t.Entry(i, a) + k] * F[t.idx[t.Entry(i, a) + k]];
#pragma once

#include <cstdint>
#include <string>
#include <vector>

#include "common/enum_names.h"
#include "common/progress.h"
#include "dynamics/integrator.h"
#include "grid/grid.h"
#include "model/model.h"

namespace frdp {

enum class NodeKind : std::uint8_t { kFree = 0, kGoal = 1, kViolation = 2 };

// Two storages. Explicit: idx/w hold the absolute stencil of every (node, action) pair at
// Entry(i, a). Translation invariant (`invariant`, for models with drift-free axes, at any
// grid position, periodic or not): the successor offset, and on a uniform grid the
// stencil's node offsets and weights, depend only on the sub-node s = SubNode(i) (the index
// of i's coordinates on the other axes, in C order over those axes) and the action, so idx
// holds offsets relative to i and w the weights per (s, a) at SubEntry(s, a); pair_class
// gives each (node, action) its class (classified at the exact successor as always):
//   0 kPairStencil  node i + idx[SubEntry(s, a) + k], weights w;
//   1 kPairGoal     goal sink;
//   2 kPairViolation violation sink;
//   3 kPairWraps    the stencil crosses the seam of a periodic drift-free axis, where the
//                   relative offset is not the neighbour's index: the absolute indices are
//                   computed on the fly (WrappedIndices) from i's coordinates on the wrap
//                   axes and the stored node step of each entry along them (wrap_step).
// Along a periodic drift-free axis p the step is reduced to o_p ∈ [0, n_p), so an entry's
// step is o_p or o_p + 1 ∈ [0, n_p] and it crosses the seam iff m_p + step ≥ n_p (m_p the
// node's coordinate index), then its index is i + offset - n_p·stride_p. On quad-track (the
// phase advances ω·dt < one cell) only the pairs on the last phase node wrap: 1/n_phase.
// QValueRead, MaxQRead and PairStencil read every storage.
enum : std::uint8_t { kPairStencil = 0, kPairGoal = 1, kPairViolation = 2, kPairWraps = 3 };

struct SuccessorTable {
  std::int64_t num_nodes = 0;
  int num_actions = 0;
  int K = 0;                        // stencil entries per (node, action)
  std::vector<std::int32_t> idx;    // explicit: node or sink indices; invariant: offsets
  std::vector<double> w;            // matching weights, ≥ 0, summing to 1 per pair
  std::vector<double> reward;       // r(x, u) per pair (expected reward for tabular models);
                                    // empty when built without rewards
  bool invariant = false;
  std::int64_t sub_size = 0;               // invariant: nodes per drift-free position
  // invariant: how SubNode finds s. sub_div = 1: the drift-free axes lead, s = i % sub_size;
  // sub_div > 1: the other axes are one contiguous block ending at an axis of stride
  // sub_div, s = (i / sub_div) % sub_size; sub_div = 0: scattered, s from sub_axes.
  std::int64_t sub_div = 1;
  struct SubAxis {
    std::int64_t stride;      // grid stride of the axis
    std::int64_t n;           // nodes on it
    std::int64_t sub_stride;  // stride in the sub-node index
  };
  std::vector<SubAxis> sub_axes;           // invariant, sub_div = 0: the non-drift-free axes
  std::vector<std::uint8_t> pair_class;    // invariant: per (node, action), see above
  struct WrapAxis {
    std::int64_t stride;  // grid stride of the periodic drift-free axis
    std::int32_t n;       // nodes on it
  };
  std::vector<WrapAxis> wrap_axes;         // invariant: the periodic drift-free axes
  std::vector<std::int32_t> wrap_step;     // invariant: per (s, a, k, wrap axis), the node
                                           // step of entry k along it, in [0, n]
  std::int64_t pairs_wrapping = 0;         // invariant: pairs of class kPairWraps
  std::int64_t invariant_fallbacks = 0;    // invariant: in-box pairs whose relative stencil
                                           // left the grid (rounding at a box face), treated
                                           // as violations (conservative)
  std::vector<NodeKind> kind;       // per node: g(x)(1+c(x)) = 1 → goal, c(x) = -1 → violation
  std::vector<std::int64_t> free_nodes;  // nodes that are neither goal nor violation

  // Statistics over pairs of free nodes.
  std::int64_t pairs_to_goal = 0;        // exact successor in the goal
  std::int64_t pairs_to_violation = 0;   // exact successor violates (incl. out of box)
  std::int64_t out_of_box = 0;           // exact successor left the box
  std::vector<std::int64_t> out_of_box_face;  // per face 2*axis + (0 lo, 1 hi)
  std::int64_t integrations = 0;         // ODE solves performed
  double seconds = 0;

  std::int32_t goal_sink() const { return static_cast<std::int32_t>(num_nodes); }
  std::int32_t violation_sink() const { return static_cast<std::int32_t>(num_nodes + 1); }
  std::int64_t Entry(std::int64_t node, int a) const {
    return (node * num_actions + a) * static_cast<std::int64_t>(K);
  }
  std::int64_t SubEntry(std::int64_t sub, int a) const {
    return (sub * num_actions + a) * static_cast<std::int64_t>(K);
  }
  /// Invariant storage: the sub-node of `node` (its coordinates on the non-drift-free axes).
  std::int64_t SubNode(std::int64_t node) const {
    if (sub_div == 1) return node % sub_size;
    // Node indices fit in 31 bits (RequireIndexable): 32-bit division is cheaper.
    if (sub_div > 1)
      return static_cast<std::uint32_t>(node) / static_cast<std::uint32_t>(sub_div) %
             static_cast<std::uint32_t>(sub_size);
    return SubNodeScattered(node);
  }
  /// Invariant storage, a pair of class kPairWraps: its K absolute node indices.
  void WrappedIndices(std::int64_t node, std::int64_t sub, int a, std::int32_t* idx_out) const;
  /// The absolute stencil of (node, a) in either storage: K node/sink indices and weights.
  void PairStencil(std::int64_t node, int a, std::int32_t* idx_out, double* w_out) const;
  /// A value array of num_nodes + 2 entries: 0 on free nodes, +1 on goal nodes and the goal
  /// sink, -1 on violation nodes and the violation sink.
  std::vector<double> InitialValues() const;

 private:
  std::int64_t SubNodeScattered(std::int64_t node) const;
};

enum class TableStorage { kAuto, kExplicit, kInvariant };
template <>
struct EnumNames<TableStorage> {
  static constexpr std::string_view kWhat = "table storage";
  static constexpr EnumName<TableStorage> kTable[] = {
      {TableStorage::kAuto, "auto"},
      {TableStorage::kExplicit, "explicit"},
      {TableStorage::kInvariant, "invariant"}};
};

struct SuccessorOptions {
  IntegratorOptions integrator;
  std::uint64_t memory_limit = 0;  // bytes; 0 = MemAvailable
  TableStorage storage = TableStorage::kAuto;  // auto: invariant where the model allows it
  bool rewards = true;             // store r(x, u) per pair (FRPI needs it, F* does not)
};

/// Whether a continuous model on this grid admits translation-invariant storage.
bool InvariantStorageApplies(const ContinuousModel& model, const Grid& grid);

/// Bytes a successor table for this grid and action count needs (what BuildSuccessors and
/// one solve allocate), for refusing grids before allocation.
/// `wrap_axes`: periodic drift-free axes (invariant storage keeps a node step per stencil
/// entry and wrap axis). `column_plan`: the solver will plan a column sweep on the
/// invariant table (drift-free axes leading, none periodic).
double EstimateSolveBytes(const Grid& grid, int num_actions, bool invariant = false,
                          std::int64_t sub_size = 0, bool rewards = true, int wrap_axes = 0,
                          bool column_plan = false);

/// The estimate for exactly what BuildSuccessors will allocate for this model, grid and
/// options (storage chosen as it will be); `*invariant` (optional) receives the choice.
double EstimateSolveBytes(const ContinuousModel& model, const Grid& grid,
                          const SuccessorOptions& options, bool* invariant = nullptr);

/// Integrates every (node, action) of a continuous model with SUNDIALS, exploiting
/// drift-free axes. Refuses (UserError) grids whose estimate exceeds memory.
SuccessorTable BuildSuccessors(const ContinuousModel& model, const Grid& grid,
                               const SuccessorOptions& options, Progress& progress);
/// The table of a tabular model on its own grid.
SuccessorTable BuildSuccessors(const TabularModel& model, const SuccessorOptions& options);

}  // namespace frdp
