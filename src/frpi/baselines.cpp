#include "frpi/baselines.h"

#include <algorithm>
#include <chrono>
#include <cmath>
#include <limits>

#include "common/error.h"
#include "solve/q_value.h"
#include "solve/sweep_loop.h"

namespace frdp {
namespace {

// Fixed-point iteration of a per-node update `value(X, i, &action)` on the free nodes,
// Gauss–Seidel or Jacobi as options.method, certified by one Jacobi application (the
// update is a γ-contraction in every use here).
template <typename Update>
BaselineSolution Iterate(const SuccessorTable& t, double gamma, std::vector<double> X,
                         const SolverOptions& opt, const SweepObserver& observer, Update value) {
  std::string why;
  FRDP_THROW_UNLESS(opt.IsValid(&why), "solver options: " + why);
  FRDP_THROW_UNLESS(gamma > 0 && gamma < 1, Str("gamma must be in (0, 1), got ", gamma));
  const auto start = std::chrono::steady_clock::now();
  BaselineSolution s;
  SweepLoopHooks hooks;
  hooks.on_values = observer;
  CertifiedNodeSweeps(
      t, opt, s.summary, X,
      [&](const double* Y, std::int64_t i) { return value(Y, i, nullptr); }, hooks);
  s.summary.bound = gamma / (1 - gamma) * s.summary.residual;
  s.policy.assign(t.num_nodes(), -1);
  for (std::int64_t i : t.free_nodes()) {
    int a = 0;
    value(X.data(), i, &a);
    s.policy[i] = a;
  }
  s.X = std::move(X);
  s.summary.seconds = SecondsSince(start);
  return s;
}

std::vector<double> Terminals(const SuccessorTable& t, double goal, double violation) {
  std::vector<double> X(t.num_nodes() + 2, 0.0);
  for (std::int64_t i = 0; i < t.num_nodes(); ++i) {
    if (t.kind(i) == NodeKind::kGoal) X[i] = goal;
    if (t.kind(i) == NodeKind::kViolation) X[i] = violation;
  }
  X[t.goal_sink()] = goal;
  X[t.violation_sink()] = violation;
  return X;
}

}  // namespace

BaselineSolution SolveConstraintDecay(const SuccessorTable& t, double gamma,
                                      const SolverOptions& options, const SweepObserver& observer) {
  // G(x) = γ min_u E[G(x')]: the min of Q over actions.
  return Iterate(t, gamma, Terminals(t, 0.0, 1.0), options, observer,
                 [&](const double* G, std::int64_t i, int* best) {
                   double q = std::numeric_limits<double>::infinity();
                   for (int a = 0; a < t.num_actions(); ++a) {
                     const double qa = QValue(t, G, i, a, Semantics::kExpected);
                     if (qa < q) {
                       q = qa;
                       if (best) *best = a;
                     }
                   }
                   return gamma * q;
                 });
}

BaselineSolution SolveDiscountedHj(const SuccessorTable& t, double gamma,
                                   const std::vector<double>& h, const SolverOptions& options) {
  FRDP_THROW_UNLESS(static_cast<std::int64_t>(h.size()) == t.num_nodes(),
                    Str("h has ", h.size(), " entries, expected ", t.num_nodes()));
  double scale = 0;
  for (double v : h) scale = std::max(scale, std::abs(v));
  if (scale == 0) scale = 1;
  std::vector<double> X = Terminals(t, -scale, scale);
  for (std::int64_t i = 0; i < t.num_nodes(); ++i)
    if (t.kind(i) != NodeKind::kFree) X[i] = h[i];
  // V_h(x) = (1-γ) h(x) + γ max{h(x), min_u E[V_h(x')]}.
  return Iterate(t, gamma, std::move(X), options, nullptr,
                 [&](const double* Vh, std::int64_t i, int* best) {
                   double q = std::numeric_limits<double>::infinity();
                   for (int a = 0; a < t.num_actions(); ++a) {
                     const double qa = QValue(t, Vh, i, a, Semantics::kExpected);
                     if (qa < q) {
                       q = qa;
                       if (best) *best = a;
                     }
                   }
                   return (1 - gamma) * h[i] + gamma * std::max(h[i], q);
                 });
}

BaselineSolution SolvePenaltyValue(const SuccessorTable& t, double gamma, double penalty,
                                   double goal_value, const SolverOptions& options) {
  FRDP_THROW_UNLESS(penalty > 0 && std::isfinite(penalty),
                    Str("penalty must be a finite number > 0, got ", penalty));
  // V_p(x) = max_u r(x, u) + γ E[V_p(x')].
  return Iterate(t, gamma, Terminals(t, goal_value, -penalty), options, nullptr,
                 [&](const double* Vp, std::int64_t i, int* best) {
                   double q = -std::numeric_limits<double>::infinity();
                   for (int a = 0; a < t.num_actions(); ++a) {
                     const double qa =
                         t.reward(i, a) + gamma * QValue(t, Vp, i, a, Semantics::kExpected);
                     if (qa > q) {
                       q = qa;
                       if (best) *best = a;
                     }
                   }
                   return q;
                 });
}

double DefaultPenalty(const SuccessorTable& t, double gamma) {
  double m = 0;
  for (std::int64_t i : t.free_nodes())
    for (int a = 0; a < t.num_actions(); ++a) m = std::max(m, std::abs(t.reward(i, a)));
  return m > 0 ? m / (1 - gamma) : 1.0;
}

}  // namespace frdp
