// Successor tables against mathematics: ACC stencils reproduce the closed-form flow, the
// translation-invariant storage re-encodes the explicit table exactly, quad-track's
// wrapped phase and its memory estimate, and out-of-box successors counted per face.
#include <gtest/gtest.h>
#include <omp.h>

#include <algorithm>
#include <atomic>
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
  return MergedByNode(std::move(e));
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
  // Where the rows lead, the invariant table keeps its classes and kinds only as runs along
  // the rows; the kinds, like the stencils below, must be the explicit table's everywhere.
  EXPECT_EQ(ti.class_runs() != nullptr, ti.layout().RowsLead());
  EXPECT_EQ(ti.kind_runs() != nullptr, ti.layout().RowsLead());
  std::int64_t kinds_differ = 0;
  for (std::int64_t i = 0; i < te.num_nodes(); ++i) kinds_differ += te.kind(i) != ti.kind(i);
  EXPECT_EQ(kinds_differ, 0);
  for (NodeKind k : {NodeKind::kFree, NodeKind::kGoal, NodeKind::kViolation})
    EXPECT_EQ(ti.count(k), te.count(k));
  EXPECT_EQ(ti.count(NodeKind::kFree), static_cast<std::int64_t>(te.free_nodes().size()));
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
          ADD_FAILURE() << "node " << i << " action " << a << ": index " << j << " weight " << we
                        << " explicit vs " << wi;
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

// The run-length codes against the dense codes they replace: random columns of rows whose
// codes (0 mostly, 1-3 in stretches, sometimes adjacent) change at random rows; every row's
// code read back, the runs sorted, non-empty, maximal (a run ends where its code changes),
// and as many as the dense sequence has stretches of one non-zero code.
TEST(RowRuns, ReproduceTheDenseCodesTheyEncode) {
  std::mt19937 rng(20261218);
  for (int trial = 0; trial < 40; ++trial) {
    const std::int64_t S = 1 + rng() % 37, R = 1 + rng() % 300;
    const int per = 1 + static_cast<int>(rng() % 5);
    const double toggle = std::uniform_real_distribution<double>(0.005, 0.5)(rng);
    std::vector<std::uint8_t> dense(S * per * R);  // [(s · per + k) · R + r]
    std::bernoulli_distribution flip(toggle);
    for (std::int64_t q = 0; q < S * per; ++q) {
      std::uint8_t c = rng() % 2 ? 0 : 1 + rng() % 3;
      for (std::int64_t r = 0; r < R; ++r) {
        if (flip(rng)) c = rng() % 2 ? 0 : 1 + rng() % 3;
        dense[q * R + r] = c;
      }
    }
    std::int64_t counted = -1;
    const RowRuns runs = ScanRowRuns(
        S, R, per,
        [&](std::int64_t s, std::int64_t r, std::uint8_t* c) {
          for (int k = 0; k < per; ++k) c[k] = dense[(s * per + k) * R + r];
        },
        [&](std::int64_t n) { counted = n; });
    ASSERT_EQ(runs.sequences(), S * per);
    EXPECT_EQ(counted, runs.runs());
    std::int64_t stretches = 0;
    for (std::int64_t q = 0; q < S * per; ++q) {
      for (std::int64_t r = 0; r < R; ++r) {
        ASSERT_EQ(runs.At(q, r), dense[q * R + r]) << "trial " << trial << " q " << q << " r " << r;
        stretches += dense[q * R + r] != 0 && (r == 0 || dense[q * R + r - 1] != dense[q * R + r]);
      }
      for (std::int32_t j = runs.ptr[q]; j < runs.ptr[q + 1]; ++j) {
        ASSERT_LT(runs.begin[j], runs.end[j]);
        ASSERT_NE(runs.code[j], 0);
        if (j > runs.ptr[q]) {
          ASSERT_LE(runs.end[j - 1], runs.begin[j]);
          if (runs.end[j - 1] == runs.begin[j]) {
            ASSERT_NE(runs.code[j - 1], runs.code[j]);
          }
        }
      }
    }
    EXPECT_EQ(runs.runs(), stretches);
    EXPECT_DOUBLE_EQ(runs.bytes(), 9.0 * stretches + 4.0 * (S * per + 1));
  }
}

// The free-node bits against the ascending list they replace: random sets (empty, full,
// sparse, dense, sizes around word boundaries) iterated, indexed and iterated from the k-th.
TEST(FreeNodes, ReproduceTheAscendingListTheyEncode) {
  std::mt19937 rng(1812);
  for (int trial = 0; trial < 60; ++trial) {
    const std::int64_t n = trial < 6 ? std::int64_t{0} + (trial * 63) / 2 : 1 + rng() % 2000;
    const double p = trial % 5 == 0 ? 1.0 : trial % 7 == 0 ? 0.0
                                           : std::uniform_real_distribution<double>(0, 1)(rng);
    std::vector<std::uint8_t> in(n);
    std::bernoulli_distribution take(p);
    std::vector<std::int64_t> list;
    for (std::int64_t i = 0; i < n; ++i)
      if ((in[i] = take(rng))) list.push_back(i);
    const FreeNodes f(n, [&](std::int64_t i) { return in[i] != 0; });
    ASSERT_EQ(f.size(), static_cast<std::int64_t>(list.size()));
    EXPECT_EQ(f.empty(), list.empty());
    std::vector<std::int64_t> walked(f.begin(), f.end()), by_word;
    EXPECT_EQ(walked, list) << "trial " << trial;
    for (std::int64_t w = 0; w < f.words(); ++w)
      f.ForEachInWord(w, [&](std::int64_t i) { by_word.push_back(i); });
    EXPECT_EQ(by_word, list);
    for (std::int64_t k = 0; k < f.size(); ++k) ASSERT_EQ(f[k], list[k]) << "trial " << trial;
    for (std::int64_t i = 0; i < n; ++i) ASSERT_EQ(f.contains(i), in[i] != 0);
    for (int probe = 0; probe < 5 && !list.empty(); ++probe) {
      const std::int64_t k = rng() % list.size();
      std::vector<std::int64_t> tail(f.at(k), f.end());
      EXPECT_EQ(tail, std::vector<std::int64_t>(list.begin() + k, list.end()));
    }
    EXPECT_TRUE(f.at(f.size()) == f.end());
    EXPECT_DOUBLE_EQ(f.bytes(), 8.0 * (2 * ((n + 63) / 64) + 1));
  }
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
  // The estimate the CLI refuses grids with is the invariant one: 2-bit pair classes (15
  // actions in 4 bytes per node) plus the sub-node stencils (and wrap steps), not 12 K bytes
  // per pair, node kinds (a byte per node) and the free nodes (a bit per node and a count
  // per 64) and, with the default scalar sweep, three value arrays (24 bytes per node). With --kernel columns: two value arrays
  // and the column sweep's plan (column, row and step per sub-node stencil entry; at most
  // one run of wrapped pairs per 8 phase rows of a sub-node and action, 9 bytes each; the
  // sink and terminal runs at their budgets, 9 bytes each, lines = 9 · 7 · 8 rows / 8).
  const auto model = Make("quad-track");
  const auto& c = dynamic_cast<const ContinuousModel&>(*model);
  const Grid g = LoadGrid("quad-track-coarse", *model);
  SuccessorOptions o;
  o.rewards = false;
  const double est = EstimateSolveBytes(c, g, o);
  EXPECT_TRUE(PlanTableLayout(c, g, o).invariant());
  const double pairs = double(g.size()) * c.num_actions();
  const std::int64_t sub = 5 * 5 * 5 * 5;
  const double table =
      g.size() * 4.0 + sub * c.num_actions() * g.stencil_size() * (12.0 + 4.0) + g.size() * 1.0 +
      16.0 * std::ceil(g.size() / 64.0) + 8.0;
  EXPECT_DOUBLE_EQ(est, table + g.size() * 24.0);
  const double lines = 9 * 7;
  const double sa = double(sub) * c.num_actions();
  EXPECT_DOUBLE_EQ(EstimateSolveBytes(c, g, o, SweepKernel::kColumns),
                   table + g.size() * 16.0 + sa * g.stencil_size() * (8.0 + 4.0) +
                       pairs / 8 * 9.0 + sa * (4.0 + 9.0 * (2 + lines / 4)) +
                       sub * (4.0 + 9.0 * (2 + lines)));
  o.storage = TableStorage::kExplicit;
  EXPECT_GT(EstimateSolveBytes(c, g, o), 15 * est);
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

TEST(Successors, ExitsCountedAsGoalThroughOneFaceMakeItsOneStepExitsWorthGamma) {
  // The box diagnostic (SuccessorOptions::exit_goal_faces, bench/box_exits.cpp). On
  // acc-coarse (Δv spacing 0.1, box Δv ≥ -5) full acceleration u = +1 lowers Δv by 0.1 per
  // step, so every free node on the row Δv = -5 leaves through dv/lo in one step; where
  // that exit is safe (|Δs + Δv dt - dt²/2| ≤ 10) it is worth γ·1, the most a non-goal
  // node can have: F = γ exactly there. Exits through ds/lo, ds/hi violate |Δs| ≤ 10 and
  // stay violations. The region can only grow (more goal), and it must grow here.
  const auto owner = Make("acc");
  const auto& model = dynamic_cast<const ContinuousModel&>(*owner);
  const Grid g = LoadGrid("acc-coarse", model);
  Progress quiet(false);
  const SuccessorTable base = BuildSuccessors(model, g, {}, quiet);
  SuccessorOptions o;
  o.exit_goal_faces = 1u << 2;  // dv/lo
  const SuccessorTable t = BuildSuccessors(model, g, o, quiet);
  const double gamma = model.gamma();
  const FrSolution f0 = Solve(base, gamma), f1 = Solve(t, gamma);
  EXPECT_EQ(t.stats().out_of_box_face, base.stats().out_of_box_face);
  EXPECT_GT(t.stats().pairs_to_goal, base.stats().pairs_to_goal);
  EXPECT_LE(t.stats().pairs_to_goal - base.stats().pairs_to_goal, base.stats().out_of_box_face[2]);
  int checked = 0;
  double x[2];
  for (std::int64_t i = 0; i < g.size(); ++i) {
    EXPECT_GE(f1.F[i], f0.F[i] - 1e-8) << i;  // F is monotone in the goal
    g.Point(i, x);
    if (t.kind(i) != NodeKind::kFree || x[1] != -5.0) continue;
    if (std::abs(x[0] + x[1] * 0.1 - 0.005) > 10) continue;
    EXPECT_NEAR(f1.F[i], gamma, 1e-8) << "Δs = " << x[0];
    EXPECT_LT(f0.F[i], gamma - 0.01) << "Δs = " << x[0];  // far from the goal without it
    ++checked;
  }
  EXPECT_GT(checked, 150);
  // Faces whose exits violate a constraint anyway change nothing.
  o.exit_goal_faces = 0b11;  // ds/lo, ds/hi
  const SuccessorTable ds = BuildSuccessors(model, g, o, quiet);
  EXPECT_EQ(ds.stats().pairs_to_goal, base.stats().pairs_to_goal);
  EXPECT_EQ(Solve(ds, gamma).F, f0.F);
}

// ACC with its flow and constraint evaluations counted, optionally made slow, and no
// drift-free axis when `every_pair` (every pair integrated): a successor build long enough
// to be cancelled while it runs.
class CountedAcc final : public ContinuousModel {
 public:
  CountedAcc(const ContinuousModel& inner, bool every_pair, int constraint_spin)
      : ContinuousModel(inner.name(), inner.params()),
        inner_(inner),
        every_pair_(every_pair),
        spin_(constraint_spin) {
    actions_ = inner.actions();
  }
  std::string description() const override { return inner_.description(); }
  std::vector<StateAxis> state() const override { return inner_.state(); }
  std::vector<std::string> action_names() const override { return inner_.action_names(); }
  std::string default_grid() const override { return inner_.default_grid(); }
  void Rhs(const double* x, const double* u, double* xdot, ModelWorkspace* ws) const override {
    ++rhs;
    inner_.Rhs(x, u, xdot, ws);
  }
  int num_constraints() const override { return inner_.num_constraints(); }
  void Constraints(const double* x, double* h, ModelWorkspace* ws) const override {
    ++constraints;
    volatile double sink = 0;
    for (int k = 0; k < spin_; ++k) sink = sink + std::sqrt(static_cast<double>(k));
    inner_.Constraints(x, h, ws);
  }
  bool InGoal(const double* x, ModelWorkspace* ws) const override { return inner_.InGoal(x, ws); }
  double Reward(const double* x, const double* u, ModelWorkspace* ws) const override {
    return inner_.Reward(x, u, ws);
  }
  std::vector<int> drift_free_axes() const override {
    return every_pair_ ? std::vector<int>{} : inner_.drift_free_axes();
  }
  mutable std::atomic<std::int64_t> rhs = 0, constraints = 0;

 private:
  const ContinuousModel& inner_;
  bool every_pair_;
  int spin_;
};

TEST(Successors, ACancellationStopsTheParallelPhasesWithinTheItemsUnderWay) {
  // The observer asks to stop at its first report of the phase; from then on each thread
  // finishes at most the item it is on (a pair's integration, a node's stencils), so the
  // evaluations after the request are bounded by the threads, not by the pairs left.
  const auto acc = Make("acc");
  const auto& inner = dynamic_cast<const ContinuousModel&>(*acc);
  const Grid g = LoadGrid("acc-coarse", *acc);
  const std::int64_t threads = omp_get_max_threads();
  struct Case {
    const char* phase;
    bool every_pair;
    int spin;
  };
  for (const Case c :
       {Case{"integrating successors", true, 0}, Case{"successor stencils", false, 5000}}) {
    CountedAcc model(inner, c.every_pair, c.spin);
    std::atomic<std::int64_t>& counter = c.every_pair ? model.rhs : model.constraints;
    std::int64_t at_request = -1;
    Progress progress(
        [&](const std::string& phase, long long, long long, const std::string&, bool finished) {
          if (phase != c.phase || finished || at_request >= 0) return false;
          at_request = counter;
          return true;
        });
    EXPECT_THROW(BuildSuccessors(model, g, {}, progress), Cancelled) << c.phase;
    ASSERT_GE(at_request, 0) << c.phase << " lasted less than one report";
    const std::int64_t after = counter - at_request;
    // A pair's adaptive integration takes well under 2000 right-hand sides; a node's
    // stencils one constraint evaluation per action (its successor), twice for margin.
    const std::int64_t bound = c.every_pair ? threads * 2000 : threads * 2 * model.num_actions();
    EXPECT_LE(after, bound) << c.phase << ": " << after << " evaluations after the request";
    std::printf("%s: cancelled with %lld evaluations done, %lld after the request\n", c.phase,
                static_cast<long long>(at_request), static_cast<long long>(after));
  }
}

}  // namespace
}  // namespace frdp
