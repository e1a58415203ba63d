// The baselines' certificates on the same successor table as F (SPEC §4), so their regions
// can be set beside the FR regions.
//
//   FPI's constraint decay function (Yang et al.):
//     G(x) = 1 on violation,  G(x) = γ min_u E[G(x') | x, u] elsewhere;  feasible {G ≤ ρ}.
//     On the grid G = γ^{N_c} with N_c the longest violation-free horizon; goal nodes and the
//     goal sink are treated as safe forever (G = 0): the FR problem stops there and the table
//     keeps no successors of goal states.
//   Discounted HJ safety value of RCRL/RAC:
//     V_h(x) = (1-γ) h(x) + γ max{h(x), min_u E[V_h(x') | x, u]};  feasible {V_h ≤ 0},
//     h(x) = max_i h_i(x) at the node (tabular: +1 on holes, -1 elsewhere). Terminal nodes
//     keep V_h = h (the fixed point of the recursion there); the exact successors behind the
//     sinks are not stored, so the goal sink gets -h_scale and the violation sink +h_scale,
//     h_scale = max |h| over the nodes.
//   Penalty-reward value (reward shaping with a violation penalty):
//     V_p(x) = max_u r(x, u) + γ E[V_p(x') | x, u],  V_p = -penalty on violation, V_p = v_goal
//     at the goal; its region is that of its greedy policy π_p, {F^{π_p} > 0} (what the
//     penalty method's policy actually achieves).
//
//   BaselineSolution g = SolveConstraintDecay(table, gamma, options, nullptr);
//   // feasible: g.X[i] <= 0.05
#pragma once

#include <cstdint>
#include <vector>

#include "dynamics/successors.h"
#include "frpi/evaluation.h"
#include "solve/solver.h"

namespace frdp {

inline constexpr double kFpiRho = 0.05;  // FPI's feasibility threshold ρ on G

struct BaselineSolution {
  std::vector<double> X;             // num_nodes + 2 values (sinks last)
  std::vector<std::int32_t> policy;  // greedy action per node, -1 on terminal nodes
  SweepSummary summary;
};

/// G by value iteration from G = 0 on free nodes; `observer` sees every sweep.
BaselineSolution SolveConstraintDecay(const SuccessorTable& t, double gamma,
                                      const SolverOptions& options, const SweepObserver& observer);
/// V_h; `h` has num_nodes entries (max of the constraint functions at each node).
BaselineSolution SolveDiscountedHj(const SuccessorTable& t, double gamma,
                                   const std::vector<double>& h, const SolverOptions& options);
/// V_p with the violation penalty `penalty` (> 0, reward units) and goal value `goal_value`.
BaselineSolution SolvePenaltyValue(const SuccessorTable& t, double gamma, double penalty,
                                   double goal_value, const SolverOptions& options);
/// The default penalty: max |r(x, u)| / (1 - γ), the largest magnitude of any discounted
/// reward stream, so that one violation outweighs every reward (1 if all rewards are 0).
double DefaultPenalty(const SuccessorTable& t, double gamma);

}  // namespace frdp
