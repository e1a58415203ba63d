// FPI's constraint decay function (Yang et al.) on a successor table, the certificate the
// FR function is set beside (SPEC §4):
//
//   G(x) = 1 on violation,  G(x) = γ min_u E[G(x') | x, u] elsewhere;  feasible {G ≤ ρ}.
//
// On the grid G = γ^{N_c} with N_c the longest violation-free horizon; goal nodes and the
// goal sink are treated as safe forever (G = 0): the FR problem stops there and the table
// keeps no successors of goal states.
//
//   FrSolution g = SolveConstraintDecay(table, gamma, options, nullptr);
//   bool feasible = g.F[i] <= kFpiRho;
#pragma once

#include "dynamics/successors.h"
#include "solve/solver.h"
#include "solve/sweep_loop.h"

namespace frdp {

inline constexpr double kFpiRho = 0.05;  // FPI's feasibility threshold ρ on G

/// G by value iteration from G = 0 on free nodes (in FrSolution::F, with its minimising
/// policy); `observer` (may be empty) sees every sweep.
FrSolution SolveConstraintDecay(const SuccessorTable& t, double gamma, const SolverOptions& options,
                                const SweepObserver& observer);

}  // namespace frdp
