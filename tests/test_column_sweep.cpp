// The column sweep (solve/column_sweep.h) against the scalar risky Bellman operator: one
// application, the whole solve, the instruction-set cap, and the layouts it plans or
// refuses.
#include <gtest/gtest.h>
#include <omp.h>

#include <algorithm>
#include <cmath>
#include <cstdlib>
#include <fstream>
#include <functional>
#include <queue>
#include <random>

#include "common/error.h"
#include "dynamics/successors.h"
#include "frpi/fr_region_identification.h"
#include "model/grid_spec.h"
#include "model/registry.h"
#include "models/file_model.h"
#include "regions/regions.h"
#include "solve/column_sweep.h"
#include "solve/memory_estimate.h"
#include "solve/solver.h"
#include "solve/sweep_loop.h"
#include "solver_cases.h"

namespace frdp {
namespace {

using namespace solver_cases;

// The tables the column sweep plans: drift-free axes leading (ACC, hover) and quad-track's
// trailing periodic phase (slow phase: only the last phase node wraps; fast forward and
// backward phases: partial and whole wraps at most phases).
std::vector<StorageCase> ColumnSweepCases() {
  std::vector<StorageCase> cases = {
      {"acc_coarse", [] { return Make("acc"); },
       [](const Model& m) { return LoadGrid("acc-coarse", m); }, false},
      {"acc_medium", [] { return Make("acc"); },
       [](const Model& m) { return LoadGrid("acc-medium", m); }, false},
      {"quad_hover_6", [] { return Make("quad-hover"); },
       [](const Model& m) {
         return UniformGrid(m, {6, 6, 6, 6, 6, 6}, Interpolation::kSimplex);
       },
       false}};
  for (const StorageCase& c : StorageCases())
    if (c.label.rfind("quad_track", 0) == 0) cases.push_back(c);
  return cases;
}

// The column sweep (solve/column_sweep.h) against the scalar operator (solve/risky_bellman.h): one
// Jacobi application to a random F gives the same values up to rounding (the summation
// order and FMA contraction differ), at every instruction set this machine runs, for both
// semantics, on ACC and on a 6-D quadrotor-hover grid (two leading drift-free axes, simplex
// stencils). The transposition round-trips exactly.
TEST(ColumnSweep, OneJacobiApplicationMatchesTheScalarOperator) {
  for (const StorageCase& c : ColumnSweepCases()) {
    const auto model = c.model();
    const Grid g = c.grid(*model);
    const SuccessorTable t = TableOf(*model, &g);
    ASSERT_TRUE(ColumnSweep::Applies(t)) << c.label;
    EXPECT_EQ(t.stats().pairs_wrapping > 0, c.wraps) << c.label;
    std::mt19937 rng(17);
    std::uniform_real_distribution<double> u(-1, 1);
    std::vector<double> F = t.InitialValues();
    for (std::int64_t i : t.free_nodes()) F[i] = u(rng);
    for (Semantics sem : {Semantics::kExpected, Semantics::kSure}) {
      std::vector<double> scalar;
      const double scalar_change = ApplyRiskyBellman(t, model->gamma(), F, scalar, sem);
      for (SimdLevel l : {SimdLevel::kGeneric, SimdLevel::kAvx2, SimdLevel::kAvx512}) {
        if (!SimdLevelSupported(l)) continue;
        const ColumnSweep cs(t, sem, l);
        EXPECT_EQ(cs.columns() * cs.rows(), t.num_nodes());
        std::vector<double> Ft(cs.column_values()), Gt(cs.column_values());
        std::vector<double> back(t.num_nodes() + 2, 7.0), G(t.num_nodes() + 2, 7.0);
        cs.ToColumns(F.data(), Ft.data());
        cs.FromColumns(Ft.data(), back.data());
        for (std::int64_t i = 0; i < t.num_nodes(); ++i) ASSERT_EQ(back[i], F[i]) << i;
        const double change = cs.Jacobi(model->gamma(), Ft.data(), Gt.data());
        cs.FromColumns(Gt.data(), G.data());
        const std::string what = c.label + " " + ToString(sem) + " " + ToString(l);
        double worst = 0;
        std::int64_t moved = 0;
        for (std::int64_t i = 0; i < t.num_nodes(); ++i) {
          worst = std::max(worst, std::abs(G[i] - scalar[i]));
          moved += G[i] != F[i];
          if (t.kind(i) != NodeKind::kFree) {
            ASSERT_EQ(G[i], F[i]) << what << " node " << i;
          }
        }
        EXPECT_LE(worst, 1e-14) << what;
        EXPECT_NEAR(change, scalar_change, 1e-14) << what;
        EXPECT_GT(moved, static_cast<std::int64_t>(t.free_nodes().size()) / 2) << what;
      }
    }
  }
}

TEST(ColumnSweep, FrdpSimdCapsTheKernelChoice) {
  const char* saved = std::getenv("FRDP_SIMD");
  const std::string keep = saved ? saved : "";
  unsetenv("FRDP_SIMD");
  const SimdLevel best = BestSimdLevel();
  EXPECT_TRUE(SimdLevelSupported(best));
  EXPECT_NE(best, SimdLevel::kAuto);
  setenv("FRDP_SIMD", "generic", 1);
  EXPECT_EQ(BestSimdLevel(), SimdLevel::kGeneric);
  setenv("FRDP_SIMD", "avx2", 1);
  EXPECT_EQ(BestSimdLevel(),
            SimdLevelSupported(SimdLevel::kAvx2) ? SimdLevel::kAvx2 : SimdLevel::kGeneric);
  setenv("FRDP_SIMD", "sse9", 1);
  EXPECT_THROW(BestSimdLevel(), UserError);
  if (saved) {
    setenv("FRDP_SIMD", keep.c_str(), 1);
  } else {
    unsetenv("FRDP_SIMD");
  }
}

// The whole solve on the column path against the scalar path: the same fixed point within
// the two certified bounds, for Jacobi and the column Gauss–Seidel, both semantics; and the
// same greedy policy wherever the best action's Q leads the runner-up by more than the
// values' uncertainty.
TEST(ColumnSweep, SolveReachesTheScalarFixedPointAndPolicy) {
  Progress quiet(false);
  for (const StorageCase& kase : ColumnSweepCases()) {
    const auto model = kase.model();
    const Grid g = kase.grid(*model);
    const SuccessorTable t = TableOf(*model, &g);
    const double gamma = model->gamma();
    for (Semantics sem : {Semantics::kExpected, Semantics::kSure}) {
      SolverOptions o;
      o.semantics = sem;
      o.method = Method::kGaussSeidel;
      o.kernel = SweepKernel::kScalar;
      const FrSolution ref = SolveRiskyBellman(t, gamma, o, quiet);
      ASSERT_EQ(ref.summary.kernel, "scalar");
      for (Method m : {Method::kGaussSeidel, Method::kJacobi}) {
        o.method = m;
        o.kernel = SweepKernel::kColumns;
        const FrSolution c = SolveRiskyBellman(t, gamma, o, quiet);
        const std::string what = kase.label + " " + ToString(sem) + " " + ToString(m);
        ASSERT_EQ(c.summary.kernel.rfind("columns/", 0), 0u) << what;
        ASSERT_EQ(c.summary.termination, Termination::kConverged) << what;
        EXPECT_LE(c.summary.residual, o.tol) << what;
        const double tol = ref.summary.bound + c.summary.bound + 1e-12;
        double worst = 0;
        for (std::int64_t i = 0; i < t.num_nodes() + 2; ++i)
          worst = std::max(worst, std::abs(c.F[i] - ref.F[i]));
        EXPECT_LE(worst, tol) << what;
        // The column solution is a true near-fixed point of the scalar operator.
        std::vector<double> D;
        const double r = ApplyRiskyBellman(t, gamma, c.F, D, sem);
        EXPECT_LE(r, gamma * c.summary.residual + 1e-13) << what;
        const std::int64_t clear = ExpectPoliciesAgreeWhereClear(
            t, ref.F, sem, 2 * tol + 1e-12, c.policy, ref.policy, what);
        // (Under sure semantics many actions tie exactly; only expected semantics has a
        // clear best action on most nodes.)
        if (sem == Semantics::kExpected) {
          EXPECT_GT(clear, static_cast<std::int64_t>(t.free_nodes().size()) / 10) << what;
        }
      }
    }
  }
}

// The column plan describes quad-track's table (trailing periodic phase), but the default
// kernel keeps the scalar sweep there (faster there: most rows are terminal and the scalar sweep
// visits free nodes only; bench/README.md) and takes columns only when asked; on a scattered
// sub-node the plan does not apply: auto falls back to the scalar sweep and asking for columns is
// refused.
TEST(ColumnSweep, CoversQuadTracksPhaseOnRequestAndFallsBackOnAScatteredLayout) {
  Progress quiet(false);
  {
    const auto model = Make("quad-track");
    const Grid g = LoadGrid("quad-track-coarse", *model);
    const SuccessorTable t = TableOf(*model, &g);
    ASSERT_GT(t.layout().sub_div, 1);
    ASSERT_GT(t.stats().pairs_wrapping, 0);
    EXPECT_TRUE(ColumnSweep::Applies(t));
    EXPECT_FALSE(ColumnSweep::PreferredByDefault(t));
    SolverOptions o;
    EXPECT_EQ(SolveRiskyBellman(t, model->gamma(), o, quiet).summary.kernel, "scalar");
    o.kernel = SweepKernel::kColumns;
    EXPECT_EQ(SolveRiskyBellman(t, model->gamma(), o, quiet).summary.kernel.rfind("columns/", 0),
              0u);
  }
  const auto file = models::ReadModelFile(WriteScatteredModel());
  const auto model = file->entry().make(file->entry().defaults());
  const Grid g = UniformGrid(*model, {9, 12, 7}, Interpolation::kMultilinear);
  const SuccessorTable t = TableOf(*model, &g);
  ASSERT_TRUE(t.invariant());
  ASSERT_EQ(t.layout().sub_div, 0);
  EXPECT_FALSE(ColumnSweep::Applies(t));
  SolverOptions o;
  const FrSolution a = SolveRiskyBellman(t, model->gamma(), o, quiet);
  EXPECT_EQ(a.summary.kernel, "scalar");
  ASSERT_EQ(a.summary.termination, Termination::kConverged);
  std::vector<double> D;
  EXPECT_LE(ApplyRiskyBellman(t, model->gamma(), a.F, D, o.semantics),
            model->gamma() * a.summary.residual + 1e-13);
  o.kernel = SweepKernel::kColumns;
  try {
    SolveRiskyBellman(t, model->gamma(), o, quiet);
    FAIL() << "columns accepted on a scattered table";
  } catch (const UserError& e) {
    EXPECT_NE(std::string(e.what()).find("drift-free axes leading"), std::string::npos);
  }
}

}  // namespace
}  // namespace frdp
