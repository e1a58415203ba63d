// The float32 column solve (SolverOptions::precision, solve/solver.h): float32 sweeps with
// float64 certifications. Its certificate is checked against the float64 solve and the
// scalar operator, independently of the float32 path: the F it returns is within the sum of
// both bounds of the float64 F, one more scalar application moves it by at most γ times its
// residual, the sets agree except at nodes within the bounds of a level, and a tolerance
// float32 values cannot reach ends as precision_limit with the bound of the residual
// reached, which still holds.
#include <gtest/gtest.h>

#include <algorithm>
#include <cmath>
#include <random>

#include "model/grid_spec.h"
#include "regions/regions.h"
#include "solve/column_sweep.h"
#include "solve/memory_estimate.h"
#include "solve/solver.h"
#include "solver_cases.h"

namespace frdp {
namespace {

using namespace solver_cases;

struct Case {
  std::string label;
  std::unique_ptr<Model> model;
  SuccessorTable table;
};

// ACC on acc-medium and a small quadrotor-hover grid, built once for the suite.
const std::vector<Case>& Cases() {
  static const std::vector<Case> cases = [] {
    std::vector<Case> v;
    auto acc = Make("acc");
    const Grid g = LoadGrid("acc-medium", *acc);
    SuccessorTable ta = TableOf(*acc, &g);
    v.push_back({"acc_medium", std::move(acc), std::move(ta)});
    auto hover = Make("quad-hover");
    const Grid h = UniformGrid(*hover, {9, 9, 5, 5, 5, 5}, Interpolation::kSimplex);
    SuccessorTable th = TableOf(*hover, &h);
    v.push_back({"quad_hover_9x9x5^4", std::move(hover), std::move(th)});
    return v;
  }();
  return cases;
}

FrSolution SolveWith(const SuccessorTable& t, double gamma, Precision p, double tol,
                     Semantics sem = Semantics::kExpected) {
  Progress quiet(false);
  SolverOptions o;
  o.precision = p;
  o.tol = tol;
  o.semantics = sem;
  return SolveRiskyBellman(t, gamma, o, quiet);
}

// One float64 application of the float32 kernel to float32 columns is the float64 Jacobi
// on the same values widened (up to the last bits: the vectoriser may contract and order
// the sums differently), written in node order.
TEST(Float32Sweep, CertifyingApplicationIsTheFloat64OperatorOnTheWidenedValues) {
  for (const Case& c : Cases()) {
    const SuccessorTable& t = c.table;
    const ColumnSweep cs(t, Semantics::kExpected);
    std::mt19937 rng(3);
    std::uniform_real_distribution<float> u(-1, 1);
    std::vector<double> F = t.InitialValues();
    for (std::int64_t i : t.free_nodes()) F[i] = static_cast<double>(u(rng));  // float exact
    std::vector<float> Y(cs.column_values());
    std::vector<double> Ft(cs.column_values()), Gt(cs.column_values());
    cs.ToColumns(F.data(), Y.data());
    cs.ToColumns(F.data(), Ft.data());
    const double gamma = c.model->gamma();
    std::vector<double> G(t.num_nodes(), 7.0), ref(t.num_nodes() + 2);
    const double r32 = cs.JacobiToNodes(gamma, Y.data(), G.data());
    const double r64 = cs.Jacobi(gamma, Ft.data(), Gt.data());
    cs.FromColumns(Gt.data(), ref.data());
    double worst = 0;
    for (std::int64_t i = 0; i < t.num_nodes(); ++i) worst = std::max(worst, std::abs(G[i] - ref[i]));
    EXPECT_LE(worst, 1e-15) << c.label;
    EXPECT_NEAR(r32, r64, 1e-15) << c.label;
  }
}

// The float32 solve to a tolerance float32 reaches: converged, the same fixed point as the
// float64 solve within the two bounds, a residual that the scalar operator confirms, and
// the same sets except at nodes within the bounds of a level.
TEST(Float32Sweep, CertifiesTheSameFWithinTheBound) {
  for (const Case& c : Cases()) {
    const SuccessorTable& t = c.table;
    const double gamma = c.model->gamma();
    for (Semantics sem : {Semantics::kExpected, Semantics::kSure}) {
      const std::string what = c.label + " " + ToString(sem);
      const FrSolution f64 = SolveWith(t, gamma, Precision::kFloat64, 1e-9, sem);
      const FrSolution f32 = SolveWith(t, gamma, Precision::kFloat32, 1e-6, sem);
      ASSERT_EQ(f64.summary.termination, Termination::kConverged) << what;
      ASSERT_EQ(f32.summary.termination, Termination::kConverged) << what;
      EXPECT_NE(f32.summary.kernel.find("float32"), std::string::npos) << what;
      EXPECT_LE(f32.summary.residual, 1e-6) << what;
      EXPECT_DOUBLE_EQ(f32.summary.bound, gamma / (1 - gamma) * f32.summary.residual) << what;
      const double both = f32.summary.bound + f64.summary.bound;
      double worst = 0;
      for (std::int64_t i = 0; i < t.num_nodes() + 2; ++i)
        worst = std::max(worst, std::abs(f32.F[i] - f64.F[i]));
      EXPECT_LE(worst, both + 1e-12) << what;
      // The float32 run is not the float64 one rounded: its F differs, by more than float64
      // rounding (so this test sees the float32 path).
      EXPECT_GT(worst, 1e-12) << what;
      // F32 = D* Y: one more scalar application moves it by at most γ ‖F32 - Y‖ = γ r.
      std::vector<double> D;
      const double r = ApplyRiskyBellman(t, gamma, f32.F, D, sem);
      EXPECT_LE(r, gamma * f32.summary.residual + 1e-13) << what;
      // Sets: FR / unreachable / infeasible at each run's own bound, and the γ^N levels.
      const std::vector<double> levels = c.model->default_levels();
      std::int64_t differ = 0;
      for (std::int64_t i = 0; i < t.num_nodes(); ++i) {
        // A label can change where |F64| <= b64 or |F32| <= b32, i.e. |F64| <= b32 + |F32 - F64|.
      const bool near0 = std::abs(f64.F[i]) <= 2 * both + 1e-12;
        if (!near0 && Classify(f32.F[i], f32.summary.bound) != Classify(f64.F[i], f64.summary.bound)) {
          ADD_FAILURE() << what << ": node " << i << " F64 " << f64.F[i] << " F32 " << f32.F[i];
          break;
        }
        for (double L : levels) {
          if (std::abs(f64.F[i] - L) <= both + 1e-12) continue;
          if ((f32.F[i] >= L) != (f64.F[i] >= L)) ++differ;
        }
      }
      EXPECT_EQ(differ, 0) << what;
      // Greedy policies agree wherever the best action is clear of the second by 2 bounds.
      const std::int64_t clear = ExpectPoliciesAgreeWhereClear(
          t, f64.F, sem, 2 * both + 1e-12, f32.policy, f64.policy, what);
      if (sem == Semantics::kExpected) {
        EXPECT_GT(clear, static_cast<std::int64_t>(t.free_nodes().size()) / 10) << what;
      }
    }
  }
}

// A tolerance below float32's resolution: the float32 solve does not claim it. It stops
// once its float32 values stall (far before max_sweeps), as precision_limit with the
// residual it reached, and that residual's bound holds against the float64 solve.
TEST(Float32Sweep, ATolBelowFloat32ResolutionEndsAsPrecisionLimitWithAnHonestBound) {
  for (const Case& c : Cases()) {
    const SuccessorTable& t = c.table;
    const double gamma = c.model->gamma();
    const FrSolution f64 = SolveWith(t, gamma, Precision::kFloat64, 1e-12);
    const FrSolution f32 = SolveWith(t, gamma, Precision::kFloat32, 1e-12);
    ASSERT_EQ(f64.summary.termination, Termination::kConverged) << c.label;
    EXPECT_EQ(f32.summary.termination, Termination::kPrecisionLimit) << c.label;
    EXPECT_GT(f32.summary.residual, 1e-12) << c.label;
    EXPECT_LT(f32.summary.sweeps, 4 * f64.summary.sweeps + 20) << c.label;
    EXPECT_DOUBLE_EQ(f32.summary.bound, gamma / (1 - gamma) * f32.summary.residual) << c.label;
    double worst = 0;
    for (std::int64_t i = 0; i < t.num_nodes() + 2; ++i)
      worst = std::max(worst, std::abs(f32.F[i] - f64.F[i]));
    EXPECT_LE(worst, f32.summary.bound + f64.summary.bound + 1e-13) << c.label;
    std::vector<double> D;
    EXPECT_LE(ApplyRiskyBellman(t, gamma, f32.F, D, Semantics::kExpected),
              gamma * f32.summary.residual + 1e-13)
        << c.label;
  }
}

// Float32 runs on the column kernel with Gauss–Seidel only; elsewhere it is refused, never
// silently run in float64.
TEST(Float32Sweep, RefusedOffTheColumnGaussSeidelSolve) {
  const Case& c = Cases()[0];
  const SuccessorTable& t = c.table;
  Progress quiet(false);
  SolverOptions o;
  o.precision = Precision::kFloat32;
  o.kernel = SweepKernel::kScalar;
  EXPECT_THROW(SolveRiskyBellman(t, c.model->gamma(), o, quiet), UserError);
  o.kernel = SweepKernel::kAuto;
  o.method = Method::kJacobi;
  EXPECT_THROW(SolveRiskyBellman(t, c.model->gamma(), o, quiet), UserError);
}

// The estimate counts 12 bytes per node of value arrays instead of 16 on the column
// solve, and is unchanged for the scalar sweep (which float32 does not run).
TEST(Float32Sweep, EstimateCountsTwelveBytesPerNodeOfValues) {
  const auto m = Make("quad-hover");
  const Grid g = UniformGrid(*m, {9, 9, 5, 5, 5, 5}, Interpolation::kSimplex);
  const auto& cm = dynamic_cast<const ContinuousModel&>(*m);
  SuccessorOptions so;
  so.rewards = false;
  const double n = static_cast<double>(g.size());
  EXPECT_DOUBLE_EQ(EstimateSolveBytes(cm, g, so, SweepKernel::kAuto, Precision::kFloat64) -
                       EstimateSolveBytes(cm, g, so, SweepKernel::kAuto, Precision::kFloat32),
                   4.0 * n);
  EXPECT_DOUBLE_EQ(EstimateSolveBytes(cm, g, so, SweepKernel::kScalar, Precision::kFloat32),
                   EstimateSolveBytes(cm, g, so, SweepKernel::kScalar, Precision::kFloat64));
}

}  // namespace
}  // namespace frdp
