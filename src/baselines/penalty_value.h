// The penalty-reward value (reward shaping with a violation penalty) on a successor table,
// the baseline the FR function is set beside (SPEC §4):
//
//   V_p(x) = max_u r(x, u) + γ E[V_p(x') | x, u],  V_p = -penalty on violation, V_p = v_goal
//   at the goal;
//
// its region is that of its greedy policy π_p, {F^{π_p} > 0} (what the penalty method's
// policy actually achieves; F^{π_p} by frpi/fr_region_identification.h).
//
//   FrSolution p = SolvePenaltyValue(table, gamma, DefaultPenalty(table, gamma), 0, options);
//   p.policy;                                               // π_p
#pragma once

#include "dynamics/successors.h"
#include "solve/solver.h"

namespace frdp {

/// V_p (in FrSolution::F, with its greedy policy π_p) with the violation penalty `penalty`
/// (> 0, reward units) and goal value `goal_value`.
FrSolution SolvePenaltyValue(const SuccessorTable& t, double gamma, double penalty,
                             double goal_value, const SolverOptions& options);
/// The default penalty: max |r(x, u)| / (1 - γ), the largest magnitude of any discounted
/// reward stream, so that one violation outweighs every reward (1 if all rewards are 0).
double DefaultPenalty(const SuccessorTable& t, double gamma);

}  // namespace frdp
