// Linear policy evaluation on a successor table, the value function V of FRPI (paper
// Alg. 2) and the feasible reachable Bellman equation (paper eq. 8).
//
// Both F^π and V^π solve one kind of linear system on the free nodes,
//
//   X(x) = b(x) + γ Σ_k w_k(x, π(x)) X[idx_k]        (x free),
//
// with X fixed on goal nodes, violating nodes and the two sinks:
//   F^π (paper eq. 4):  b = 0, X = +1 on goal nodes and the goal sink, -1 on violation;
//   V^π:                b = r(x, π(x)), X = v_goal on goal nodes and the goal sink,
//                       X = v_violation (default 0) on violating nodes and the violation sink.
// V convention: beyond a violation V = 0 (v_violation = 0: the episode ends). The goal nodes
// carry no stencil in the table, so the model's "r = 1 in the goal" is only seen through
// v_goal. The CLI's default reads the goal as absorbing and paying r = goal_reward every
// step, v_goal = goal_reward / (1 - γ) (= 100 for ACC and the quadrotor); with v_goal = 0
// ("V = 0 beyond termination") the costs make staying put near the goal better than entering
// it, FRPI's in-region step then leaves the FR region and ACC's FRPI cycles (src/frpi/README.md).
// Tabular models pay +1 on the transition into G (already in r(x, u)), so v_goal = 0 there.
//
// The system is a γ-contraction, so iteration converges and after a sweep with change
// r = ‖X - T X‖∞ the returned T X satisfies ‖T X - X*‖∞ ≤ γ/(1-γ) r (as solve/solver.h).
//
//   PolicySystem sys{&table, gamma, &policy, &rhs, v_goal, v_violation};
//   std::vector<double> X = sys.TerminalValues();      // warm start: any array
//   SweepSummary s = IterateSystem(sys, opt, X, nullptr);  // X ← X*, s.bound certified
#pragma once

#include <cstdint>
#include <functional>
#include <vector>

#include "dynamics/successors.h"
#include "solve/solver.h"

namespace frdp {

struct PolicySystem {
  const SuccessorTable* table = nullptr;
  double gamma = 0;
  const std::vector<std::int32_t>* policy = nullptr;  // num_nodes actions (read on free nodes)
  const std::vector<double>* rhs = nullptr;           // b per node (num_nodes), nullptr = 0
  double goal_value = 1;                              // X on goal nodes and the goal sink
  double violation_value = -1;                        // X on violating nodes and the violation sink
  /// num_nodes + 2 values: 0 on free nodes, the terminal values elsewhere.
  std::vector<double> TerminalValues() const;
  /// (T X)(x) = b(x) + γ Σ_k w_k X[idx_k] at free node i.
  double Apply(const double* X, std::int64_t i) const;
};

/// Builds the F^π system (paper eq. 4): b = 0, terminals ±1.
PolicySystem FrSystem(const SuccessorTable& t, double gamma,
                      const std::vector<std::int32_t>& policy);
/// r_π(x) = r(x, π(x)) on free nodes, 0 elsewhere.
std::vector<double> PolicyReward(const SuccessorTable& t, const std::vector<std::int32_t>& policy);

/// Called after every sweep with the current iterate (num_nodes + 2 values).
using SweepObserver = std::function<void(const std::vector<double>& X)>;

struct SweepSummary {
  Termination termination = Termination::kMaxSweeps;
  std::int64_t sweeps = 0;  // operator applications, including the certifying one
  double residual = 0;      // ‖X - T X‖∞ of the array before the returned one
  double bound = 0;         // γ/(1-γ) residual
  bool direct = false;      // solved by UMFPACK (then sweeps = 1 certifying application)
  double seconds = 0;
};

/// Iterates X ← T X from the given X (a warm start) until ‖X - T X‖∞ ≤ options.tol
/// (Jacobi or Gauss–Seidel as options.method), returning T X of the last iterate.
/// Semantics must be expected (the system is linear).
SweepSummary IterateSystem(const PolicySystem& sys, const SolverOptions& options,
                           std::vector<double>& X, const SweepObserver& observer);
/// Solves (I - γ P_π) X = b + γ (sinks' contribution) over the free nodes with UMFPACK and
/// certifies the answer with one application of T (bound as above).
SweepSummary SolveSystemDirect(const PolicySystem& sys, std::vector<double>& X);

/// Direct solves are used when the free nodes number at most this (see src/frpi/README.md:
/// UMFPACK's fill-in on the 6-D simplex stencils grows fast; 2-D grids of 10^5 nodes take < 1 s).
inline constexpr std::int64_t kDefaultDirectMaxFreeNodes = 200000;

/// FRPI's region-wise greedy action at free node i (paper Alg. 2, improvement step), with
/// Q_F(x, u) = E[F(x') | x, u] and Q_V(x, u) = r(x, u) + γ E[V(x') | x, u]:
///   in-region  (F(x) > zero_tol):  argmax Q_V over {u : Q_F(x, u) > zero_tol};
///   out-region (or no such u):     argmax Q_F; among actions within 2·zero_tol of the
///                                  maximum, the largest Q_V (F first, then V).
/// `current` (or -1) is kept when it is admissible and within `v_tie` of the best Q_V, so
/// that evaluation noise below the certified bounds cannot make the policy cycle.
struct GreedyChoice {
  int action = -1;
  double value = 0;  // Q_V of the chosen action
  bool in_region = false;
};
GreedyChoice RegionWiseGreedy(const SuccessorTable& t, double gamma, const double* F,
                              const double* V, std::int64_t i, double zero_tol, double v_tie,
                              int current);

/// The feasible reachable Bellman equation (paper eq. 8) on a grid:
///   V*(x) = max_{u ∈ U*(x)} r(x, u) + γ E[V*(x') | x, u],   x ∈ {F* > 0},
///   U*(x) = {u : E[F*(x') | x, u] > zero_tol}                (certainly positive),
/// where stencils reach nodes outside {F* > 0} (interpolation, slipping) those follow the
/// F*-greedy action (ties within 2·zero_tol broken by the larger r + γ E V): the same rule
/// as FRPI's out-of-region improvement. Terminal values as `goal_value`/`violation_value`.
/// Value iteration (γ-contraction); `*summary` receives the certified bound on V.
std::vector<double> SolveFeasibleReachableBellman(
    const SuccessorTable& t, double gamma, const std::vector<double>& F_star, double zero_tol,
    double goal_value, double violation_value, const SolverOptions& options, SweepSummary* summary);

/// The optimal policy of eq. 8: the RegionWiseGreedy action for (F*, V*) at every free node
/// (-1 on terminal nodes). On deterministic models its F-region is {F* > 0}; on stochastic
/// (interpolated, slippery) grids it can be smaller: U*(x) only asks E F*(x') > 0, while the
/// policy's own continuation from x' maximises V, not F, so F^{π_8}(x) can be negative where
/// F*(x) > 0 (measured on ACC acc-coarse: 26 of 15 831 boundary nodes, test AccFrpi.*).
std::vector<std::int32_t> FeasibleReachableBellmanPolicy(const SuccessorTable& t, double gamma,
                                                         const std::vector<double>& F_star,
                                                         const std::vector<double>& V_star,
                                                         double zero_tol);

}  // namespace frdp
