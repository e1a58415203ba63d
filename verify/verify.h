// Independent checks of a computed FR function (SPEC §6, `frdp verify`). Every check works
// from the model, the grid, a successor table rebuilt from the model, and the stored arrays;
// none reads the solver's bookkeeping except to compare with it.
//
//   SuccessorTable t = BuildSuccessors(model, grid, {}, progress);
//   IntervalResult iv = CertifyIntervals(t, gamma, F, {});     // L ≤ F* ≤ U per node
//   iv.certain_fr, iv.certain_not_fr, iv.undecided;
//
// Floating point. One application of the operator at a free node computes
// γ·Σ_k w_k F_k with K products and K-1 additions. With unit roundoff u = 2^-53 and
// |F_k| ≤ 1, Σ w_k = 1, the computed value differs from the exact one by at most
// (K + 1)·u (Higham, Thm 3.1: γ_K Σ|w_k F_k| plus one rounding for the factor γ), and the
// subtraction/addition of ε below rounds once more. RoundingEpsilon(K) = (K + 2)·2u is
// therefore a sound per-application bound, twice what is needed.
#pragma once

#include <cstdint>
#include <nlohmann/json.hpp>
#include <string>
#include <vector>

#include "dynamics/successors.h"
#include "solve/q_value.h"

namespace frdp::verify {

/// A sound bound on the rounding error of one operator application with a K-entry stencil.
double RoundingEpsilon(int K);

/// One verification check: `status` is "pass", "fail", "info" (reported, no tolerance) or
/// "not_applicable"; `message` says what was compared with what tolerance.
struct Check {
  std::string name;
  std::string status;
  std::string message;
  nlohmann::json details = nlohmann::json::object();
};

struct Report {
  std::vector<Check> checks;
  void Add(Check c) { checks.push_back(std::move(c)); }
  bool Failed() const;
  std::vector<std::string> FailedNames() const;
  nlohmann::json ToJson() const;
};

// ---------------------------------------------------------------------------------------
// Residual and a-posteriori bound, recomputed on a rebuilt table.

struct ResidualResult {
  double residual = 0;        // r = ‖F - D*F‖∞ over free nodes, as computed
  double residual_upper = 0;  // r + ε: a sound upper bound of the exact residual
  double bound = 0;           // γ/(1-γ)·‖D*F - F‖ would be the solver's convention for D*F;
                              // for F itself: ‖F - F*‖∞ ≤ (r + ε)/(1-γ)
  std::int64_t worst_node = -1;
  double max_abs = 0;                  // max |F| over all nodes (must be ≤ 1)
  std::int64_t terminal_mismatch = 0;  // goal nodes ≠ 1 or violation nodes ≠ -1
};
/// F has num_nodes + 2 entries (sinks last).
/// With `policy`, the residual of D^π (a policy-evaluation run) instead of D*.
ResidualResult RecomputeResidual(const SuccessorTable& t, double gamma,
                                 const std::vector<double>& F, Semantics sem,
                                 const std::vector<std::int32_t>* policy = nullptr);

// ---------------------------------------------------------------------------------------
// Interval iteration: certified L ≤ F* ≤ U per node.
//
// D* is monotone (F ≤ G ⇒ D*F ≤ D*G) and a γ-contraction. Starting from the bracket
// L_0 = F - β, U_0 = F + β with β = (r + ε)/(1-γ), r = ‖F - D*F‖, one has D*L_0 ≥ L_0 and
// D*U_0 ≤ U_0 (D*(F - β) = D*F - γβ ≥ F - r - γβ ≥ F - β), so L_0 ≤ F* ≤ U_0; this is checked
// numerically, not assumed. Sweeps L ← max(L, fl(D*L) - ε), U ← min(U, fl(D*U) + ε) keep
// L ≤ F* ≤ U (by monotonicity and the rounding bound) and shrink U - L by γ per sweep
// wherever the rounding floor allows. A node is certainly FR if L > 0, certainly not FR
// if U ≤ 0 (certainly infeasible if U < 0), undecided otherwise.

struct IntervalOptions {
  int max_sweeps = 50;      // tightening sweeps after the initial bracket
  double target_width = 0;  // stop early once max(U - L) ≤ this (0: 4ε/(1-γ))
  bool until_decided = true;  // stop early once a sweep decides no further sign (L > 0 or
                              // U ≤ 0): later sweeps only tighten the certified error
};

struct IntervalResult {
  std::vector<double> L, U;       // num_nodes + 2 entries
  double beta = 0;                // half-width of the initial bracket
  bool bracket_verified = false;  // D*L_0 ≥ L_0 and D*U_0 ≤ U_0 held at every free node
  std::int64_t bracket_violations = 0;
  int sweeps = 0;
  double max_width = 0;  // max(U - L) over free nodes
  std::int64_t certain_fr = 0, certain_infeasible = 0, certain_not_fr = 0, undecided = 0;
  double undecided_volume = 0;
  double max_deviation = 0;  // max_i max(F_i - L_i, U_i - F_i): certified ‖F - F*‖∞
};
/// With `policy`, brackets F^π (D^π is monotone too) instead of F*.
IntervalResult CertifyIntervals(const SuccessorTable& t, double gamma, const std::vector<double>& F,
                                Semantics sem, const IntervalOptions& options,
                                const std::vector<std::int32_t>* policy = nullptr);

// ---------------------------------------------------------------------------------------
// The paper's properties.

/// max over `pairs` seeded random pairs (F1, F2) of ‖D F1 - D F2‖∞ / ‖F1 - F2‖∞, for the risky
/// Bellman operator and for D^π (π = `policy`); pairs are uniform in [-1, 1] on free nodes and
/// small perturbations of `F`.
struct ContractionResult {
  double max_ratio_bellman = 0, max_ratio_policy = 0;
  double max_excess = 0;  // max(‖DF1 - DF2‖ - γ‖F1 - F2‖) over all pairs and both operators
  int pairs = 0;
  std::string kernel;  // D*'s: "columns" where the solve's default kernel is the column sweep
};
ContractionResult CheckContraction(const SuccessorTable& t, double gamma,
                                   const std::vector<double>& F,
                                   const std::vector<std::int32_t>& policy, Semantics sem,
                                   int pairs, std::uint64_t seed);

/// Every stored successor of a free node is a probability distribution over nodes and sinks:
/// its K indices in [0, num_nodes + 2), its weights finite and ≥ 0, summing to 1 within
/// 4Kε. That makes D* and D^π γ-contractions in the sup norm (each is γ times an average
/// plus a constant), the premise of the certified bound, for every pair at once; the
/// contraction pairs test it only on samples.
struct StencilCheck {
  std::int64_t pairs = 0;        // (free node, action) pairs read
  std::int64_t bad_index = 0;    // pairs naming an index outside the value array
  std::int64_t bad_weight = 0;   // pairs with a weight < 0 or not finite
  std::int64_t bad_sum = 0;      // pairs whose weights' sum is off 1 by more than 4Kε
  double max_sum_error = 0;      // max |Σ w - 1| over the pairs
  std::int64_t worst_node = -1;  // the lowest node with a bad pair, else -1
};
StencilCheck CheckStencils(const SuccessorTable& t);

/// Forward invariance of {F^π > 0}: for every node with F^π > 0, Q(x, π(x)) > 0 (the
/// policy's successor expectation stays in the region), and how many also keep every
/// stencil corner of positive weight inside the region or the goal (support invariance).
struct InvarianceResult {
  std::int64_t region_nodes = 0;
  std::int64_t violations = 0;     // Q(x, π(x)) ≤ ε
  std::int64_t support_leaks = 0;  // some successor node with w > 0 is outside the region
  std::int64_t worst_node = -1;
  double min_q = 1;
};
InvarianceResult CheckInvariance(const SuccessorTable& t, const std::vector<double>& Fpi,
                                 const std::vector<std::int32_t>& policy, Semantics sem,
                                 double zero_tol);

/// Greedy consistency of a stored policy with F: the number of free nodes where
/// Q(x, π(x)) < max_a Q(x, a) - ε (and bad action indices).
struct GreedyResult {
  std::int64_t not_greedy = 0, bad_index = 0;
  double max_gap = 0;
  std::int64_t worst_node = -1;
};
GreedyResult CheckGreedy(const SuccessorTable& t, const std::vector<double>& F,
                         const std::vector<std::int32_t>& policy, Semantics sem);

/// Wilson score interval for k successes in n trials at normal quantile z (1.96 ↔ 95 %).
struct Interval {
  double lo, hi;
};
Interval WilsonInterval(std::int64_t k, std::int64_t n, double z = 1.959963984540054);

}  // namespace frdp::verify
