// The certified fixed-point loop every iterative solve in frdp runs (F*, F^π and V^π, eq. 8's
// V*, the baselines' certificates), and its node-order building blocks: serial and block
// Gauss–Seidel sweeps over the free nodes, and terminal values.
//
// The operator T is a γ-contraction. Jacobi applies it and stops at ‖T X - X‖∞ ≤ tol.
// Gauss–Seidel sweeps in place; whenever a sweep changes X by at most a threshold (tol at
// first, halved after each failed attempt) one Jacobi application certifies: its change is
// the residual r and its output is kept, so ‖returned X - fixed point‖∞ ≤ γ/(1-γ)·r. If
// max_sweeps runs out, a last Jacobi application certifies whatever X is. Every operator
// application counts as a sweep. CertifiedLoop is the same rule on any storage (the float32
// column solve: float32 sweeps, float64 certifications, a stop where float32 stalls).
//
//   SweepLoopHooks hooks;
//   hooks.on_values = [&](const std::vector<double>& X) { trace(X); };
//   CertifiedSweepLoop(opt, summary, X, next, gs, jacobi, hooks);
#pragma once

#include <algorithm>
#include <chrono>
#include <cmath>
#include <cstdint>
#include <cstdio>
#include <functional>
#include <vector>

#include "common/progress.h"
#include "dynamics/successors.h"
#include "solve/q_value.h"
#include "solve/solver.h"

namespace frdp {

/// Called after every sweep with the current iterate (num_nodes + 2 values).
using SweepObserver = std::function<void(const std::vector<double>& X)>;

struct SweepLoopHooks {
  /// After each loop step's main sweep (GS or Jacobi, not the certifying applications),
  /// with its change ‖X_{k+1} - X_k‖∞ and the sweep count so far.
  std::function<void(double change, std::int64_t sweeps)> on_sweep;
  /// After every operator application (certifying ones included), with the current X.
  std::function<void(const std::vector<double>& X)> on_values;
};

/// Hooks recording each main sweep's change in sum.history and reporting it on `progress`
/// (SolveRiskyBellman's, and the distributed solve's).
inline SweepLoopHooks HistoryHooks(SolveSummary& sum, Progress& progress) {
  SweepLoopHooks hooks;
  hooks.on_sweep = [&sum, &progress](double change, std::int64_t sweeps) {
    sum.history.push_back(change);
    if (progress.enabled()) {
      char detail[64];
      std::snprintf(detail, sizeof detail, "sweeps, change %.3g", change);
      progress.Update(sweeps, detail);
    }
  };
  return hooks;
}

/// The loop on values in any storage. `gs()`: one Gauss–Seidel sweep of the iterate in
/// place, returns its change. `certify()`: one operator application to the iterate whose
/// output is what the solve returns (and, in float64, the next iterate), returns its change
/// r = ‖T X - X‖∞. `resolution` > 0: the iterate is stored at that resolution (float32), so
/// a sweep change at or below it also tries a certification, and once such a certification
/// fails to halve the residual of the previous one the loop stops as kPrecisionLimit (the
/// bound then is that of the residual reached, never of tol). Sets the summary's
/// termination, sweeps and residual; the bound is the caller's.
template <typename GsSweep, typename Certify>
void CertifiedLoop(const SolverOptions& opt, SolveSummary& sum, GsSweep&& gs, Certify&& certify,
                   const SweepLoopHooks& hooks = {}, double resolution = 0) {
  auto certify_step = [&]() {
    sum.residual = certify();
    ++sum.sweeps;
    return sum.residual <= opt.tol;
  };
  double certify_below = opt.tol;
  double last_floor_residual = HUGE_VAL;
  bool converged = false, stalled = false;
  while (!converged && !stalled && sum.sweeps < opt.max_sweeps) {
    double change;
    if (opt.method == Method::kJacobi) {
      converged = certify_step();
      change = sum.residual;
    } else {
      change = gs();
      ++sum.sweeps;
      if (change <= std::max(certify_below, resolution)) {
        converged = certify_step();
        if (!converged && change <= resolution) {
          stalled = sum.residual > 0.5 * last_floor_residual;
          last_floor_residual = std::min(last_floor_residual, sum.residual);
        }
        certify_below = std::min(change, certify_below) / 2;
      }
    }
    if (hooks.on_sweep) hooks.on_sweep(change, sum.sweeps);
  }
  if (!converged && !stalled) certify_step();
  sum.termination = converged ? Termination::kConverged
                    : stalled ? Termination::kPrecisionLimit
                              : Termination::kMaxSweeps;
}

/// The loop on float64 values X in whatever layout the path keeps them. `gs(X)`: one
/// Gauss–Seidel sweep in place, returns its change. `jacobi(X, out)`: out = T X, returns
/// ‖out - X‖∞; a certification keeps its output as X.
template <typename GsSweep, typename JacobiApply>
void CertifiedSweepLoop(const SolverOptions& opt, SolveSummary& sum, std::vector<double>& X,
                        std::vector<double>& next, GsSweep&& gs, JacobiApply&& jacobi,
                        const SweepLoopHooks& hooks = {}) {
  CertifiedLoop(
      opt, sum,
      [&]() {
        const double change = gs(X);
        if (hooks.on_values) hooks.on_values(X);
        return change;
      },
      [&]() {
        const double r = jacobi(X, next);
        X.swap(next);
        if (hooks.on_values) hooks.on_values(X);
        return r;
      },
      hooks);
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
template <typename Update>
void CertifiedNodeSweeps(const SuccessorTable& t, const SolverOptions& opt, SolveSummary& sum,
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

/// The certified fixed point of a γ-contraction given by a per-node update: the loop above
/// on X (a warm start, updated in place) with the bound γ/(1-γ)·r and the run time filled
/// in; `observer` (may be empty) sees every operator application.
template <typename Update>
SolveSummary CertifiedFixedPoint(const SuccessorTable& t, double gamma, const SolverOptions& opt,
                                 std::vector<double>& X, const Update& update,
                                 const SweepObserver& observer = {}) {
  const auto start = std::chrono::steady_clock::now();
  SolveSummary s;
  SweepLoopHooks hooks;
  hooks.on_values = observer;
  CertifiedNodeSweeps(t, opt, s, X, update, hooks);
  s.bound = gamma / (1 - gamma) * s.residual;
  s.seconds = SecondsSince(start);
  return s;
}

/// num_nodes + 2 values: `goal` on goal nodes and the goal sink, `violation` on violating
/// nodes and the violation sink, 0 on free nodes.
inline std::vector<double> TerminalValues(const SuccessorTable& t, double goal, double violation) {
  std::vector<double> X(t.num_nodes() + 2, 0.0);
  for (std::int64_t i = 0; i < t.num_nodes(); ++i) {
    if (t.kind(i) == NodeKind::kGoal) X[i] = goal;
    if (t.kind(i) == NodeKind::kViolation) X[i] = violation;
  }
  X[t.goal_sink()] = goal;
  X[t.violation_sink()] = violation;
  return X;
}

/// Block Gauss–Seidel over the free nodes: they are cut into kBlocks contiguous blocks (a
/// number that does not depend on the thread count, so results are identical for any number
/// of threads). Within a block the update is in place, node by node; values of other blocks
/// are read from the previous sweep. Blocks run in parallel. Tables with fewer than
/// kBlocks · kMinNodesPerBlock free nodes, or `parallel` false, use one block: plain serial
/// Gauss–Seidel in node order. `blocks` > 0 asks for that many (at most one per free node).
class BlockGaussSeidel {
 public:
  static constexpr int kBlocks = 16;
  static constexpr std::int64_t kMinNodesPerBlock = 1024;

  explicit BlockGaussSeidel(const SuccessorTable& t, bool parallel = true, int blocks = 0) : t_(t) {
    const std::int64_t nf = static_cast<std::int64_t>(t.free_nodes().size());
    blocks_ = parallel && nf >= kBlocks * kMinNodesPerBlock ? kBlocks : 1;
    if (blocks > 0)
      blocks_ =
          static_cast<int>(std::clamp<std::int64_t>(blocks, 1, std::max<std::int64_t>(nf, 1)));
    // Chunk b of the free-node list covers nodes [node_lo_[b], node_lo_[b+1]).
    chunk_.resize(blocks_ + 1);
    node_lo_.resize(blocks_ + 1);
    for (int b = 0; b <= blocks_; ++b) {
      chunk_[b] = nf * b / blocks_;
      node_lo_[b] = b == blocks_ ? t.num_nodes() + 2 : (nf ? t.free_nodes()[chunk_[b]] : 0);
    }
    if (blocks_ == 1) node_lo_[0] = 0;
  }
  int blocks() const { return blocks_; }

  /// One sweep F[i] ← value(read, i), `read(j)` giving the value of node or sink j; returns
  /// the sweep's change ‖F_new - F_old‖∞.
  template <typename NodeValue>
  double operator()(std::vector<double>& F, const NodeValue& value) {
    double change = 0;
    const SuccessorTable& t = t_;
    if (blocks_ == 1) {  // in place; the same arithmetic as the snapshot version
      const double* X = F.data();
      const auto read = [X](std::int32_t j) { return X[j]; };
      for (std::int64_t i : t.free_nodes()) {
        const double v = value(read, i);
        change = std::max(change, std::abs(v - F[i]));
        F[i] = v;
      }
      return change;
    }
    previous_ = F;
#pragma omp parallel for schedule(dynamic, 1) reduction(max : change)
    for (int b = 0; b < blocks_; ++b) {
      const Reader read{F.data(), previous_.data(), node_lo_[b], node_lo_[b + 1]};
      auto it = t.free_nodes().at(chunk_[b]);
      for (std::int64_t k = chunk_[b]; k < chunk_[b + 1]; ++k, ++it) {
        const std::int64_t i = *it;
        const double v = value(read, i);
        change = std::max(change, std::abs(v - previous_[i]));
        F[i] = v;
      }
    }
    return change;
  }

 private:
  // Node j from the in-place array if j is in the current block, else from the snapshot.
  struct Reader {
    const double* current;
    const double* previous;
    std::int64_t lo, hi;
    double operator()(std::int32_t j) const {
      return (j >= lo && j < hi) ? current[j] : previous[j];
    }
  };
  const SuccessorTable& t_;
  int blocks_ = 1;
  std::vector<std::int64_t> chunk_, node_lo_;
  std::vector<double> previous_;
};

}  // namespace frdp
