// The memory estimate (solve/memory_estimate.h) against what a solve uses: the peak resident
// memory a table build and solve add to this process (VmHWM after resetting it, less VmRSS
// before) stays below EstimateSolveBytes, for the column sweep (float64 and float32 values)
// and the scalar sweep, on ACC
// and quadrotor-hover grids large enough that the arrays dominate the allocator's slack.
// gtest_discover_tests runs every test in its own process, so nothing earlier in the
// process has raised the peak. glibc serves allocations above its mmap threshold with
// mmap and returns them at free; it raises the threshold (up to 32 MB) after such a free,
// so that a freed array of these test grids could stay resident in the heap. Arrays of
// large grids are always above 32 MB; the test fixes the threshold at 64 KB to measure
// these grids the way large ones behave (the build's per-node classes and kinds, freed once
// the table holds them as runs, are 0.5–3 MB here and would otherwise stay in the heap).
#include <gtest/gtest.h>
#include <malloc.h>

#include <cstdint>
#include <cstdio>
#include <fstream>
#include <string>

#include "common/memory.h"
#include "solve/column_sweep.h"
#include "sound/bracket.h"
#include "sound/cell_image.h"
#include "solve/memory_estimate.h"
#include "solve/solver.h"
#include "solver_cases.h"

namespace frdp {
namespace {

using namespace solver_cases;

struct Measured {
  double estimate, used;
  double beyond = 0;  // bytes of row runs beyond the budget: the estimate's revision
};

Measured SolveAndMeasure(const Model& m, const Grid& g, SweepKernel kernel,
                         Precision precision = Precision::kFloat64, double tol = 1e-9,
                         int samples = 1) {
  const auto& c = dynamic_cast<const ContinuousModel&>(m);
  SuccessorOptions so;
  so.rewards = false;  // as frdp solve builds it
  so.integrator.samples = samples;  // held actions: the build keeps every sample's offsets
  const double estimate = EstimateSolveBytes(c, g, so, kernel, precision);
  mallopt(M_MMAP_THRESHOLD, 1 << 16);
  {
    // The process's fixed costs, which the estimate leaves out: the OpenMP threads and
    // their stacks, the integrator's and the kernels' first use.
    Progress quiet(false);
    const auto warm = Make("acc");
    const Grid wg = LoadGrid("acc-coarse", *warm);
    const SuccessorTable t =
        BuildSuccessors(dynamic_cast<const ContinuousModel&>(*warm), wg, so, quiet);
    SolverOptions o;
    o.kernel = kernel;
    o.precision = precision;
    o.tol = tol;
    SolveRiskyBellman(t, warm->gamma(), o, quiet);
  }
  {
    std::ofstream reset("/proc/self/clear_refs");  // "5": VmHWM := VmRSS
    reset << "5";
  }
  const double before = ProcessStatusBytes("VmRSS");
  double after = 0, beyond = 0;
  {
    Progress quiet(false);
    const SuccessorTable t = BuildSuccessors(c, g, so, quiet);
    SolverOptions o;
    o.kernel = kernel;
    o.precision = precision;
    o.tol = tol;
    const FrSolution s = SolveRiskyBellman(t, m.gamma(), o, quiet);
    EXPECT_EQ(s.summary.termination, Termination::kConverged);
    after = ProcessStatusBytes("VmHWM");
    beyond = t.stats().runs_beyond_budget_bytes;
    if (const RowRuns* runs = t.class_runs()) {
      const TableLayout& l = t.layout();
      std::printf("sink runs %lld (budget %.0f), terminal runs %lld (budget %.0f), free %lld\n",
                  static_cast<long long>(runs->runs()),
                  l.SinkRunBudget() * double(l.sub_size) * l.num_actions,
                  static_cast<long long>(t.kind_runs()->runs()),
                  l.TerminalRunBudget() * double(l.sub_size),
                  static_cast<long long>(t.free_nodes().size()));
    }
  }
  EXPECT_GT(before, 0);
  std::printf("%lld nodes: estimate %.2f MB (%.2f B/node) + %.2f MB of runs beyond the budget, "
              "peak added %.2f MB (%.2f B/node)\n",
              static_cast<long long>(g.size()), estimate / 1e6, estimate / g.size(), beyond / 1e6,
              (after - before) / 1e6, (after - before) / g.size());
  return {estimate + beyond, after - before, beyond};
}

TEST(MemoryEstimate, BoundsThePeakOfAnAccColumnSolve) {
  const auto m = Make("acc");
  const Grid g = UniformGrid(*m, {1501, 751}, Interpolation::kMultilinear);  // 1.13 M nodes
  const Measured r = SolveAndMeasure(*m, g, SweepKernel::kAuto);
  EXPECT_LE(r.used, r.estimate);
  EXPECT_GT(r.used, 0.5 * r.estimate);  // the estimate is not vacuous either
}

TEST(MemoryEstimate, BoundsThePeakOfAnAccScalarSolve) {
  const auto m = Make("acc");
  const Grid g = UniformGrid(*m, {1001, 501}, Interpolation::kMultilinear);
  const Measured r = SolveAndMeasure(*m, g, SweepKernel::kScalar);
  EXPECT_LE(r.used, r.estimate);
  EXPECT_GT(r.used, 0.5 * r.estimate);
}

TEST(MemoryEstimate, BoundsThePeakOfAQuadHoverColumnSolve) {
  const auto m = Make("quad-hover");
  const Grid g = UniformGrid(*m, {15, 15, 7, 7, 7, 7}, Interpolation::kSimplex);  // 540 k nodes
  const Measured r = SolveAndMeasure(*m, g, SweepKernel::kAuto);
  EXPECT_EQ(r.beyond, 0);  // the default box: its lines cross the sets within the budget
  EXPECT_LE(r.used, r.estimate);
  EXPECT_GT(r.used, 0.5 * r.estimate);
}

// Held actions (--hold 4): the build keeps the offsets of the three samples before each
// step's end for every (sub-node, action), on a grid with many sub-nodes (14,641 × 15
// flows: 32 MB of them).
TEST(MemoryEstimate, BoundsThePeakOfAHeldQuadHoverBuildAndSolve) {
  const auto m = Make("quad-hover");
  const Grid g = UniformGrid(*m, {5, 5, 11, 11, 11, 11}, Interpolation::kSimplex);  // 366 k
  const Measured r = SolveAndMeasure(*m, g, SweepKernel::kAuto, Precision::kFloat64, 1e-9, 4);
  EXPECT_LE(r.used, r.estimate);
  EXPECT_GT(r.used, 0.5 * r.estimate);
}

// The hover on a box just containing its safe set (grids/quad-hover-safe-N): nearly every
// line along x crosses the disc ‖p‖ = 0.3, so the pair classes have more runs than the
// budget the estimate counted before the build. The table checks the excess against the
// memory left before keeping it and records it; the revised estimate bounds the peak.
TEST(MemoryEstimate, TheRevisedEstimateBoundsThePeakWhereRowRunsExceedTheirBudget) {
  const auto m = Make("quad-hover");
  auto axis = [](const char* name, double half, int n) {
    return Axis{name, "", -half, half, n, false};
  };
  const double hp = 0.6 / 9, ht = 0.4 / 5;  // x, z: ±(0.3 + h/2) on 11 nodes; θ on 7
  const Grid g({axis("x", 0.3 + hp / 2, 11), axis("z", 0.3 + hp / 2, 11), axis("xdot", 3, 7),
                axis("zdot", 2, 7), axis("theta", 0.2 + ht / 2, 7), axis("thetadot", 1.5, 7)},
               Interpolation::kSimplex);  // 290 k nodes
  const Measured r = SolveAndMeasure(*m, g, SweepKernel::kAuto);
  EXPECT_GT(r.beyond, 0);
  EXPECT_LE(r.used, r.estimate);
  EXPECT_GT(r.used, 0.5 * r.estimate);
}

}  // namespace
}  // namespace frdp

namespace frdp {
namespace {

// The float32 column solve (12 bytes of values per node instead of 16): the estimate stays
// above the peak, and below the float64 solve's by those 4 bytes per node.
TEST(MemoryEstimate, BoundsThePeakOfAFloat32QuadHoverColumnSolve) {
  const auto m = solver_cases::Make("quad-hover");
  const Grid g = UniformGrid(*m, {15, 15, 7, 7, 7, 7}, Interpolation::kSimplex);
  const Measured r = SolveAndMeasure(*m, g, SweepKernel::kAuto, Precision::kFloat32, 1e-6);
  EXPECT_LE(r.used, r.estimate);
  EXPECT_GT(r.used, 0.5 * r.estimate);
}

TEST(MemoryEstimate, BoundsThePeakOfAFloat32AccColumnSolve) {
  const auto m = solver_cases::Make("acc");
  const Grid g = UniformGrid(*m, {1501, 751}, Interpolation::kMultilinear);
  const Measured r = SolveAndMeasure(*m, g, SweepKernel::kAuto, Precision::kFloat32, 1e-6);
  EXPECT_LE(r.used, r.estimate);
  EXPECT_GT(r.used, 0.5 * r.estimate);
}

}  // namespace
}  // namespace frdp

namespace frdp {
namespace {

// The sound bracket (sound/bracket.h) on ACC: the peak that its cell images and both fixed
// points add stays below CellImages::EstimateBytes + EstimateBracketBytes, with the
// invariant predecessor lists and with the explicit tables.
Measured SoundAndMeasure(const Grid& g, TableStorage storage) {
  const auto m = solver_cases::Make("acc");
  const auto& c = dynamic_cast<const ContinuousModel&>(*m);
  mallopt(M_MMAP_THRESHOLD, 1 << 20);
  {
    Progress quiet(false);
    const Grid wg = UniformGrid(*m, {41, 21}, Interpolation::kMultilinear);
    const sound::CellImages images(c, wg, IntegratorOptions{}, 4, quiet);
    sound::SolveBracket(c, wg, images, 0, quiet, storage);
  }
  {
    std::ofstream reset("/proc/self/clear_refs");  // "5": VmHWM := VmRSS
    reset << "5";
  }
  const double before = ProcessStatusBytes("VmRSS");
  double estimate = 0, after = 0;
  {
    Progress quiet(false);
    const sound::CellImages images(c, g, IntegratorOptions{}, 4, quiet);
    const sound::Bracket b = sound::SolveBracket(c, g, images, 0, quiet, storage);
    EXPECT_EQ(b.invariant, storage != TableStorage::kExplicit);
    estimate = sound::CellImages::EstimateBytes(c, g, 4) +
               sound::EstimateBracketBytes(g, images, b.invariant);
    after = ProcessStatusBytes("VmHWM");
  }
  std::printf("%lld cells: estimate %.2f MB, peak added %.2f MB\n",
              static_cast<long long>(g.size()), estimate / 1e6, (after - before) / 1e6);
  return {estimate, after - before};
}

TEST(MemoryEstimate, BoundsThePeakOfAnAccSoundBracketWithInvariantLists) {
  const auto m = solver_cases::Make("acc");
  const Measured r =
      SoundAndMeasure(UniformGrid(*m, {1001, 501}, Interpolation::kMultilinear), TableStorage::kAuto);
  EXPECT_LE(r.used, r.estimate);
  EXPECT_GT(r.used, 0.4 * r.estimate);
}

TEST(MemoryEstimate, BoundsThePeakOfAnAccSoundBracketWithExplicitTables) {
  const auto m = solver_cases::Make("acc");
  const Measured r = SoundAndMeasure(UniformGrid(*m, {401, 201}, Interpolation::kMultilinear),
                                     TableStorage::kExplicit);
  EXPECT_LE(r.used, r.estimate);
  EXPECT_GT(r.used, 0.4 * r.estimate);
}

}  // namespace
}  // namespace frdp
