#include "frpi/evaluation.h"

#include <algorithm>
#include <chrono>
#include <cmath>
#include <limits>

#include "common/error.h"
#include "solve/q_value.h"
#include "solve/sweep_loop.h"

namespace frdp {

std::vector<double> PolicySystem::TerminalValues() const {
  const SuccessorTable& t = *table;
  std::vector<double> X(t.num_nodes() + 2, 0.0);
  for (std::int64_t i = 0; i < t.num_nodes(); ++i) {
    if (t.kind(i) == NodeKind::kGoal) X[i] = goal_value;
    if (t.kind(i) == NodeKind::kViolation) X[i] = violation_value;
  }
  X[t.goal_sink()] = goal_value;
  X[t.violation_sink()] = violation_value;
  return X;
}

double PolicySystem::Apply(const double* X, std::int64_t i) const {
  const double b = rhs ? (*rhs)[i] : 0.0;
  return b + gamma * QValue(*table, X, i, (*policy)[i], Semantics::kExpected);
}

PolicySystem FrSystem(const SuccessorTable& t, double gamma,
                      const std::vector<std::int32_t>& policy) {
  return PolicySystem{&t, gamma, &policy, nullptr, 1.0, -1.0};
}

std::vector<double> PolicyReward(const SuccessorTable& t, const std::vector<std::int32_t>& policy) {
  std::vector<double> r(t.num_nodes(), 0.0);
  for (std::int64_t i : t.free_nodes()) r[i] = t.reward(i, policy[i]);
  return r;
}

namespace {

void CheckSystem(const PolicySystem& sys) {
  const SuccessorTable& t = *sys.table;
  FRDP_THROW_UNLESS(sys.gamma > 0 && sys.gamma < 1,
                    Str("gamma must be in (0, 1), got ", sys.gamma));
  FRDP_THROW_UNLESS(static_cast<std::int64_t>(sys.policy->size()) == t.num_nodes(),
                    Str("policy has ", sys.policy->size(), " entries, expected ", t.num_nodes()));
  for (std::int64_t i : t.free_nodes())
    FRDP_THROW_UNLESS((*sys.policy)[i] >= 0 && (*sys.policy)[i] < t.num_actions(),
                      Str("policy action ", (*sys.policy)[i], " at node ", i, " is not in [0, ",
                          t.num_actions(), ")"));
}

double JacobiApply(const PolicySystem& sys, const std::vector<double>& X,
                   std::vector<double>& out) {
  return ApplyOnFreeNodes(*sys.table, X, out,
                          [&](const double* Y, std::int64_t i) { return sys.Apply(Y, i); });
}

// The certified loop (solve/sweep_loop.h) on a per-node update, Jacobi or serial
// Gauss–Seidel as opt.method; `observer` (may be empty) sees every sweep.
template <typename Update>
SweepSummary CertifiedSweeps(const SuccessorTable& t, double gamma, const SolverOptions& opt,
                             std::vector<double>& X, const Update& update,
                             const SweepObserver& observer) {
  SweepSummary s;
  SweepLoopHooks hooks;
  hooks.on_values = observer;
  CertifiedNodeSweeps(t, opt, s, X, update, hooks);
  s.bound = gamma / (1 - gamma) * s.residual;
  return s;
}

// Terminal entries of a warm start are overwritten with the system's terminal values.
void ResetTerminals(const PolicySystem& sys, std::vector<double>& X) {
  const SuccessorTable& t = *sys.table;
  if (static_cast<std::int64_t>(X.size()) != t.num_nodes() + 2) {
    X = sys.TerminalValues();
    return;
  }
  const std::vector<double> term = sys.TerminalValues();
  for (std::int64_t i = 0; i < t.num_nodes() + 2; ++i)
    if (i >= t.num_nodes() || t.kind(i) != NodeKind::kFree) X[i] = term[i];
}

}  // namespace

SweepSummary IterateSystem(const PolicySystem& sys, const SolverOptions& opt,
                           std::vector<double>& X, const SweepObserver& observer) {
  CheckSystem(sys);
  std::string why;
  FRDP_THROW_UNLESS(opt.IsValid(&why), "solver options: " + why);
  FRDP_THROW_UNLESS(opt.semantics == Semantics::kExpected,
                    "policy evaluation of V and FRPI use expected semantics only (the sure "
                    "semantics is not a linear system); drop --semantics sure");
  const auto start = std::chrono::steady_clock::now();
  ResetTerminals(sys, X);
  SweepSummary s = CertifiedSweeps(
      *sys.table, sys.gamma, opt, X,
      [&](const double* Y, std::int64_t i) { return sys.Apply(Y, i); }, observer);
  s.seconds = SecondsSince(start);
  return s;
}

SweepSummary SolveSystemDirect(const PolicySystem& sys, std::vector<double>& X) {
  CheckSystem(sys);
  const auto start = std::chrono::steady_clock::now();
  X = sys.TerminalValues();
  SolvePolicyLinearSystem(*sys.table, sys.gamma, *sys.policy, sys.rhs, X);
  SweepSummary s;
  std::vector<double> next;
  s.residual = JacobiApply(sys, X, next);
  X.swap(next);
  s.sweeps = 1;
  s.direct = true;
  s.termination = Termination::kConverged;
  s.bound = sys.gamma / (1 - sys.gamma) * s.residual;
  s.seconds = SecondsSince(start);
  return s;
}

GreedyChoice RegionWiseGreedy(const SuccessorTable& t, double gamma, const double* F,
                              const double* V, std::int64_t i, double zero_tol, double v_tie,
                              int current) {
  const int A = t.num_actions();
  auto qv = [&](int a) {
    return t.reward(i, a) + gamma * QValue(t, V, i, a, Semantics::kExpected);
  };
  // The F-ties tolerance: two estimates within zero_tol of the truth differ by ≤ 2 zero_tol.
  const double f_tie = 2 * zero_tol + 4 * std::numeric_limits<double>::epsilon();
  GreedyChoice c;
  double qf[64];
  std::vector<double> qf_heap;
  double* q = qf;
  if (A > 64) {
    qf_heap.resize(A);
    q = qf_heap.data();
  }
  double qf_max = -std::numeric_limits<double>::infinity();
  for (int a = 0; a < A; ++a) {
    q[a] = QValue(t, F, i, a, Semantics::kExpected);
    qf_max = std::max(qf_max, q[a]);
  }
  c.in_region = F[i] > zero_tol;
  auto admissible = [&](int a) { return c.in_region ? q[a] > zero_tol : q[a] >= qf_max - f_tie; };
  if (c.in_region) {
    bool any = false;
    for (int a = 0; a < A && !any; ++a) any = q[a] > zero_tol;
    if (!any) c.in_region = false;
  }
  double best = -std::numeric_limits<double>::infinity();
  for (int a = 0; a < A; ++a) {
    if (!admissible(a)) continue;
    const double v = qv(a);
    if (v > best) {
      best = v;
      c.action = a;
    }
  }
  c.value = best;
  if (current >= 0 && current < A && current != c.action && admissible(current)) {
    const double v = qv(current);
    if (v >= best - v_tie) {
      c.action = current;
      c.value = v;
    }
  }
  return c;
}

std::vector<double> SolveFeasibleReachableBellman(const SuccessorTable& t, double gamma,
                                                  const std::vector<double>& F_star,
                                                  double zero_tol, double goal_value,
                                                  double violation_value, const SolverOptions& opt,
                                                  SweepSummary* summary) {
  FRDP_THROW_UNLESS(gamma > 0 && gamma < 1, Str("gamma must be in (0, 1), got ", gamma));
  FRDP_THROW_UNLESS(static_cast<std::int64_t>(F_star.size()) == t.num_nodes() + 2,
                    Str("F* has ", F_star.size(), " entries, expected ", t.num_nodes() + 2));
  const auto start = std::chrono::steady_clock::now();
  std::vector<std::int32_t> none(t.num_nodes(), 0);
  PolicySystem term{&t, gamma, &none, nullptr, goal_value, violation_value};
  std::vector<double> V = term.TerminalValues();
  // (T V)(x) = Q_V of the region-wise greedy action: a max over a fixed (F*-determined)
  // action set per node, hence a γ-contraction; Gauss–Seidel with a certifying Jacobi step.
  SolverOptions gs = opt;
  gs.method = Method::kGaussSeidel;
  SweepSummary s = CertifiedSweeps(
      t, gamma, gs, V,
      [&](const double* X, std::int64_t i) {
        return RegionWiseGreedy(t, gamma, F_star.data(), X, i, zero_tol, 0, -1).value;
      },
      SweepObserver());
  s.seconds = SecondsSince(start);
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
