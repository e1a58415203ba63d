// The certified fixed-point loop every iterative solve in frdp runs (F*, F^π and V^π, eq. 8's
// V*, the baselines' certificates), and its node-order building blocks.
//
// The operator T is a γ-contraction. Jacobi applies it and stops at ‖T X - X‖∞ ≤ tol.
// Gauss–Seidel sweeps in place; whenever a sweep changes X by at most a threshold (tol at
// first, halved after each failed attempt) one Jacobi application certifies: its change is
// the residual r and its output is kept, so ‖returned X - fixed point‖∞ ≤ γ/(1-γ)·r. If
// max_sweeps runs out, a last Jacobi application certifies whatever X is. Every operator
// application counts as a sweep.
//
//   SweepLoopHooks hooks;
//   hooks.on_values = [&](const std::vector<double>& X) { trace(X); };
//   CertifiedSweepLoop(opt, summary, X, next, gs, jacobi, hooks);
#pragma once

#include <algorithm>
#include <cmath>
#include <cstdint>
#include <functional>
#include <vector>

#include "dynamics/successors.h"
#include "solve/q_value.h"
#include "solve/solver.h"

namespace frdp {

struct SweepLoopHooks {
  /// After each loop step's main sweep (GS or Jacobi, not the certifying applications),
  /// with its change ‖X_{k+1} - X_k‖∞ and the sweep count so far.
  std::function<void(double change, std::int64_t sweeps)> on_sweep;
  /// After every operator application (certifying ones included), with the current X.
  std::function<void(const std::vector<double>& X)> on_values;
};

/// `gs(X)`: one Gauss–Seidel sweep in place, returns its change. `jacobi(X, out)`: out = T X,
/// returns ‖out - X‖∞. `Summary` has termination, sweeps and residual (SolveSummary,
/// SweepSummary); they are set here, the bound is the caller's.
template <typename Summary, typename GsSweep, typename JacobiApply>
void CertifiedSweepLoop(const SolverOptions& opt, Summary& sum, std::vector<double>& X,
                        std::vector<double>& next, GsSweep&& gs, JacobiApply&& jacobi,
                        const SweepLoopHooks& hooks = {}) {
  auto certify = [&]() {
    sum.residual = jacobi(X, next);
    ++sum.sweeps;
    X.swap(next);
    if (hooks.on_values) hooks.on_values(X);
    return sum.residual <= opt.tol;
  };
  double certify_below = opt.tol;
  bool converged = false;
  while (!converged && sum.sweeps < opt.max_sweeps) {
    double change;
    if (opt.method == Method::kJacobi) {
      converged = certify();
      change = sum.residual;
    } else {
      change = gs(X);
      ++sum.sweeps;
      if (hooks.on_values) hooks.on_values(X);
      if (change <= certify_below) {
        converged = certify();
        certify_below = std::min(change, certify_below) / 2;
      }
    }
    if (hooks.on_sweep) hooks.on_sweep(change, sum.sweeps);
  }
  if (!converged) certify();
  sum.termination = converged ? Termination::kConverged : Termination::kMaxSweeps;
}

/// One serial Gauss–Seidel sweep X[i] ← update(X.data(), i) over the free nodes in order;
/// returns its change.
template <typename Update>
double GaussSeidelOnFreeNodes(const SuccessorTable& t, std::vector<double>& X,
                              const Update& update) {
  double change = 0;
  for (std::int64_t i : t.free_nodes()) {
    const double v = update(X.data(), i);
    change = std::max(change, std::abs(v - X[i]));
    X[i] = v;
  }
  return change;
}

/// The loop on a per-node update over the free nodes: serial Gauss–Seidel or parallel
/// Jacobi as opt.method.
template <typename Summary, typename Update>
void CertifiedNodeSweeps(const SuccessorTable& t, const SolverOptions& opt, Summary& sum,
                         std::vector<double>& X, const Update& update,
                         const SweepLoopHooks& hooks = {}) {
  std::vector<double> next;
  CertifiedSweepLoop(
      opt, sum, X, next, [&](std::vector<double>& Y) { return GaussSeidelOnFreeNodes(t, Y, update); },
      [&](const std::vector<double>& Y, std::vector<double>& out) {
        return ApplyOnFreeNodes(t, Y, out, update);
      },
      hooks);
}

}  // namespace frdp
