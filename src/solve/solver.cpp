#include "solve/solver.h"

#include <Eigen/Sparse>
#include <Eigen/UmfPackSupport>
#include <algorithm>
#include <chrono>
#include <cmath>
#include <cstdio>

#include "common/error.h"
#include "solve/column_sweep.h"
#include "solve/sweep_loop.h"

namespace frdp {

bool SolverOptions::IsValid(std::string* why) const {
  if (!(tol > 0 && std::isfinite(tol))) {
    *why = Str("tol must be a finite number > 0, got ", tol);
    return false;
  }
  if (max_sweeps < 1) {
    *why = Str("max_sweeps must be >= 1, got ", max_sweeps);
    return false;
  }
  return true;
}

namespace {

// Block Gauss–Seidel: the free nodes are cut into kGsBlocks contiguous blocks (a number that
// does not depend on the thread count, so results are identical for any number of threads).
// Within a block the update is in place, node by node, as in Gauss–Seidel; values of other
// blocks are read from the previous sweep. Blocks run in parallel.
constexpr int kGsBlocks = 16;
constexpr std::int64_t kMinNodesPerBlock = 1024;  // smaller problems: one block, plain GS

// Reads node j from the in-place array if j is in the current block, else from the snapshot.
struct BlockReader {
  const double* current;
  const double* previous;
  std::int64_t lo, hi;
  double operator()(std::int32_t j) const { return (j >= lo && j < hi) ? current[j] : previous[j]; }
};

// The loop of solve/sweep_loop.h on values F in whatever layout the path keeps them, with
// the per-sweep change history and progress.
template <typename GsSweep, typename JacobiApply>
void SweepLoop(const SolverOptions& opt, Progress& progress, SolveSummary& sum,
               std::vector<double>& F, std::vector<double>& next, GsSweep gs,
               JacobiApply jacobi) {
  SweepLoopHooks hooks;
  hooks.on_sweep = [&](double change, std::int64_t sweeps) {
    sum.history.push_back(change);
    if (progress.enabled()) {
      char detail[64];
      std::snprintf(detail, sizeof detail, "sweeps, change %.3g", change);
      progress.Update(sweeps, detail);
    }
  };
  CertifiedSweepLoop(opt, sum, F, next, gs, jacobi, hooks);
}

void CheckArguments(const SolverOptions& opt, double gamma) {
  std::string why;
  FRDP_THROW_UNLESS(opt.IsValid(&why), "solver options: " + why);
  FRDP_THROW_UNLESS(gamma > 0 && gamma < 1, Str("gamma must be in (0, 1), got ", gamma));
}

void Finish(double gamma, std::chrono::steady_clock::time_point start, Progress& progress,
            SolveSummary& sum) {
  sum.bound = gamma / (1 - gamma) * sum.residual;
  sum.seconds = SecondsSince(start);
  char detail[96];
  std::snprintf(detail, sizeof detail, "%lld sweeps, residual %.3g", static_cast<long long>(sum.sweeps),
                sum.residual);
  progress.End(detail);
}

// Shared iteration for D* and D^π in node order. `value(read, i)` is γ·Q at node i for the
// operator, reading values through `read(j)`; `jacobi(F, out)` applies the operator to all
// nodes and returns the change.
template <typename NodeValue, typename JacobiApply>
FrSolution Iterate(const SuccessorTable& t, double gamma, const SolverOptions& opt,
                   Progress& progress, const std::string& what, NodeValue value,
                   JacobiApply jacobi) {
  CheckArguments(opt, gamma);
  const auto start = std::chrono::steady_clock::now();
  FrSolution s;
  SolveSummary& sum = s.summary;
  sum.kernel = "scalar";
  std::vector<double> F = t.InitialValues(), next, previous;
  // Block boundaries: chunk k of the free-node list covers nodes [node_lo[k], node_lo[k+1]).
  const std::int64_t nf = static_cast<std::int64_t>(t.free_nodes().size());
  const int blocks = nf >= kGsBlocks * kMinNodesPerBlock ? kGsBlocks : 1;
  std::vector<std::int64_t> chunk(blocks + 1), node_lo(blocks + 1);
  for (int b = 0; b <= blocks; ++b) {
    chunk[b] = nf * b / blocks;
    node_lo[b] = b == blocks ? t.num_nodes() + 2 : (nf ? t.free_nodes()[chunk[b]] : 0);
  }
  if (blocks == 1) node_lo[0] = 0;
  progress.Begin(what);
  auto gs = [&](std::vector<double>& F) {
    double change = 0;
    previous = F;
#pragma omp parallel for schedule(dynamic, 1) reduction(max : change)
    for (int b = 0; b < blocks; ++b) {
      const BlockReader read{F.data(), previous.data(), node_lo[b], node_lo[b + 1]};
      for (std::int64_t k = chunk[b]; k < chunk[b + 1]; ++k) {
        const std::int64_t i = t.free_nodes()[k];
        const double v = value(read, i);
        change = std::max(change, std::abs(v - previous[i]));
        F[i] = v;
      }
    }
    return change;
  };
  SweepLoop(opt, progress, sum, F, next, gs, jacobi);
  Finish(gamma, start, progress, sum);
  s.F = std::move(F);
  return s;
}

// D* by the column sweep (solve/column_sweep.h): values kept transposed for the whole
// solve; the same loop and stopping rule as Iterate.
FrSolution IterateColumns(const SuccessorTable& t, double gamma, const SolverOptions& opt,
                          Progress& progress, const std::string& what) {
  CheckArguments(opt, gamma);
  const auto start = std::chrono::steady_clock::now();
  FrSolution s;
  SolveSummary& sum = s.summary;
  const ColumnSweep cs(t, opt.semantics, opt.simd);
  sum.kernel = "columns/" + ToString(cs.level());
  std::vector<double> F(cs.column_values()), next(cs.column_values()), previous;
  {
    const std::vector<double> F0 = t.InitialValues();  // not kept: one array less at peak
    cs.ToColumns(F0.data(), F.data());
  }
  const std::int64_t nf = static_cast<std::int64_t>(t.free_nodes().size());
  const int blocks =
      nf >= kGsBlocks * kMinNodesPerBlock && cs.columns() >= kGsBlocks ? kGsBlocks : 1;
  if (blocks > 1) previous.resize(cs.column_values());
  std::int64_t gs_sweeps = 0;
  progress.Begin(what);
  SweepLoop(
      opt, progress, sum, F, next,
      [&](std::vector<double>& X) {
        // Symmetric Gauss–Seidel: the order alternates, so that values propagate forwards
        // and backwards along both the columns and the rows.
        const bool reverse = (gs_sweeps++ % 2) == 1;
        return cs.GaussSeidel(gamma, X.data(), previous.data(), blocks, reverse);
      },
      [&](const std::vector<double>& X, std::vector<double>& out) {
        return cs.Jacobi(gamma, X.data(), out.data());
      });
  Finish(gamma, start, progress, sum);
  next = {};
  previous = {};
  s.F.resize(t.num_nodes() + 2);
  cs.FromColumns(F.data(), s.F.data());
  s.F[t.goal_sink()] = 1.0;  // the sinks, as InitialValues has them
  s.F[t.violation_sink()] = -1.0;
  return s;
}

}  // namespace

FrSolution SolveRiskyBellman(const SuccessorTable& t, double gamma, const SolverOptions& opt,
                             Progress& progress) {
  const Semantics sem = opt.semantics;
  const bool columns = opt.kernel == SweepKernel::kColumns ||
                       (opt.kernel == SweepKernel::kAuto && ColumnSweep::PreferredByDefault(t));
  FRDP_THROW_UNLESS(!columns || ColumnSweep::Applies(t),
                    "solver kernel 'columns' needs a translation-invariant successor table with the "
                    "drift-free axes leading (and at most one periodic one trailing); use "
                    "--kernel auto or scalar");
  const std::string what = "risky Bellman " + ToString(opt.method);
  FrSolution s =
      columns ? IterateColumns(t, gamma, opt, progress, what)
              : Iterate(
                    t, gamma, opt, progress, what,
                    [&](const auto& read, std::int64_t i) {
                      return gamma * MaxQRead(t, read, i, sem, nullptr);
                    },
                    [&](const std::vector<double>& F, std::vector<double>& out) {
                      return ApplyRiskyBellman(t, gamma, F, out, sem);
                    });
  std::vector<double> scratch;
  ApplyRiskyBellman(t, gamma, s.F, scratch, sem, &s.policy);
  return s;
}

FrSolution EvaluatePolicy(const SuccessorTable& t, double gamma,
                          const std::vector<std::int32_t>& policy, const SolverOptions& opt,
                          Progress& progress) {
  FRDP_THROW_UNLESS(static_cast<std::int64_t>(policy.size()) == t.num_nodes(),
                    Str("policy has ", policy.size(), " entries, expected ", t.num_nodes()));
  for (std::int64_t i : t.free_nodes())
    FRDP_THROW_UNLESS(
        policy[i] >= 0 && policy[i] < t.num_actions(),
        Str("policy action ", policy[i], " at node ", i, " is not in [0, ", t.num_actions(), ")"));
  const Semantics sem = opt.semantics;
  FrSolution s = Iterate(
      t, gamma, opt, progress, "FR operator " + ToString(opt.method),
      [&](const auto& read, std::int64_t i) {
        return gamma * QValueRead(t, read, i, policy[i], sem);
      },
      [&](const std::vector<double>& F, std::vector<double>& out) {
        return ApplyFrOperator(t, gamma, policy, F, out, sem);
      });
  s.policy = policy;
  for (std::int64_t i = 0; i < t.num_nodes(); ++i)
    if (t.kind(i) != NodeKind::kFree) s.policy[i] = -1;
  return s;
}

void SolvePolicyLinearSystem(const SuccessorTable& t, double gamma,
                             const std::vector<std::int32_t>& policy, const std::vector<double>* b,
                             std::vector<double>& X) {
  FRDP_THROW_UNLESS(static_cast<std::int64_t>(policy.size()) == t.num_nodes(),
                    Str("policy has ", policy.size(), " entries, expected ", t.num_nodes()));
  FRDP_ASSERT(static_cast<std::int64_t>(X.size()) == t.num_nodes() + 2);
  const std::int64_t nf = static_cast<std::int64_t>(t.free_nodes().size());
  std::vector<std::int64_t> pos(t.num_nodes(), -1);
  for (std::int64_t k = 0; k < nf; ++k) pos[t.free_nodes()[k]] = k;
  // (I - γ P_π) X_free = b + γ Σ_{terminal targets} w X_terminal.
  std::vector<Eigen::Triplet<double>> trip;
  trip.reserve(nf * (t.stencil_size() + 1));
  Eigen::VectorXd rhs = Eigen::VectorXd::Zero(nf);
  std::vector<std::int32_t> sidx(t.stencil_size());
  std::vector<double> sw(t.stencil_size());
  for (std::int64_t k = 0; k < nf; ++k) {
    const std::int64_t i = t.free_nodes()[k];
    const int a = policy[i];
    FRDP_THROW_UNLESS(a >= 0 && a < t.num_actions(), Str("policy action ", a, " at node ", i,
                                                         " is not in [0, ", t.num_actions(), ")"));
    trip.emplace_back(k, k, 1.0);
    if (b) rhs[k] = (*b)[i];
    t.PairStencil(i, a, sidx.data(), sw.data());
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

std::vector<double> EvaluatePolicyDirect(const SuccessorTable& t, double gamma,
                                         const std::vector<std::int32_t>& policy) {
  std::vector<double> F = t.InitialValues();  // ±1 on terminal nodes and sinks
  SolvePolicyLinearSystem(t, gamma, policy, nullptr, F);
  return F;
}

}  // namespace frdp
