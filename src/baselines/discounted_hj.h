// The discounted Hamilton–Jacobi safety value of RCRL/RAC on a successor table, the
// certificate the FR function is set beside (SPEC §4):
//
//   V_h(x) = (1-γ) h(x) + γ max{h(x), min_u E[V_h(x') | x, u]};  feasible {V_h ≤ 0},
//
// h(x) = max_i h_i(x) at the node (tabular: +1 on holes, -1 elsewhere). Terminal nodes keep
// V_h = h (the fixed point of the recursion there); the exact successors behind the sinks
// are not stored, so the goal sink gets -h_scale and the violation sink +h_scale, h_scale =
// max |h| over the nodes.
//
//   FrSolution v = SolveDiscountedHj(table, gamma, h, options);
//   bool feasible = v.F[i] <= 0;
#pragma once

#include <vector>

#include "dynamics/successors.h"
#include "solve/solver.h"

namespace frdp {

/// V_h (in FrSolution::F, with its minimising policy); `h` has num_nodes entries (max of
/// the constraint functions at each node).
FrSolution SolveDiscountedHj(const SuccessorTable& t, double gamma, const std::vector<double>& h,
                             const SolverOptions& options);

}  // namespace frdp
