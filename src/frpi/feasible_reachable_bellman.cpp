#include "frpi/feasible_reachable_bellman.h"

#include "common/error.h"
#include "frpi/region_wise_improvement.h"
#include "solve/sweep_loop.h"

namespace frdp {

std::vector<double> SolveFeasibleReachableBellman(const SuccessorTable& t, double gamma,
                                                  const std::vector<double>& F_star,
                                                  double zero_tol, double goal_value,
                                                  double violation_value, const SolverOptions& opt,
                                                  SolveSummary* summary) {
  FRDP_THROW_UNLESS(gamma > 0 && gamma < 1, Str("gamma must be in (0, 1), got ", gamma));
  FRDP_THROW_UNLESS(static_cast<std::int64_t>(F_star.size()) == t.num_nodes() + 2,
                    Str("F* has ", F_star.size(), " entries, expected ", t.num_nodes() + 2));
  std::vector<double> V = TerminalValues(t, goal_value, violation_value);
  // (T V)(x) = Q_V of the region-wise greedy action: a max over a fixed (F*-determined)
  // action set per node, hence a γ-contraction; Gauss–Seidel with a certifying Jacobi step.
  SolverOptions gs = opt;
  gs.method = Method::kGaussSeidel;
  const SolveSummary s = CertifiedFixedPoint(t, gamma, gs, V, [&](const double* X, std::int64_t i) {
    return RegionWiseGreedy(t, gamma, F_star.data(), X, i, zero_tol, 0, -1).value;
  });
  if (summary) *summary = s;
  return V;
}

std::vector<std::int32_t> FeasibleReachableBellmanPolicy(const SuccessorTable& t, double gamma,
                                                         const std::vector<double>& F_star,
                                                         const std::vector<double>& V_star,
                                                         double zero_tol) {
  FRDP_THROW_UNLESS(static_cast<std::int64_t>(F_star.size()) == t.num_nodes() + 2 &&
                        static_cast<std::int64_t>(V_star.size()) == t.num_nodes() + 2,
                    Str("F* and V* need ", t.num_nodes() + 2, " entries, got ", F_star.size(),
                        " and ", V_star.size()));
  std::vector<std::int32_t> policy(t.num_nodes(), -1);
  for (std::int64_t i : t.free_nodes())
    policy[i] = RegionWiseGreedy(t, gamma, F_star.data(), V_star.data(), i, zero_tol, 0, -1).action;
  return policy;
}

}  // namespace frdp
