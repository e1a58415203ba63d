// FR region identification (paper Alg. 1): the evaluation of F^π, and of V^π, for a fixed
// policy π on a successor table.
//
// Both solve one kind of linear system on the free nodes,
//
//   X(x) = b(x) + γ Q_X(x, π(x)),   Q_X(x, u) = Σ_k w_k(x, u) X[idx_k]   (x free),
//
// with X fixed on goal nodes, violating nodes and the two sinks:
//   F^π (paper eq. 4):  b = 0, X = +1 on goal nodes and the goal sink, -1 on violation;
//   V^π:                b = r(x, π(x)), X = v_goal on goal nodes and the goal sink,
//                       X = v_violation on violating nodes and the violation sink.
// Under the sure semantics F^π's Q is the worst successor (solve/operators.h) and the
// system is not linear: only iteration applies, and only to F^π.
// V convention: beyond a violation V = 0 (v_violation = 0: the episode ends). The goal nodes
// carry no stencil in the table, so the model's "r = 1 in the goal" is only seen through
// v_goal; the analysis layer's default reads the goal as absorbing and paying r =
// goal_reward every step, v_goal = goal_reward / (1 - γ) (src/frpi/README.md says why V = 0
// at the goal makes ACC's FRPI cycle). Tabular models pay +1 on the transition into G
// (already in r(x, u)), so v_goal = 0 there.
//
// The system is a γ-contraction. Iteration (Jacobi or Gauss–Seidel) stops once a certifying
// application has change r = ‖X - T X‖∞ ≤ tol and returns T X, which satisfies
// ‖T X - X*‖∞ ≤ γ/(1-γ) r (solve/sweep_loop.h). The direct solve factorises
// (I - γ P_π) X = b + γ (terminal targets' contribution) with UMFPACK and certifies its
// answer by the same one application. Auto picks direct up to kDirectSolveMaxFreeNodes free
// nodes (expected semantics only).
//
//   std::vector<double> F;                                       // empty: cold start
//   SolveSummary s = EvaluatePolicy(FrSystem(table, gamma, policy), EvaluationOptions{}, F);
//   s.bound;                                                     // ‖F - F^π‖∞ ≤ bound
#pragma once

#include <cstdint>
#include <string>
#include <vector>

#include "common/enum_names.h"
#include "dynamics/successors.h"
#include "solve/solver.h"
#include "solve/sweep_loop.h"

namespace frdp {

/// The policy system X = b + γ P_π X of one policy, F^π's or V^π's.
struct PolicySystem {
  const SuccessorTable* table = nullptr;
  double gamma = 0;
  const std::vector<std::int32_t>* policy = nullptr;  // num_nodes actions (read on free nodes)
  const std::vector<double>* rhs = nullptr;           // b per node (num_nodes), nullptr = 0
  double goal_value = 1;                              // X on goal nodes and the goal sink
  double violation_value = -1;                        // X on violating nodes and the violation sink
  /// num_nodes + 2 values: 0 on free nodes, the terminal values elsewhere.
  std::vector<double> TerminalValues() const;
  /// (T X)(x) = b(x) + γ Q_X(x, π(x)) at free node i, reading X through `read(j)`.
  template <typename Reader>
  double ApplyRead(const Reader& read, std::int64_t i, Semantics sem) const {
    const double b = rhs ? (*rhs)[i] : 0.0;
    return b + gamma * QValueRead(*table, read, i, (*policy)[i], sem);
  }
  double Apply(const double* X, std::int64_t i, Semantics sem = Semantics::kExpected) const {
    return ApplyRead([X](std::int32_t j) { return X[j]; }, i, sem);
  }
};

/// The F^π system (paper eq. 4): b = 0, terminals ±1.
PolicySystem FrSystem(const SuccessorTable& t, double gamma,
                      const std::vector<std::int32_t>& policy);
/// r_π(x) = r(x, π(x)) on free nodes, 0 elsewhere (V^π's b).
std::vector<double> PolicyReward(const SuccessorTable& t, const std::vector<std::int32_t>& policy);

/// How a policy system is solved.
enum class Evaluation { kAuto, kIterative, kDirect };
template <>
struct EnumNames<Evaluation> {
  static constexpr std::string_view kWhat = "evaluation";
  static constexpr EnumName<Evaluation> kTable[] = {{Evaluation::kAuto, "auto"},
                                                    {Evaluation::kIterative, "iterative"},
                                                    {Evaluation::kDirect, "direct"}};
};

/// Auto's limit on free nodes for the direct solve: UMFPACK's fill-in on 6-D simplex
/// stencils grows past the machine's memory above it (src/frpi/README.md).
inline constexpr std::int64_t kDirectSolveMaxFreeNodes = 200000;

struct EvaluationOptions {
  Evaluation evaluation = Evaluation::kAuto;
  SolverOptions solver;  // iterative: method, tol, max_sweeps; semantics (sure: F^π only)
  std::int64_t direct_max_free_nodes = kDirectSolveMaxFreeNodes;  // auto: direct if ≤
  /// Iterative Gauss–Seidel in the F* solver's parallel blocks (BlockGaussSeidel) instead
  /// of serial node order: faster on large tables, different rounding and sweep counts.
  bool parallel_blocks = false;
  /// Direct: return the LU solution X itself rather than T X (an independent check's
  /// reference, verify/); its bound is then ‖X - T X‖∞ / (1-γ).
  bool keep_lu_solution = false;
  /// Whether the system with `free_nodes` free nodes is solved directly.
  bool UsesDirect(std::int64_t free_nodes) const;
};

/// Solves `sys` into X. Iteration starts from X (a warm start; terminal entries are reset,
/// and an X of the wrong size is replaced by the terminal values); the direct solve ignores
/// it. Returns T X of the last iterate (see above); `observer` (may be empty) sees every
/// operator application (the direct solve: its certified answer once).
SolveSummary EvaluatePolicy(const PolicySystem& sys, const EvaluationOptions& options,
                            std::vector<double>& X, const SweepObserver& observer = {});

}  // namespace frdp
