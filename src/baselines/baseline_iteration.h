// What the baselines' certificates (FPI's G, discounted HJ V_h, the penalty value V_p) share:
// a fixed point of a per-node Bellman-type update on the same successor table as F, solved
// by certified value iteration, with its greedy policy.
#pragma once

#include <cstdint>
#include <limits>
#include <string>
#include <vector>

#include "common/error.h"
#include "dynamics/successors.h"
#include "solve/q_value.h"
#include "solve/solver.h"
#include "solve/sweep_loop.h"

namespace frdp::baselines {

/// Fixed-point iteration of a per-node update `value(X, i, &action)` on the free nodes from
/// X, Gauss–Seidel or Jacobi as options.method, certified by one Jacobi application (the
/// update is a γ-contraction in every use here); `policy` is the action the update reports
/// at the fixed point.
template <typename Update>
FrSolution SolveGreedyFixedPoint(const SuccessorTable& t, double gamma, std::vector<double> X,
                                 const SolverOptions& opt, const SweepObserver& observer,
                                 const Update& value) {
  std::string why;
  FRDP_THROW_UNLESS(opt.IsValid(&why), "solver options: " + why);
  FRDP_THROW_UNLESS(gamma > 0 && gamma < 1, Str("gamma must be in (0, 1), got ", gamma));
  FrSolution s;
  s.summary = CertifiedFixedPoint(
      t, gamma, opt, X, [&](const double* Y, std::int64_t i) { return value(Y, i, nullptr); },
      observer);
  s.policy.assign(t.num_nodes(), -1);
  for (std::int64_t i : t.free_nodes()) {
    int a = 0;
    value(X.data(), i, &a);
    s.policy[i] = a;
  }
  s.F = std::move(X);
  return s;
}

/// min_u E[X(x') | x, u] at free node i; `*best` (if given) receives the first minimiser.
inline double MinExpectedQ(const SuccessorTable& t, const double* X, std::int64_t i, int* best) {
  double q = std::numeric_limits<double>::infinity();
  for (int a = 0; a < t.num_actions(); ++a) {
    const double qa = QValue(t, X, i, a, Semantics::kExpected);
    if (qa < q) {
      q = qa;
      if (best) *best = a;
    }
  }
  return q;
}

}  // namespace frdp::baselines
