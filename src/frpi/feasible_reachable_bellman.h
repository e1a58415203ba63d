// The feasible reachable Bellman equation (paper eq. 8): the optimal value V* over the
// maximum FR region and its optimal policy π_8, on a successor table.
//
//   SolveSummary s;
//   std::vector<double> V_star = SolveFeasibleReachableBellman(
//       table, gamma, star.F, star.summary.bound, v_goal, 0.0, options, &s);
//   std::vector<std::int32_t> pi_8 =
//       FeasibleReachableBellmanPolicy(table, gamma, star.F, V_star, star.summary.bound);
#pragma once

#include <cstdint>
#include <vector>

#include "dynamics/successors.h"
#include "solve/solver.h"

namespace frdp {

/// The feasible reachable Bellman equation (paper eq. 8) on a grid:
///   V*(x) = max_{u ∈ U*(x)} r(x, u) + γ E[V*(x') | x, u],   x ∈ {F* > 0},
///   U*(x) = {u : E[F*(x') | x, u] > zero_tol}                (certainly positive),
/// where stencils reach nodes outside {F* > 0} (interpolation, slipping) those follow the
/// F*-greedy action (ties within 2·zero_tol broken by the larger r + γ E V): the same rule
/// as FRPI's out-of-region improvement. Terminal values as `goal_value`/`violation_value`.
/// Value iteration (γ-contraction); `*summary` receives the certified bound on V.
std::vector<double> SolveFeasibleReachableBellman(
    const SuccessorTable& t, double gamma, const std::vector<double>& F_star, double zero_tol,
    double goal_value, double violation_value, const SolverOptions& options, SolveSummary* summary);

/// The optimal policy of eq. 8: the RegionWiseGreedy action for (F*, V*) at every free node
/// (-1 on terminal nodes). On deterministic models its F-region is {F* > 0}; on stochastic
/// (interpolated, slippery) grids it can be smaller: U*(x) only asks E F*(x') > 0, while the
/// policy's own continuation from x' maximises V, not F, so F^{π_8}(x) can be negative where
/// F*(x) > 0 (src/frpi/README.md: ACC's boundary nodes, test AccFrpi.*).
std::vector<std::int32_t> FeasibleReachableBellmanPolicy(const SuccessorTable& t, double gamma,
                                                         const std::vector<double>& F_star,
                                                         const std::vector<double>& V_star,
                                                         double zero_tol);

}  // namespace frdp
