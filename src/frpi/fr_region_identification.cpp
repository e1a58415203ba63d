#include "frpi/fr_region_identification.h"

#include <Eigen/Sparse>
#include <Eigen/UmfPackSupport>
#include <chrono>

#include "common/error.h"
#include "solve/q_value.h"

namespace frdp {

std::vector<double> PolicySystem::TerminalValues() const {
  return frdp::TerminalValues(*table, goal_value, violation_value);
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

bool EvaluationOptions::UsesDirect(std::int64_t free_nodes) const {
  if (evaluation != Evaluation::kAuto) return evaluation == Evaluation::kDirect;
  return solver.semantics == Semantics::kExpected && free_nodes <= direct_max_free_nodes;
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

// (I - γ P_π) X_free = b + γ Σ_{terminal targets} w X_terminal on the free nodes, by one
// sparse LU (UMFPACK); terminal nodes and sinks keep the values X holds on entry.
void SolveLinearSystem(const PolicySystem& sys, std::vector<double>& X) {
  const SuccessorTable& t = *sys.table;
  const std::vector<std::int32_t>& policy = *sys.policy;
  const double gamma = sys.gamma;
  const std::int64_t nf = static_cast<std::int64_t>(t.free_nodes().size());
  std::vector<std::int64_t> pos(t.num_nodes(), -1);
  for (std::int64_t k = 0; k < nf; ++k) pos[t.free_nodes()[k]] = k;
  std::vector<Eigen::Triplet<double>> trip;
  trip.reserve(nf * (t.stencil_size() + 1));
  Eigen::VectorXd rhs = Eigen::VectorXd::Zero(nf);
  std::vector<std::int32_t> sidx(t.stencil_size());
  std::vector<double> sw(t.stencil_size());
  for (std::int64_t k = 0; k < nf; ++k) {
    const std::int64_t i = t.free_nodes()[k];
    trip.emplace_back(k, k, 1.0);
    if (sys.rhs) rhs[k] = (*sys.rhs)[i];
    t.PairStencil(i, policy[i], sidx.data(), sw.data());
    for (int j = 0; j < t.stencil_size(); ++j) {
      const double w = sw[j];
      if (w == 0) continue;
      const std::int32_t target = sidx[j];
      if (target < t.num_nodes() && pos[target] >= 0) {
        trip.emplace_back(k, pos[target], -gamma * w);
      } else {
        rhs[k] += gamma * w * X[target];
      }
    }
  }
  Eigen::SparseMatrix<double> A(nf, nf);
  A.setFromTriplets(trip.begin(), trip.end());
  A.makeCompressed();
  Eigen::UmfPackLU<Eigen::SparseMatrix<double>> lu;
  lu.compute(A);
  FRDP_THROW_UNLESS(lu.info() == Eigen::Success,
                    "direct policy evaluation: UMFPACK factorisation failed");
  const Eigen::VectorXd x = lu.solve(rhs);
  FRDP_THROW_UNLESS(lu.info() == Eigen::Success, "direct policy evaluation: UMFPACK solve failed");
  for (std::int64_t k = 0; k < nf; ++k) X[t.free_nodes()[k]] = x[k];
}

// The certified loop (solve/sweep_loop.h) on T X = b + γ Q_X(x, π(x)) from the warm start X,
// the semantics a constant so that Q's inner loop is the same as the F* solver's.
template <Semantics kSem>
SolveSummary Iterate(const PolicySystem& sys, const EvaluationOptions& o, std::vector<double>& X,
                     const SweepObserver& observer) {
  std::string why;
  FRDP_THROW_UNLESS(o.solver.IsValid(&why), "solver options: " + why);
  const SuccessorTable& t = *sys.table;
  ResetTerminals(sys, X);
  BlockGaussSeidel gs(t, o.parallel_blocks);
  std::vector<double> next;
  SweepLoopHooks hooks;
  hooks.on_values = observer;
  SolveSummary s;
  CertifiedSweepLoop(
      o.solver, s, X, next,
      [&](std::vector<double>& Y) {
        return gs(Y,
                  [&](const auto& read, std::int64_t i) { return sys.ApplyRead(read, i, kSem); });
      },
      [&](const std::vector<double>& Y, std::vector<double>& out) {
        return ApplyOnFreeNodes(
            t, Y, out, [&](const double* Z, std::int64_t i) { return sys.Apply(Z, i, kSem); });
      },
      hooks);
  return s;
}

}  // namespace

SolveSummary EvaluatePolicy(const PolicySystem& sys, const EvaluationOptions& o,
                            std::vector<double>& X, const SweepObserver& observer) {
  CheckSystem(sys);
  const SuccessorTable& t = *sys.table;
  const Semantics sem = o.solver.semantics;
  const bool direct = o.UsesDirect(static_cast<std::int64_t>(t.free_nodes().size()));
  FRDP_THROW_UNLESS(sem == Semantics::kExpected || (!sys.rhs && !direct),
                    "policy evaluation of V and FRPI use expected semantics only (the sure "
                    "semantics is not a linear system); drop --semantics sure");
  const auto start = std::chrono::steady_clock::now();
  SolveSummary s;
  if (direct) {
    const auto apply = [&](const double* Y, std::int64_t i) { return sys.Apply(Y, i); };
    X = sys.TerminalValues();
    SolveLinearSystem(sys, X);
    std::vector<double> next;
    s.residual = ApplyOnFreeNodes(t, X, next, apply);  // the certifying application
    s.sweeps = 1;
    s.direct = true;
    s.termination = Termination::kConverged;
    if (!o.keep_lu_solution) X.swap(next);
    if (observer) observer(X);
  } else {
    s = sem == Semantics::kExpected ? Iterate<Semantics::kExpected>(sys, o, X, observer)
                                    : Iterate<Semantics::kSure>(sys, o, X, observer);
  }
  // ‖T X - X*‖ ≤ γ/(1-γ) r for the returned T X; the LU solution X itself: ‖X - X*‖ ≤ r/(1-γ).
  const bool lu_solution = direct && o.keep_lu_solution;
  s.bound = lu_solution ? s.residual / (1 - sys.gamma) : sys.gamma / (1 - sys.gamma) * s.residual;
  s.seconds = SecondsSince(start);
  return s;
}

}  // namespace frdp
