// Micro-benchmarks of the hot paths: successor building, one fused risky-Bellman sweep
// (max over actions), and interpolation stencils. Run: build/bench/frdp_bench
#include <benchmark/benchmark.h>

#include <cmath>
#include <random>

#include "common/error.h"
#include "dynamics/integrator.h"
#include "dynamics/successors.h"
#include "model/registry.h"
#include "models/file_model.h"
#include "solve/column_sweep.h"
#include "solve/risky_bellman.h"

namespace frdp {
namespace {

Grid AccGrid(int n0, int n1) {
  return Grid({{"ds", "m", -10, 10, n0, false}, {"dv", "m/s", -5, 5, n1, false}});
}

void BM_AccSuccessors(benchmark::State& state) {
  const auto model = MakeModel("acc", FindModel("acc").defaults());
  const auto& acc = dynamic_cast<const ContinuousModel&>(*model);
  const Grid g = AccGrid(static_cast<int>(state.range(0)), static_cast<int>(state.range(0)) / 2 + 1);
  Progress quiet(false);
  for (auto _ : state) {
    SuccessorTable t = BuildSuccessors(acc, g, {}, quiet);
    benchmark::DoNotOptimize(t);
  }
  state.SetItemsProcessed(state.iterations() * g.size() * acc.num_actions());
}
BENCHMARK(BM_AccSuccessors)->Arg(201)->Arg(1001)->Unit(benchmark::kMillisecond)->UseRealTime();

// Quadrotor hover successors on a 6-D grid (simplex stencils): pairs per second, and the
// largest deviation of the successor states from a tight-tolerance (rtol 1e-13) reference,
// in state units, as a counter.
void BM_QuadHoverSuccessors(benchmark::State& state) {
  const auto model = MakeModel("quad-hover", FindModel("quad-hover").defaults());
  const auto& quad = dynamic_cast<const ContinuousModel&>(*model);
  const int n = static_cast<int>(state.range(0));
  std::vector<Axis> axes;
  for (const StateAxis& a : quad.state()) axes.push_back({a.name, a.unit, a.lo, a.hi, n, a.periodic});
  const Grid g(axes, Interpolation::kSimplex);
  Progress quiet(false);
  for (auto _ : state) {
    SuccessorTable t = BuildSuccessors(quad, g, {}, quiet);
    benchmark::DoNotOptimize(t);
  }
  state.SetItemsProcessed(state.iterations() * g.size() * quad.num_actions());
  // Accuracy against a tight reference on a sample of (state, action) pairs.
  FlowIntegrator normal(quad, {}), tight(quad, {1e-13, 1e-15});
  std::mt19937 rng(3);
  double dev = 0;
  std::vector<double> x(6), y1(6), y2(6);
  for (int k = 0; k < 2000; ++k) {
    for (int d = 0; d < 6; ++d)
      x[d] = std::uniform_real_distribution<double>(axes[d].lo, axes[d].hi)(rng);
    const auto& u = quad.actions()[k % quad.num_actions()];
    normal.Step(x.data(), u.data(), quad.dt(), y1.data());
    tight.Step(x.data(), u.data(), quad.dt(), y2.data());
    for (int d = 0; d < 6; ++d) dev = std::max(dev, std::abs(y1[d] - y2[d]));
  }
  state.counters["max_dev_vs_rtol1e-13"] = dev;
}
BENCHMARK(BM_QuadHoverSuccessors)->Arg(9)->Arg(11)->Unit(benchmark::kMillisecond)->UseRealTime();
// The same successor building for the ACC written as a model file (models/examples/acc.toml):
// what evaluating muparser expressions instead of compiled code costs (target: at most 3x).
// Arg 1: the file as shipped (f, h, r expressions; the goal box a native shape). Arg 2:
// every function an expression (the goal as `where = "abs(ds) <= goal_ds && ..."`).
void BM_AccFileSuccessors(benchmark::State& state) {
  const std::string path = std::string(FRDP_SOURCE_DIR) + "/models/examples/acc.toml";
  std::string text = models::ReadModelFile(path)->text();
  if (state.range(1) == 2) {
    const size_t at = text.find("inside_box = { ds = [");
    text.replace(at, text.find('\n', at) - at,
                 "where = \"abs(ds) <= goal_ds && abs(dv) <= goal_dv\"");
  }
  const auto file = models::ParseModelFile(text, path);
  const auto model = file->entry().make(file->entry().defaults());
  const auto& acc = dynamic_cast<const ContinuousModel&>(*model);
  const Grid g =
      AccGrid(static_cast<int>(state.range(0)), static_cast<int>(state.range(0)) / 2 + 1);
  Progress quiet(false);
  for (auto _ : state) {
    SuccessorTable t = BuildSuccessors(acc, g, {}, quiet);
    benchmark::DoNotOptimize(t);
  }
  state.SetItemsProcessed(state.iterations() * g.size() * acc.num_actions());
}
BENCHMARK(BM_AccFileSuccessors)
    ->Args({201, 1})
    ->Args({201, 2})
    ->Args({1001, 1})
    ->Args({1001, 2})
    ->Unit(benchmark::kMillisecond);

// One fused risky-Bellman sweep (Jacobi, max over 21 actions) on ACC. Arg 1: 0 explicit
// table (bytes counted: 12 per stencil entry read), 1 translation-invariant table (pairs/s).
void BM_AccRiskyBellmanSweep(benchmark::State& state) {
  const auto model = MakeModel("acc", FindModel("acc").defaults());
  const auto& acc = dynamic_cast<const ContinuousModel&>(*model);
  const Grid g = AccGrid(static_cast<int>(state.range(0)), static_cast<int>(state.range(0)) / 2 + 1);
  Progress quiet(false);
  SuccessorOptions o;
  o.rewards = false;
  o.storage = state.range(1) ? TableStorage::kInvariant : TableStorage::kExplicit;
  const SuccessorTable t = BuildSuccessors(acc, g, o, quiet);
  std::vector<double> F = t.InitialValues(), out;
  for (auto _ : state) {
    benchmark::DoNotOptimize(ApplyRiskyBellman(t, 0.99, F, out, Semantics::kExpected));
    F.swap(out);
  }
  const double pairs = double(t.free_nodes().size()) * t.num_actions();
  if (!t.invariant())
    state.SetBytesProcessed(
        static_cast<std::int64_t>(state.iterations() * pairs * t.stencil_size() * (4 + 8)));
  state.SetItemsProcessed(static_cast<std::int64_t>(state.iterations() * pairs));
}
BENCHMARK(BM_AccRiskyBellmanSweep)
    ->Args({201, 0})
    ->Args({1001, 0})
    ->Args({1001, 1})
    ->Unit(benchmark::kMillisecond)
    ->UseRealTime();

// The same Jacobi sweep by the column kernel (solve/column_sweep.h) on the invariant
// table, values kept transposed as the solver keeps them for the whole solve. Arg 1: SIMD
// level (0 best here, 1 generic SSE2, 2 AVX2, 3 AVX-512); arg 2: 1 to include transposing F
// into columns and back in every sweep (what a one-off application in node order costs).
void BM_AccColumnSweep(benchmark::State& state) {
  const auto model = MakeModel("acc", FindModel("acc").defaults());
  const auto& acc = dynamic_cast<const ContinuousModel&>(*model);
  const Grid g = AccGrid(static_cast<int>(state.range(0)), static_cast<int>(state.range(0)) / 2 + 1);
  const SimdLevel level = static_cast<SimdLevel>(state.range(1));
  if (!SimdLevelSupported(level)) {
    state.SkipWithError("SIMD level not supported here");
    return;
  }
  Progress quiet(false);
  SuccessorOptions o;
  o.rewards = false;
  o.storage = TableStorage::kInvariant;
  const SuccessorTable t = BuildSuccessors(acc, g, o, quiet);
  const ColumnSweep cs(t, Semantics::kExpected, level);
  std::vector<double> F = t.InitialValues(), Ft(cs.column_values()), Gt(cs.column_values());
  cs.ToColumns(F.data(), Ft.data());
  const bool transpose = state.range(2) != 0;
  for (auto _ : state) {
    if (transpose) cs.ToColumns(F.data(), Ft.data());
    benchmark::DoNotOptimize(cs.Jacobi(0.99, Ft.data(), Gt.data()));
    if (transpose) {
      cs.FromColumns(Gt.data(), F.data());
    } else {
      Ft.swap(Gt);
    }
  }
  state.SetLabel(ToString(cs.level()));
  state.SetItemsProcessed(static_cast<std::int64_t>(
      state.iterations() * double(t.free_nodes().size()) * t.num_actions()));
}
BENCHMARK(BM_AccColumnSweep)
    ->Args({201, 0, 0})
    ->Args({1001, 0, 0})
    ->Args({1001, 0, 1})
    ->Args({1001, 1, 0})
    ->Args({1001, 2, 0})
    ->Args({1001, 3, 0})
    ->Unit(benchmark::kMillisecond)
    ->UseRealTime();

// STREAM triad a = b + 3 c over 3 x 512 MB (OpenMP): the memory bandwidth the sweep is
// compared against, measured in the same run. Bytes counted as STREAM does (3 x 8 per element).
void BM_StreamTriad(benchmark::State& state) {
  const std::size_t n = std::size_t(1) << 26;
  std::vector<double> a(n, 1.0), b(n, 2.0), c(n, 3.0);
  for (auto _ : state) {
#pragma omp parallel for schedule(static)
    for (std::size_t i = 0; i < n; ++i) a[i] = b[i] + 3.0 * c[i];
    benchmark::DoNotOptimize(a.data());
  }
  state.SetBytesProcessed(static_cast<std::int64_t>(state.iterations() * 3 * 8 * n));
}
BENCHMARK(BM_StreamTriad)->Unit(benchmark::kMillisecond)->UseRealTime();

void BM_Stencil(benchmark::State& state) {
  const int dim = static_cast<int>(state.range(0));
  const bool simplex = state.range(1) != 0;
  std::vector<Axis> axes;
  for (int d = 0; d < dim; ++d) axes.push_back({Str("x", d), "", -1, 1, 11, false});
  const Grid g(axes, simplex ? Interpolation::kSimplex : Interpolation::kMultilinear);
  std::mt19937 rng(1);
  std::uniform_real_distribution<double> u(-1, 1);
  std::vector<double> x(dim);
  std::vector<std::int32_t> idx(g.stencil_size());
  std::vector<double> w(g.stencil_size());
  for (auto _ : state) {
    for (double& v : x) v = u(rng);
    g.Stencil(x.data(), idx.data(), w.data());
    benchmark::DoNotOptimize(w.data());
  }
}
BENCHMARK(BM_Stencil)->Args({2, 0})->Args({6, 0})->Args({6, 1})->Args({7, 1});

}  // namespace
}  // namespace frdp

BENCHMARK_MAIN();
