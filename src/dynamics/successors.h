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

#include "common/progress.h"
#include "dynamics/integrator.h"
#include "grid/grid.h"
#include "model/model.h"

namespace frdp {

enum class NodeKind : std::uint8_t { kFree = 0, kGoal = 1, kViolation = 2 };

struct SuccessorTable {
  std::int64_t num_nodes = 0;
  int num_actions = 0;
  int K = 0;                        // stencil entries per (node, action)
  std::vector<std::int32_t> idx;    // num_nodes * num_actions * K node or sink indices
  std::vector<double> w;            // matching weights, ≥ 0, summing to 1 per pair
  std::vector<double> reward;       // r(x, u) per pair (expected reward for tabular models)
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
  /// A value array of num_nodes + 2 entries: 0 on free nodes, +1 on goal nodes and the goal
  /// sink, -1 on violation nodes and the violation sink.
  std::vector<double> InitialValues() const;
};

struct SuccessorOptions {
  IntegratorOptions integrator;
  std::uint64_t memory_limit = 0;  // bytes; 0 = MemAvailable
};

/// Bytes a successor table for this grid and action count needs (what BuildSuccessors and
/// one solve allocate), for refusing grids before allocation.
double EstimateSolveBytes(const Grid& grid, int num_actions, int drift_free_axes = 0);

/// Integrates every (node, action) of a continuous model with SUNDIALS, exploiting
/// drift-free axes. Refuses (UserError) grids whose estimate exceeds memory.
SuccessorTable BuildSuccessors(const ContinuousModel& model, const Grid& grid,
                               const SuccessorOptions& options, Progress& progress);
/// The table of a tabular model on its own grid.
SuccessorTable BuildSuccessors(const TabularModel& model, const SuccessorOptions& options);

}  // namespace frdp
