// The solvers against mathematics: closed forms (FrozenLake without slip: F* = γ^d), an
// independent re-implementation of the risky Bellman operator (ACC with its closed-form
// flow), the γ-contraction property, agreement of Jacobi, Gauss–Seidel and the direct
// UMFPACK solve within their certified bounds, and the ACC braking condition.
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

namespace frdp {
namespace {

std::unique_ptr<Model> Make(const std::string& name, std::vector<std::string> sets = {}) {
  ParamSet p = FindModel(name).defaults();
  for (const auto& s : sets) p.SetAssignment(s);
  return MakeModel(name, p);
}

SuccessorTable TableOf(const Model& m, const Grid* grid = nullptr) {
  Progress quiet(false);
  if (auto* tab = dynamic_cast<const TabularModel*>(&m)) return BuildSuccessors(*tab, {});
  return BuildSuccessors(dynamic_cast<const ContinuousModel&>(m), *grid, {}, quiet);
}

FrSolution Solve(const SuccessorTable& t, double gamma, Method method = Method::kGaussSeidel,
                 Semantics sem = Semantics::kExpected) {
  Progress quiet(false);
  SolverOptions o;
  o.method = method;
  o.semantics = sem;
  return SolveRiskyBellman(t, gamma, o, quiet);
}

// F^π by Alg. 1's direct sparse solve (frpi/fr_region_identification.h).
std::vector<double> DirectFr(const SuccessorTable& t, double gamma,
                             const std::vector<std::int32_t>& policy) {
  EvaluationOptions direct;
  direct.evaluation = Evaluation::kDirect;
  std::vector<double> F;
  EvaluatePolicy(FrSystem(t, gamma, policy), direct, F);
  return F;
}

std::vector<std::string> ReadMap(const std::string& name) {
  std::ifstream in(std::string(FRDP_SOURCE_DIR) + "/models/frozen_lake/" + name + ".txt");
  std::vector<std::string> rows;
  std::string line;
  while (std::getline(in, line))
    if (!line.empty()) rows.push_back(line);
  return rows;
}

// Shortest number of Gym moves to G avoiding holes (a wall bump stays in place), by BFS
// backwards from G. -1 where G cannot be reached.
std::vector<int> BfsDistanceToGoal(const std::vector<std::string>& map) {
  const int R = static_cast<int>(map.size()), C = static_cast<int>(map[0].size());
  std::vector<int> dist(R * C, -1);
  std::queue<int> q;
  for (int s = 0; s < R * C; ++s)
    if (map[s / C][s % C] == 'G') {
      dist[s] = 0;
      q.push(s);
    }
  // Forward moves; BFS over the reversed graph by scanning predecessors.
  auto move = [&](int s, int a) {
    int r = s / C, c = s % C;
    if (a == 0) c = std::max(c - 1, 0);
    if (a == 1) r = std::min(r + 1, R - 1);
    if (a == 2) c = std::min(c + 1, C - 1);
    if (a == 3) r = std::max(r - 1, 0);
    return r * C + c;
  };
  while (!q.empty()) {
    const int t = q.front();
    q.pop();
    for (int s = 0; s < R * C; ++s) {
      const char ch = map[s / C][s % C];
      if (dist[s] >= 0 || ch == 'H' || ch == 'G') continue;
      for (int a = 0; a < 4; ++a)
        if (move(s, a) == t) {
          dist[s] = dist[t] + 1;
          q.push(s);
          break;
        }
    }
  }
  return dist;
}

class FrozenLakeMaps : public ::testing::TestWithParam<std::string> {};

TEST_P(FrozenLakeMaps, WithoutSlipFStarIsGammaToTheBfsDistance) {
  const auto model = Make("frozen-lake", {"map=" + GetParam(), "slippery=false"});
  const SuccessorTable t = TableOf(*model);
  const double gamma = model->gamma();
  const FrSolution s = Solve(t, gamma);
  ASSERT_EQ(s.summary.termination, Termination::kConverged);
  const auto map = ReadMap(GetParam());
  ASSERT_FALSE(map.empty());
  const auto dist = BfsDistanceToGoal(map);
  const int C = static_cast<int>(map[0].size());
  int reachable = 0;
  for (std::size_t i = 0; i < dist.size(); ++i) {
    const char ch = map[i / C][i % C];
    if (ch == 'H') {
      EXPECT_EQ(s.F[i], -1.0);
    } else if (dist[i] >= 0) {
      ++reachable;
      // γ^d up to the rounding of d multiplications.
      EXPECT_NEAR(s.F[i], std::pow(gamma, dist[i]), 1e-13 * (dist[i] + 1)) << "cell " << i;
    } else {
      EXPECT_LE(s.F[i], s.summary.bound) << "cell " << i << " cannot reach G";
    }
  }
  EXPECT_GT(reachable, 1);
}

TEST_P(FrozenLakeMaps, SureSemanticsNeverExceedsExpectedAndEqualsItWithoutSlip) {
  for (const char* slip : {"slippery=true", "slippery=false"}) {
    const auto model = Make("frozen-lake", {"map=" + GetParam(), slip});
    const SuccessorTable t = TableOf(*model);
    const FrSolution e = Solve(t, model->gamma(), Method::kGaussSeidel, Semantics::kExpected);
    const FrSolution w = Solve(t, model->gamma(), Method::kGaussSeidel, Semantics::kSure);
    const double tol = e.summary.bound + w.summary.bound + 1e-15;
    for (std::int64_t i = 0; i < t.num_nodes(); ++i) {
      EXPECT_LE(w.F[i], e.F[i] + tol) << slip << " node " << i;
      if (std::string(slip) == "slippery=false") {
        EXPECT_NEAR(w.F[i], e.F[i], tol);
      }
    }
  }
}

INSTANTIATE_TEST_SUITE_P(Solver, FrozenLakeMaps,
                         ::testing::Values("gym-4x4", "gym-8x8", "frpi-11x11"));

// The certified loop on X ← γX + b (fixed point b/(1-γ)): the returned X is within the
// bound γ/(1-γ)·residual of the fixed point, the residual is the last application's change,
// every operator application is counted and observed, and a sweep budget ends in a final
// certification.
TEST(SweepLoop, CertifiesItsBoundAndCountsEveryApplication) {
  const double gamma = 0.9;
  const std::vector<double> b = {1.0, -0.5, 0.25};
  for (Method m : {Method::kJacobi, Method::kGaussSeidel}) {
    for (std::int64_t budget : {std::int64_t{1000}, std::int64_t{3}}) {
      SolverOptions o;
      o.method = m;
      o.tol = 1e-9;
      o.max_sweeps = budget;
      std::int64_t applications = 0, observed = 0, steps = 0;
      auto gs = [&](std::vector<double>& X) {
        ++applications;
        double change = 0;
        for (std::size_t i = 0; i < X.size(); ++i) {
          const double v = gamma * X[i] + b[i];
          change = std::max(change, std::abs(v - X[i]));
          X[i] = v;
        }
        return change;
      };
      auto jacobi = [&](const std::vector<double>& X, std::vector<double>& out) {
        ++applications;
        out = X;
        double change = 0;
        for (std::size_t i = 0; i < X.size(); ++i) {
          out[i] = gamma * X[i] + b[i];
          change = std::max(change, std::abs(out[i] - X[i]));
        }
        return change;
      };
      SweepLoopHooks hooks;
      hooks.on_values = [&](const std::vector<double>&) { ++observed; };
      hooks.on_sweep = [&](double, std::int64_t) { ++steps; };
      SolveSummary sum;
      std::vector<double> X(3, 0.0), next;
      CertifiedSweepLoop(o, sum, X, next, gs, jacobi, hooks);
      const std::string what = ToString(m) + " budget " + std::to_string(budget);
      EXPECT_EQ(sum.sweeps, applications) << what;
      EXPECT_EQ(observed, applications) << what;
      EXPECT_GE(steps, 1) << what;
      const double bound = gamma / (1 - gamma) * sum.residual;
      for (std::size_t i = 0; i < X.size(); ++i)
        EXPECT_LE(std::abs(X[i] - b[i] / (1 - gamma)), bound * (1 + 1e-12) + 1e-15) << what;
      if (budget == 1000) {
        EXPECT_EQ(sum.termination, Termination::kConverged) << what;
        EXPECT_LE(sum.residual, o.tol) << what;
      } else {
        EXPECT_EQ(sum.termination, Termination::kMaxSweeps) << what;
        EXPECT_GT(sum.residual, o.tol) << what;
        EXPECT_LE(sum.sweeps, budget + 2) << what;  // the last step may certify, then once more
      }
    }
  }
}

// A second, deliberately simple implementation of D* for ACC: the closed-form flow
// Δs' = Δs + Δv dt - u dt²/2, Δv' = Δv - u dt; the box, constraint and goal tests
// written out; bilinear interpolation by its textbook formula.
TEST(RiskyBellman, AccFixedPointSatisfiesAnIndependentlyWrittenEquation) {
  const auto model = Make("acc");
  const Grid g = LoadGrid("acc-coarse", *model);
  const SuccessorTable t = TableOf(*model, &g);
  const double gamma = model->gamma();
  const FrSolution s = Solve(t, gamma);
  ASSERT_EQ(s.summary.termination, Termination::kConverged);
  const int n0 = g.axis(0).n, n1 = g.axis(1).n;
  const double h0 = 20.0 / (n0 - 1), h1 = 10.0 / (n1 - 1), dt = 0.1;
  auto node_value = [&](int i, int j) { return s.F[std::int64_t(i) * n1 + j]; };
  // Classification margin: successors within this distance of a goal, constraint or box
  // edge may be classified differently by the integrator (error ~1e-10) and the closed form.
  const double margin = 1e-8;
  std::int64_t checked = 0, ambiguous_nodes = 0;
  double worst = 0;
  auto interp = [&](double s1, double v1) {
    const double a = std::clamp((s1 + 10) / h0, 0.0, n0 - 1.0);
    const double b = std::clamp((v1 + 5) / h1, 0.0, n1 - 1.0);
    const int ia = std::min(static_cast<int>(a), n0 - 2), ib = std::min(static_cast<int>(b), n1 - 2);
    const double fa = a - ia, fb = b - ib;
    return (1 - fa) * (1 - fb) * node_value(ia, ib) + fa * (1 - fb) * node_value(ia + 1, ib) +
           (1 - fa) * fb * node_value(ia, ib + 1) + fa * fb * node_value(ia + 1, ib + 1);
  };
  for (int i = 0; i < n0; ++i) {
    for (int j = 0; j < n1; ++j) {
      // Node coordinates as weighted means of the box ends (exact ends, symmetric about 0).
      const double ds = (-10.0 * (n0 - 1 - i) + 10.0 * i) / (n0 - 1);
      const double dv = (-5.0 * (n1 - 1 - j) + 5.0 * j) / (n1 - 1);
      if (std::abs(ds) <= 0.1 && std::abs(dv) <= 0.1) continue;  // goal node: F = 1
      // Per action the value of the successor; on a classification edge every value the
      // successor could take (violation -1, goal +1, interpolated) is admitted.
      double best_lo = -2, best_hi = -2;
      bool ambiguous = false;
      for (const auto& act : model->actions()) {
        const double u = act[0];
        const double s1 = ds + dv * dt - u * dt * dt / 2, v1 = dv - u * dt;
        bool edge = false;
        for (double e : {std::abs(s1) - 10, std::abs(v1) - 5, std::abs(s1) - 0.1, std::abs(v1) - 0.1})
          edge |= std::abs(e) < margin;
        double q;
        if (std::abs(s1) > 10 || std::abs(v1) > 5) {
          q = -1;
        } else if (std::abs(s1) <= 0.1 && std::abs(v1) <= 0.1) {
          q = 1;
        } else {
          q = interp(s1, v1);
        }
        double lo = q, hi = q;
        if (edge) {
          ambiguous = true;
          const double alt = interp(s1, v1);
          lo = std::min(lo, alt);
          hi = std::max(hi, alt);
          if (std::abs(std::abs(s1) - 10) < margin || std::abs(std::abs(v1) - 5) < margin) lo = -1;
          if (std::abs(std::abs(s1) - 0.1) < margin || std::abs(std::abs(v1) - 0.1) < margin) hi = 1;
        }
        best_lo = std::max(best_lo, lo);
        best_hi = std::max(best_hi, hi);
      }
      ambiguous_nodes += ambiguous;
      ++checked;
      const double f = node_value(i, j);
      const double out = std::max({0.0, gamma * best_lo - f, f - gamma * best_hi});
      worst = std::max(worst, out);
    }
  }
  // The solver returns F = D F_prev with ‖F_prev - D F_prev‖ = residual, so
  // ‖F - D F‖ ≤ γ residual; the integrator's successor error (~1e-10 m) moves an
  // interpolated value by at most |∇F| 1e-10 ≲ (2 / h) 1e-10.
  const double tol = gamma * s.summary.residual + 2.0 / h1 * 1e-10 + 1e-12;
  EXPECT_LE(worst, tol) << "checked " << checked << " nodes";
  EXPECT_LT(ambiguous_nodes, checked / 5) << "too many nodes on a classification edge";
}

TEST(FrOperator, IsAGammaContractionOnRandomPairs) {
  const auto acc = Make("acc");
  const Grid g = LoadGrid("acc-coarse", *acc);
  const auto lake = Make("frozen-lake", {"slippery=true"});
  for (const Model* m : {acc.get(), lake.get()}) {
    const SuccessorTable t = TableOf(*m, &g);
    std::mt19937 rng(5);
    std::uniform_real_distribution<double> u(-1, 1);
    std::uniform_int_distribution<int> pick(0, t.num_actions() - 1);
    for (int trial = 0; trial < 5; ++trial) {
      std::vector<double> F1 = t.InitialValues(), F2 = F1, o1, o2;
      for (std::int64_t i : t.free_nodes()) {
        F1[i] = u(rng);
        F2[i] = u(rng);
      }
      std::vector<std::int32_t> pi(t.num_nodes());
      for (auto& a : pi) a = pick(rng);
      double d_in = 0;
      for (std::size_t i = 0; i < F1.size(); ++i) d_in = std::max(d_in, std::abs(F1[i] - F2[i]));
      for (int op = 0; op < 2; ++op) {
        for (Semantics sem : {Semantics::kExpected, Semantics::kSure}) {
          if (op == 0) {
            ApplyFrOperator(t, m->gamma(), pi, F1, o1, sem);
            ApplyFrOperator(t, m->gamma(), pi, F2, o2, sem);
          } else {
            ApplyRiskyBellman(t, m->gamma(), F1, o1, sem);
            ApplyRiskyBellman(t, m->gamma(), F2, o2, sem);
          }
          double d_out = 0;
          for (std::size_t i = 0; i < o1.size(); ++i) d_out = std::max(d_out, std::abs(o1[i] - o2[i]));
          EXPECT_LE(d_out, m->gamma() * d_in * (1 + 1e-12)) << m->name() << " op " << op;
        }
      }
    }
  }
}

TEST(RiskyBellman, JacobiAndGaussSeidelAgreeWithinTheirBounds) {
  const auto model = Make("acc");
  const Grid g = LoadGrid("acc-coarse", *model);
  const SuccessorTable t = TableOf(*model, &g);
  const FrSolution j = Solve(t, model->gamma(), Method::kJacobi);
  const FrSolution s = Solve(t, model->gamma(), Method::kGaussSeidel);
  ASSERT_EQ(j.summary.termination, Termination::kConverged);
  EXPECT_LE(j.summary.residual, 1e-9);
  EXPECT_LE(s.summary.residual, 1e-9);
  const double tol = j.summary.bound + s.summary.bound;
  for (std::int64_t i = 0; i < t.num_nodes(); ++i) ASSERT_NEAR(j.F[i], s.F[i], tol) << i;
}

// Both kernels (the scalar node-order path and the column sweep at every instruction set
// this machine runs), both methods, both semantics (the scalar path: expected only).
TEST(RiskyBellman, ResultsAreBitwiseIdenticalForOneAndTwoThreads) {
  const auto model = Make("acc");
  const Grid g = LoadGrid("acc-coarse", *model);
  const SuccessorTable t = TableOf(*model, &g);
  ASSERT_TRUE(ColumnSweep::Applies(t));
  Progress quiet(false);
  struct Kernel {
    SweepKernel kernel;
    SimdLevel simd;
  };
  std::vector<Kernel> kernels = {{SweepKernel::kScalar, SimdLevel::kAuto}};
  for (SimdLevel l : {SimdLevel::kGeneric, SimdLevel::kAvx2, SimdLevel::kAvx512})
    if (SimdLevelSupported(l)) kernels.push_back({SweepKernel::kColumns, l});
  for (const Kernel& k : kernels) {
    for (Method m : {Method::kGaussSeidel, Method::kJacobi}) {
      for (Semantics sem : {Semantics::kExpected, Semantics::kSure}) {
        if (k.kernel == SweepKernel::kScalar && sem == Semantics::kSure) continue;  // slow
        SolverOptions o;
        o.method = m;
        o.semantics = sem;
        o.kernel = k.kernel;
        o.simd = k.simd;
        omp_set_num_threads(1);
        const FrSolution one = SolveRiskyBellman(t, model->gamma(), o, quiet);
        omp_set_num_threads(2);
        const FrSolution two = SolveRiskyBellman(t, model->gamma(), o, quiet);
        const std::string what = one.summary.kernel + " " + ToString(m) + " " + ToString(sem);
        EXPECT_EQ(one.summary.sweeps, two.summary.sweeps) << what;
        EXPECT_EQ(one.F, two.F) << what;
        EXPECT_EQ(one.policy, two.policy) << what;
      }
    }
  }
}

// The column sweep (solve/column_sweep.h) against the scalar operator of operators.h: one
// Jacobi application to a random F gives the same values up to rounding (the summation
// order and FMA contraction differ), at every instruction set this machine runs, for both
// semantics, on ACC and on a 6-D quadrotor-hover grid (two leading drift-free axes, simplex
// stencils). The transposition round-trips exactly.
// A 3-D file model whose one drift-free axis (phi, periodic) sits between the two others,
// so the sub-node is scattered over axes 0 and 2, and whose phase moves both ways by up to
// several cells per step (phi' = 40 (q + r)): stencils wrap across the seam from either
// side, partly and wholly.
const char kScatteredModel[] = R"toml(name = "scattered"
dt = 0.05
gamma = 0.95
[[state]]
name = "q"
unit = "1"
lo = -1.0
hi = 1.0
[[state]]
name = "phi"
unit = "rad"
lo = 0.0
hi = "2*pi"
periodic = true
[[state]]
name = "r"
unit = "1"
lo = -1.0
hi = 1.0
[[action]]
name = "u"
values = [-1, 0, 1]
[dynamics]
q = "u - q"
phi = "40*(q + r)"
r = "0.5*u - r*q"
[[constraint]]
h = "abs(r) - 0.9"
[[goal]]
where = "abs(phi - 3) + abs(q) <= 0.4"
)toml";

std::string WriteScatteredModel(const std::string& extra = "") {
  const std::string path = ::testing::TempDir() + "/scattered-model.toml";
  std::ofstream(path) << extra << kScatteredModel;
  return path;
}

struct StorageCase {
  std::string label;
  std::function<std::unique_ptr<Model>()> model;
  std::function<Grid(const Model&)> grid;
  bool wraps;  // pairs of class PairClass::kWraps expected
};

std::ostream& operator<<(std::ostream& os, const StorageCase& c) { return os << c.label; }

Grid UniformGrid(const Model& m, std::vector<int> n, Interpolation interp) {
  std::vector<Axis> axes;
  const auto state = dynamic_cast<const ContinuousModel&>(m).state();
  for (size_t d = 0; d < state.size(); ++d)
    axes.push_back({state[d].name, state[d].unit, state[d].lo, state[d].hi, n[d],
                    state[d].periodic});
  return Grid(axes, interp);
}

std::vector<StorageCase> StorageCases() {
  // ω·dt in phase cells of an 8-node phase axis: 1.5 (o = 1: partial and whole wraps) and
  // -1.5 (o = -2 ≡ 6), on a circle small enough (radius 0.05) that the reference's jump of
  // 1.5 cells (0.06 m) keeps some successors within the tracking constraint.
  const double cell = 2 * M_PI / 8 / 0.02;
  return {
      {"acc_leading", [] { return Make("acc"); },
       [](const Model& m) { return LoadGrid("acc-coarse", m); }, false},
      {"quad_hover_leading", [] { return Make("quad-hover"); },
       [](const Model& m) { return UniformGrid(m, {7, 7, 7, 7, 7, 7}, Interpolation::kSimplex); },
       false},
      {"quad_track_coarse", [] { return Make("quad-track"); },
       [](const Model& m) { return LoadGrid("quad-track-coarse", m); }, true},
      {"quad_track_fast_phase",
       [cell] { return Make("quad-track", {Str("omega=", 1.5 * cell), "radius=0.05"}); },
       [](const Model& m) {
         return UniformGrid(m, {5, 5, 3, 3, 3, 3, 8}, Interpolation::kSimplex);
       },
       true},
      {"quad_track_backward_phase",
       [cell] { return Make("quad-track", {Str("omega=", -1.5 * cell), "radius=0.05"}); },
       [](const Model& m) {
         return UniformGrid(m, {5, 5, 3, 3, 3, 3, 8}, Interpolation::kMultilinear);
       },
       true},
      {"scattered_periodic",
       [] {
         const auto file = models::ReadModelFile(WriteScatteredModel());
         return file->entry().make(file->entry().defaults());
       },
       [](const Model& m) { return UniformGrid(m, {9, 12, 7}, Interpolation::kMultilinear); },
       true},
  };
}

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
       [](const Model& m) { return UniformGrid(m, {6, 6, 6, 6, 6, 6}, Interpolation::kSimplex); },
       false}};
  for (const StorageCase& c : StorageCases())
    if (c.label.rfind("quad_track", 0) == 0) cases.push_back(c);
  return cases;
}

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
  EXPECT_EQ(BestSimdLevel(), SimdLevelSupported(SimdLevel::kAvx2) ? SimdLevel::kAvx2
                                                                  : SimdLevel::kGeneric);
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
        std::int64_t clear = 0;
        for (std::int64_t i : t.free_nodes()) {
          double best = -2, second = -2;
          for (int a = 0; a < t.num_actions(); ++a) {
            const double q = QValue(t, ref.F.data(), i, a, sem);
            if (q > best) {
              second = best;
              best = q;
            } else if (q > second) {
              second = q;
            }
          }
          if (best - second > 2 * tol + 1e-12) {
            ++clear;
            ASSERT_EQ(c.policy[i], ref.policy[i]) << what << " node " << i;
          }
        }
        // (Under sure semantics many actions tie exactly; only expected semantics has a
        // clear best action on most nodes.)
        if (sem == Semantics::kExpected) {
          EXPECT_GT(clear, static_cast<std::int64_t>(t.free_nodes().size()) / 10) << what;
        }
      }
    }
  }
}

TEST(FrOperator, DirectUmfpackSolveMatchesIterationWithinTheBound) {
  const auto acc = Make("acc");
  const Grid g = LoadGrid("acc-coarse", *acc);
  const auto lake = Make("frozen-lake", {"slippery=true"});
  for (const Model* m : {acc.get(), lake.get()}) {
    const SuccessorTable t = TableOf(*m, &g);
    const FrSolution star = Solve(t, m->gamma());
    EvaluationOptions iterative;
    iterative.evaluation = Evaluation::kIterative;
    iterative.parallel_blocks = true;
    std::vector<double> it;
    const SolveSummary it_summary =
        EvaluatePolicy(FrSystem(t, m->gamma(), star.policy), iterative, it);
    const std::vector<double> direct = DirectFr(t, m->gamma(), star.policy);
    for (std::int64_t i = 0; i < t.num_nodes(); ++i)
      ASSERT_NEAR(direct[i], it[i], it_summary.bound + 1e-11) << m->name() << " node " << i;
    // The greedy policy of F* is optimal: F^π = F* within both bounds.
    for (std::int64_t i = 0; i < t.num_nodes(); ++i)
      ASSERT_NEAR(direct[i], star.F[i], star.summary.bound / (1 - m->gamma()) + 1e-9) << i;
  }
}

// Continuous-time braking condition: with |u| ≤ 1 a state is safe iff |Δs| ≤ 10 and
// |Δs + Δv|Δv|/2| ≤ 10. The grid answer may differ only in a thin band around the
// boundary: interpolation blurs it by a few cells, and the discrete-time check of the
// constraint (only at multiples of dt) moves it by at most u dt²/8 = 0.00125 m.
TEST(RiskyBellman, AccFeasibleSetMatchesTheBrakingConditionUpToABandOfCells) {
  const auto model = Make("acc");
  const Grid g = LoadGrid("acc-coarse", *model);
  const SuccessorTable t = TableOf(*model, &g);
  const FrSolution s = Solve(t, model->gamma());
  const double h = g.axis(0).spacing();
  const double band = 3 * h;
  std::int64_t disagree = 0, feasible = 0;
  double worst = 0;
  double x[2];
  for (std::int64_t i = 0; i < t.num_nodes(); ++i) {
    g.Point(i, x);
    const double stop = x[0] + x[1] * std::abs(x[1]) / 2;
    const bool exact = std::abs(x[0]) <= 10 && std::abs(stop) <= 10;
    const bool grid = Classify(s.F[i], s.summary.bound) != RegionLabel::kInfeasible;
    feasible += grid;
    if (exact != grid) {
      ++disagree;
      worst = std::max(worst, std::abs(std::abs(stop) - 10));
    }
  }
  EXPECT_LE(worst, band) << disagree << " disagreeing nodes";
  EXPECT_GT(feasible, t.num_nodes() / 2);
}

TEST(RiskyBellman, AccGoalIsReachableFromEveryFeasibleNode) {
  // Bang-bang control reaches the goal from every safe state, so {F = 0} is empty.
  const auto model = Make("acc");
  const Grid g = LoadGrid("acc-coarse", *model);
  const SuccessorTable t = TableOf(*model, &g);
  const FrSolution s = Solve(t, model->gamma());
  const RegionReport r = CountRegions(s.F, t.num_nodes(), s.summary.bound, 1.0, {});
  EXPECT_EQ(r.unreachable.count, 0);
  EXPECT_EQ(r.fr.count + r.infeasible.count, t.num_nodes());
}

TEST(Successors, AccStencilsReproduceTheClosedFormFlow) {
  // Multilinear weights reproduce affine functions, so Σ_k w_k x_k = x' exactly; with the
  // drift-free shift and ERKStep at rtol 1e-10 the successor matches the closed form
  // Δs' = Δs + Δv dt - u dt²/2, Δv' = Δv - u dt to ~1e-10.
  const auto model = Make("acc");
  const Grid g = LoadGrid("acc-coarse", *model);
  const SuccessorTable t = TableOf(*model, &g);
  double x[2], node[2];
  std::vector<std::int32_t> sidx(t.stencil_size());
  std::vector<double> sw(t.stencil_size());
  std::int64_t interpolated = 0;
  double worst = 0;
  for (std::int64_t i : t.free_nodes()) {
    g.Point(i, x);
    for (int a = 0; a < t.num_actions(); ++a) {
      const double u = model->actions()[a][0];
      const double s1 = x[0] + x[1] * 0.1 - u * 0.005, v1 = x[1] - u * 0.1;
      t.PairStencil(i, a, sidx.data(), sw.data());
      if (sidx[0] >= t.num_nodes() && sw[0] == 1.0) continue;  // sink
      double ps = 0, pv = 0;
      for (int k = 0; k < t.stencil_size(); ++k) {
        g.Point(sidx[k], node);
        ps += sw[k] * node[0];
        pv += sw[k] * node[1];
      }
      worst = std::max({worst, std::abs(ps - s1), std::abs(pv - v1)});
      ++interpolated;
    }
  }
  EXPECT_GT(interpolated, 100000);
  EXPECT_LE(worst, 1e-9);
}

// The absolute stencil as (node, weight) sorted by node, entries of one node summed.
std::vector<std::pair<std::int32_t, double>> StencilOf(const SuccessorTable& t, std::int64_t i,
                                                       int a) {
  std::vector<std::int32_t> idx(t.stencil_size());
  std::vector<double> w(t.stencil_size());
  t.PairStencil(i, a, idx.data(), w.data());
  std::vector<std::pair<std::int32_t, double>> e;
  for (int k = 0; k < t.stencil_size(); ++k) e.emplace_back(idx[k], w[k]);
  std::sort(e.begin(), e.end());
  std::vector<std::pair<std::int32_t, double>> merged;
  for (const auto& [j, wj] : e) {
    if (!merged.empty() && merged.back().first == j) {
      merged.back().second += wj;
    } else {
      merged.emplace_back(j, wj);
    }
  }
  return merged;
}

// The translation-invariant storage is an exact re-encoding of the explicit table: for every
// pair the same class and the same absolute stencil (node by node, up to the snapping of
// fractions < 1e-10), hence the same Q on a random F, the same F* and the same F^π by the
// direct solve. Drift-free axes
// leading (ACC, hover), leading plus a trailing periodic phase (quad-track), and scattered
// around a periodic one (a file model), where stencils wrap across the seam.
class InvariantStorage : public ::testing::TestWithParam<StorageCase> {};

TEST_P(InvariantStorage, GivesTheSameStencilAndQAsTheExplicitTableForEveryPair) {
  const auto model = GetParam().model();
  const auto& c = dynamic_cast<const ContinuousModel&>(*model);
  const Grid g = GetParam().grid(*model);
  ASSERT_TRUE(InvariantStorageApplies(c, g));
  Progress quiet(false);
  SuccessorOptions o;
  o.storage = TableStorage::kExplicit;
  const SuccessorTable te = BuildSuccessors(c, g, o, quiet);
  o.storage = TableStorage::kInvariant;
  const SuccessorTable ti = BuildSuccessors(c, g, o, quiet);
  ASSERT_TRUE(ti.invariant());
  EXPECT_EQ(ti.stats().invariant_fallbacks, 0);
  EXPECT_EQ(ti.stats().pairs_to_goal, te.stats().pairs_to_goal);
  EXPECT_EQ(ti.stats().pairs_to_violation, te.stats().pairs_to_violation);
  EXPECT_EQ(ti.stats().out_of_box_face, te.stats().out_of_box_face);
  if (GetParam().wraps) {
    EXPECT_GT(ti.stats().pairs_wrapping, 0);
  } else {
    EXPECT_EQ(ti.stats().pairs_wrapping, 0);
  }
  // Snapping moves a fraction by < 1e-10, so a weight by < 2e-10.
  const double tol = 2e-10 + 1e-12;
  double worst_w = 0;
  std::int64_t mismatched = 0;
  for (std::int64_t i : te.free_nodes()) {
    for (int a = 0; a < te.num_actions(); ++a) {
      const auto ex = StencilOf(te, i, a), in = StencilOf(ti, i, a);
      // Walk both sorted stencils; a node missing from one has weight 0 there.
      for (size_t p = 0, q = 0; p < ex.size() || q < in.size();) {
        const bool take_e = q == in.size() || (p < ex.size() && ex[p].first <= in[q].first);
        const bool take_i = p == ex.size() || (q < in.size() && in[q].first <= ex[p].first);
        const std::int32_t j = take_e ? ex[p].first : in[q].first;
        const double we = take_e ? ex[p++].second : 0.0, wi = take_i ? in[q++].second : 0.0;
        const double d = std::abs(we - wi);
        worst_w = std::max(worst_w, d);
        if (d > tol && ++mismatched <= 5)
          ADD_FAILURE() << "node " << i << " action " << a << ": index " << j << " weight "
                        << we << " explicit vs " << wi;
      }
    }
  }
  EXPECT_EQ(mismatched, 0);
  EXPECT_LE(worst_w, tol);
  std::mt19937 rng(9);
  std::uniform_real_distribution<double> u(-1, 1);
  std::vector<double> F = te.InitialValues();
  for (std::int64_t i : te.free_nodes()) F[i] = u(rng);
  // Expected semantics: the same weights up to rounding. (Sure semantics takes the minimum
  // over the entries of positive weight, and the explicit table keeps weights of ~1e-14
  // that are rounding noise where the invariant one snaps a fraction of < 1e-10 to 0; the
  // two supports then differ, so it is compared on the solution below only.)
  double worst = 0;
  for (std::int64_t i : te.free_nodes())
    for (int a = 0; a < te.num_actions(); ++a)
      worst = std::max(worst, std::abs(QValue(te, F.data(), i, a, Semantics::kExpected) -
                                       QValue(ti, F.data(), i, a, Semantics::kExpected)));
  // Snapping moves a weight by at most 1e-10 per entry, |F| <= 1.
  EXPECT_LE(worst, ti.stencil_size() * 2e-10 + 1e-12);
  const FrSolution se = Solve(te, model->gamma()), si = Solve(ti, model->gamma());
  for (std::int64_t i = 0; i < te.num_nodes(); ++i)
    ASSERT_NEAR(se.F[i], si.F[i], se.summary.bound + si.summary.bound + 1e-12);
  // The direct sparse solve of F^π (built from PairStencil) agrees too: Q differs by at most
  // the bound above per step, so F^π by that over 1 - γ.
  const std::vector<double> de = DirectFr(te, model->gamma(), se.policy);
  const std::vector<double> di = DirectFr(ti, model->gamma(), se.policy);
  for (std::int64_t i = 0; i < te.num_nodes(); ++i)
    ASSERT_NEAR(de[i], di[i], (ti.stencil_size() * 2e-10 + 1e-12) / (1 - model->gamma())) << i;
}

INSTANTIATE_TEST_SUITE_P(Successors, InvariantStorage, ::testing::ValuesIn(StorageCases()),
                         [](const auto& info) { return info.param.label; });

TEST(Successors, InvariantStorageIsRefusedWithoutDriftFreeAxes) {
  const auto file = models::ReadModelFile(WriteScatteredModel("drift_free = []\n"));
  const auto model = file->entry().make(file->entry().defaults());
  const auto& c = dynamic_cast<const ContinuousModel&>(*model);
  const Grid g = UniformGrid(*model, {5, 6, 5}, Interpolation::kMultilinear);
  EXPECT_FALSE(InvariantStorageApplies(c, g));
  SuccessorOptions o;
  o.storage = TableStorage::kInvariant;
  Progress quiet(false);
  try {
    BuildSuccessors(c, g, o, quiet);
    FAIL();
  } catch (const UserError& e) {
    EXPECT_NE(std::string(e.what()).find("does not admit invariant storage"), std::string::npos);
  }
  o.storage = TableStorage::kAuto;
  EXPECT_FALSE(BuildSuccessors(c, g, o, quiet).invariant());
}

TEST(Successors, QuadTrackUsesTheInvariantTableAndItsEstimate) {
  // The estimate the CLI refuses grids with is the invariant one: one class byte per pair
  // plus the sub-node stencils (and wrap steps), not 12 K bytes per pair; and the column
  // sweep's plan (column, row and step per sub-node stencil entry; at most one run of
  // wrapped pairs per 8 phase rows of a sub-node and action, 9 bytes each).
  const auto model = Make("quad-track");
  const auto& c = dynamic_cast<const ContinuousModel&>(*model);
  const Grid g = LoadGrid("quad-track-coarse", *model);
  SuccessorOptions o;
  o.rewards = false;
  const double est = EstimateSolveBytes(c, g, o);
  EXPECT_TRUE(PlanTableLayout(c, g, o).invariant());
  const double pairs = double(g.size()) * c.num_actions();
  const std::int64_t sub = 5 * 5 * 5 * 5;
  EXPECT_DOUBLE_EQ(est, pairs + sub * c.num_actions() * g.stencil_size() * (12.0 + 4.0) +
                            g.size() * 37.0 +
                            sub * c.num_actions() * g.stencil_size() * (8.0 + 4.0) +
                            pairs / 8 * 9.0);
  o.storage = TableStorage::kExplicit;
  EXPECT_GT(EstimateSolveBytes(c, g, o), 15 * est);  // 19.5x on this grid
  Progress quiet(false);
  o.storage = TableStorage::kAuto;
  const SuccessorTable t = BuildSuccessors(c, g, o, quiet);
  EXPECT_TRUE(t.invariant());
  EXPECT_EQ(t.layout().sub_size, sub);
  EXPECT_EQ(t.layout().sub_div, 8);  // the phase axis (8 nodes) trails the sub-node axes
  ASSERT_EQ(t.layout().wrap_axes.size(), 1u);
  EXPECT_EQ(t.layout().wrap_axes[0].n, 8);
  // ω·dt is 8/250 of a phase cell: a stencil wraps iff its node is on the last phase node.
  std::int64_t wrapping = 0, wrong = 0;
  for (std::int64_t i : t.free_nodes()) {
    for (int a = 0; a < t.num_actions(); ++a) {
      const PairClass cls = t.pair_class(i, a);
      wrapping += cls == PairClass::kWraps;
      wrong += (cls == PairClass::kWraps) !=
               (i % 8 == 7 && cls != PairClass::kGoal && cls != PairClass::kViolation);
    }
  }
  EXPECT_EQ(wrong, 0);
  EXPECT_GT(wrapping, 0);
  EXPECT_EQ(t.stats().pairs_wrapping, wrapping);
}

// The column plan describes quad-track's table (trailing periodic phase), but the default
// kernel keeps the scalar sweep there (it measured faster on quad-track-fine) and takes
// columns only when asked; on a scattered sub-node the plan does not apply: auto falls back
// to the scalar sweep and asking for columns is refused.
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

TEST(Successors, QuadTrackFineIsEstimatedWithinItsBudgetBeforeAllocation) {
  // grids/quad-track-fine.toml is sized to an estimate of at most 14 GB for `frdp solve`
  // (no rewards), invariant storage; the explicit table would need over 300 GB.
  const auto model = Make("quad-track");
  const auto& c = dynamic_cast<const ContinuousModel&>(*model);
  const Grid g = LoadGrid("quad-track-fine", *model);
  EXPECT_EQ(g.size(), 33LL * 21 * 9 * 9 * 9 * 7 * 64);
  SuccessorOptions o;
  o.rewards = false;
  EXPECT_LE(EstimateSolveBytes(c, g, o), 14e9);
  EXPECT_TRUE(PlanTableLayout(c, g, o).invariant());
  o.storage = TableStorage::kExplicit;
  EXPECT_GT(EstimateSolveBytes(c, g, o), 300e9);
}

TEST(Successors, OutOfBoxSuccessorsAreViolationsCountedPerFace) {
  // On a box narrower than the motion, pairs leave through the faces they move towards.
  const auto model = Make("acc");
  const Grid g({{"ds", "m", -1, 1, 11, false}, {"dv", "m/s", 2, 3, 6, false}});
  const SuccessorTable t = TableOf(*model, &g);
  // Δv ≥ 2 > 0 moves Δs up: nodes near Δs = 1 leave through ds/hi, never ds/lo.
  EXPECT_GT(t.stats().out_of_box_face[1], 0);
  EXPECT_EQ(t.stats().out_of_box_face[0], 0);
  // u = +1 lowers Δv by 0.1: from Δv = 2 it leaves through dv/lo.
  EXPECT_GT(t.stats().out_of_box_face[2], 0);
  std::int64_t faces = 0;
  for (auto c : t.stats().out_of_box_face) faces += c;
  EXPECT_EQ(faces, t.stats().out_of_box);
  EXPECT_LE(t.stats().out_of_box, t.stats().pairs_to_violation);
}

}  // namespace
}  // namespace frdp
