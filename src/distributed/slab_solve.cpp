#include "distributed/slab_solve.h"

#include <algorithm>
#include <chrono>

#include "common/error.h"
#include "distributed/halo.h"
#include "solve/column_sweep.h"
#include "solve/risky_bellman.h"
#include "solve/sweep_loop.h"

namespace frdp {

namespace {

double GlobalMax(double v, MPI_Comm comm) {
  double m = 0;
  MPI_Allreduce(&v, &m, 1, MPI_DOUBLE, MPI_MAX, comm);
  return m;
}

}  // namespace

SlabSolution SolveSlab(const SuccessorTable& local, const SlabPlan& plan,
                       const std::vector<ColumnRange>& ranges, double gamma,
                       const SolverOptions& opt, Progress& progress, MPI_Comm comm) {
  const auto start = std::chrono::steady_clock::now();
  const ColumnSweep cs(local, opt.semantics, opt.simd);
  FRDP_ASSERT(cs.columns() == plan.range.hi - plan.range.lo && cs.rows() == plan.rows);
  const std::int64_t R = cs.rows();
  const std::int64_t own_lo = plan.range.own_lo - plan.range.lo;
  const std::int64_t own_hi = plan.range.own_hi - plan.range.lo;
  const std::vector<std::int64_t> bounds = plan.LocalBounds();
  const int nb = plan.block_hi - plan.block_lo;
  // Blocks whose stencils read owned columns only can run while the halo is in flight.
  std::vector<int> interior, edge;
  for (int b = 0; b < nb; ++b) {
    const auto [first, last] = cs.ReadColumns(bounds[b], bounds[b + 1]);
    FRDP_ASSERT(first >= 0 && last <= cs.columns());  // the halo covers every stencil
    (first >= own_lo && last <= own_hi ? interior : edge).push_back(b);
  }
  HaloExchange halo(plan, ranges, comm);

  SlabSolution out;
  SolveSummary& sum = out.summary;
  sum.kernel = "columns/" + ToString(cs.level());
  // Two value arrays at any time, as in the one-process column solve (solve/solver.cpp):
  // X and `next`, which takes the certifying Jacobi outputs and, in between, the
  // Gauss–Seidel snapshots (a snapshot is dead once its sweep is done, a Jacobi output is
  // swapped into X at once). The estimate (solve/memory_estimate.h) counts two.
  std::vector<double> X(cs.column_values()), next;
  {
    const std::vector<double> X0 = local.InitialValues();  // freed before `next`
    cs.ToColumns(X0.data(), X.data());
  }
  next.resize(cs.column_values());
  std::int64_t gs_sweeps = 0;
  auto exchange = [&](const double* from, double* into) {
    halo.Start(from, into);
    halo.Wait();
    ++out.exchanges;
  };
  auto gs = [&](std::vector<double>& Y) {
    const bool reverse = (gs_sweeps++ % 2) == 1;
    double change = 0;
    if (nb == 1) {
      exchange(Y.data(), Y.data());
      change = cs.GaussSeidelBlocks(gamma, Y.data(), Y.data(), bounds, {0}, reverse);
    } else {
      // The snapshot of the owned columns is what the other blocks read and what is sent;
      // its halo columns are received.
      double* previous = next.data();
      std::copy(Y.begin() + own_lo * R, Y.begin() + own_hi * R, previous + own_lo * R);
      halo.Start(previous, previous);
      change = cs.GaussSeidelBlocks(gamma, Y.data(), previous, bounds, interior, reverse);
      halo.Wait();
      ++out.exchanges;
      change =
          std::max(change, cs.GaussSeidelBlocks(gamma, Y.data(), previous, bounds, edge, reverse));
    }
    return GlobalMax(change, comm);
  };
  auto jacobi = [&](const std::vector<double>& Y, std::vector<double>& Z) {
    exchange(Y.data(), const_cast<double*>(Y.data()));  // halo columns only are written
    return GlobalMax(cs.Jacobi(gamma, Y.data(), Z.data(), own_lo, own_hi), comm);
  };
  progress.Begin("risky Bellman " + ToString(opt.method) + " on " + Str(plan.ranks, " ranks"));
  CertifiedSweepLoop(opt, sum, X, next, gs, jacobi, HistoryHooks(sum, progress));
  sum.bound = gamma / (1 - gamma) * sum.residual;
  sum.seconds = SecondsSince(start);
  progress.End(Str(sum.sweeps, " sweeps, residual ", sum.residual));
  std::vector<double>().swap(next);  // freed (`next = {}` would keep its capacity)
  exchange(X.data(), X.data());       // the policy's stencils read the halo
  out.F.resize(local.num_nodes() + 2);
  cs.FromColumns(X.data(), out.F.data());
  std::vector<double>().swap(X);
  out.F[local.goal_sink()] = 1.0;
  out.F[local.violation_sink()] = -1.0;
  GreedyRiskyPolicy(local, out.F, opt.semantics, out.policy);  // as SolveRiskyBellman
  out.halo_values = halo.received_values();
  out.halo_wait_seconds = halo.wait_seconds();
  return out;
}

}  // namespace frdp
