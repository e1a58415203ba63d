// Feasible Reachable Policy Iteration (paper Alg. 2) on a successor table.
//
// Each iteration k, for the current policy π_k:
//   1. policy evaluation    V^π  = r_π + γ P_π V^π   (frpi/fr_region_identification.h),
//   2. FR region identification F^π = D^π F^π  (paper eq. 4, Alg. 1), region {F^π > b_F},
//   3. region-wise improvement (frpi/region_wise_improvement.h): in-region argmax
//      r + γ E V^π(x') subject to E[F^π(x')] > b_F, out-of-region argmax E[F^π(x')],
// until no node changes its action. Theorem 5.5 says {F^{π_{k+1}} > 0} ⊇ {F^{π_k} > 0};
// every iteration's region is compared with the previous one (regions/set_comparison.h,
// CompareRegions) and the nodes that left it, if any, are listed in the trace.
//
//   FrpiOptions opt;                                   // GS sweeps, tol 1e-9, auto direct
//   FrpiResult r = RunFrpi(table, gamma, opt, progress);
//   r.trace.back().fr;                                 // final FR region size
#pragma once

#include <cstdint>
#include <functional>
#include <string>
#include <vector>

#include "common/enum_names.h"
#include "common/progress.h"
#include "dynamics/successors.h"
#include "frpi/fr_region_identification.h"
#include "regions/regions.h"
#include "regions/set_comparison.h"
#include "solve/solver.h"

namespace frdp {

struct FrpiOptions {
  SolverOptions solver;  // iterative evaluations: method, tol, max_sweeps
  Evaluation evaluation = Evaluation::kAuto;
  std::int64_t direct_max_free_nodes = kDirectSolveMaxFreeNodes;  // auto: direct if ≤
  int max_iterations = 1000;
  /// Truncated evaluation (modified policy iteration, as the paper's FRPI evaluates
  /// partially): > 0 caps the V^π and F^π sweeps per iteration at this many (plus the
  /// certifying one), warm-started; 0 evaluates to the tolerance. Needs iterative
  /// evaluation. While an evaluation is unconverged, regions and ties use the target bound
  /// γ/(1-γ)·tol; the run stops only when the policy is stable *and* both evaluations
  /// converged, so the final iteration meets exactly the stopping test of full evaluation.
  /// After the first converged evaluation the run continues with full evaluation (exact
  /// FRPI), so evaluation noise cannot make it cycle.
  int evaluation_sweeps = 0;
  double goal_value = 0;                     // V on goal nodes and the goal sink (reward units)
  double violation_value = 0;                // V on violating nodes and the violation sink
  std::vector<std::int32_t> initial_policy;  // num_nodes actions; empty = middle action A/2
  std::vector<std::int64_t> initial_states;  // the initial distribution (uniform); empty = none
  std::int64_t history_limit_bytes = 64LL << 20;  // fr_history kept while it fits
  /// Called after every F^π sweep with the cumulative sweep count of the run (V sweeps,
  /// F sweeps and one pass per improvement) and the current F estimate.
  std::function<void(std::int64_t, const std::vector<double>&)> region_observer;
  bool IsValid(std::string* why) const;
  /// How V^π and F^π are solved: full evaluation (evaluation_sweeps = 0) as `evaluation`,
  /// truncated evaluation iteratively.
  EvaluationOptions evaluation_options() const;
};

struct FrpiIteration {
  int iteration = 0;
  std::int64_t policy_changes = 0;  // nodes whose action the improvement before it changed
  std::int64_t fr = 0, feasible = 0, infeasible = 0, unreachable = 0;
  double v_initial = 0;         // mean V^π over the initial states (NaN if none)
  SolveSummary v_eval, f_eval;  // termination kMaxSweeps: truncated (evaluation_sweeps)
  std::int64_t cumulative_sweeps = 0;
  RegionChange change;  // against the previous iteration (none for the first)
  /// Both evaluations reached the tolerance (always, unless truncated or at max_sweeps);
  /// otherwise the labels and `change` are of estimates, not of F^π.
  bool evaluation_converged() const {
    return v_eval.termination == Termination::kConverged &&
           f_eval.termination == Termination::kConverged;
  }
  double seconds = 0;
};

struct FrpiResult {
  Termination termination = Termination::kMaxSweeps;  // converged = policy stable
  std::vector<std::int32_t> policy;                   // num_nodes, -1 on terminal nodes
  std::vector<double> F, V;                           // num_nodes + 2 each
  double F_bound = 0, V_bound = 0;
  std::vector<FrpiIteration> trace;
  std::vector<std::int8_t> fr_history;  // iterations × num_nodes region labels
  bool history_complete = true;         // false if it outgrew history_limit_bytes
  std::int64_t total_sweeps = 0;
  double seconds = 0;
};

FrpiResult RunFrpi(const SuccessorTable& t, double gamma, const FrpiOptions& options,
                   Progress& progress);

/// V^π and F^π of one policy by the same evaluations FRPI uses.
struct PolicyEvaluation {
  std::vector<double> F, V;
  SolveSummary f_eval, v_eval;
};
PolicyEvaluation EvaluatePolicyFrAndValue(const SuccessorTable& t, double gamma,
                                          const std::vector<std::int32_t>& policy,
                                          const FrpiOptions& options);

}  // namespace frdp
