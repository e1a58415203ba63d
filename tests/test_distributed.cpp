// The distributed solve (src/distributed/): the slab plan tiles the grid, the halo covers
// every stencil of a rank's columns, a slab table holds exactly the whole table's
// successors of its owned nodes, and `mpirun -np N frdp-mpi solve` gives F, policy, region
// labels and sets bitwise equal to `frdp solve --blocks B` on one process (the same block
// order: Gauss–Seidel within a block, the previous sweep between blocks; SPEC §1's operator
// and certificate). The mpirun tests skip, saying so, where mpirun is not installed. As
// root, mpirun needs OMPI_ALLOW_RUN_AS_ROOT(_CONFIRM), set below, and --oversubscribe runs
// more ranks than cores.
#include <gtest/gtest.h>

#include <algorithm>
#include <cstdlib>
#include <fstream>
#include <iomanip>
#include <iterator>
#include <nlohmann/json.hpp>
#include <sstream>

#include "cli_util.h"
#include "common/error.h"
#include "distributed/slab.h"
#include "dynamics/successors.h"
#include "solve/column_sweep.h"
#include "solver_cases.h"

namespace frdp {
namespace {

using namespace solver_cases;
using test_util::CliResult;

struct Case {
  std::unique_ptr<Model> model;
  Grid grid;
  const ContinuousModel& continuous() const {
    return *static_cast<const ContinuousModel*>(model.get());
  }
};

Case Acc() {
  auto m = Make("acc");
  Grid g = LoadGrid("acc-coarse", *m);
  return {std::move(m), std::move(g)};
}

Case Hover() {
  auto m = Make("quad-hover");
  Grid g = UniformGrid(*m, {6, 6, 7, 6, 5, 6}, Interpolation::kSimplex);
  return {std::move(m), std::move(g)};
}

SuccessorOptions NoRewards() {
  SuccessorOptions o;
  o.rewards = false;
  return o;
}

SuccessorTable Table(const Case& c, const SuccessorOptions& o = NoRewards()) {
  Progress quiet(false);
  return BuildSuccessors(c.continuous(), c.grid, o, quiet);
}

// The ranks' owned columns are the blocks' union, disjoint and in order; the held range is
// whole hyperplanes of the slab axis containing the owned columns and the halo.
TEST(Slabs, OwnedColumnsTileTheGridInBlockOrder) {
  for (auto make : {Acc, Hover}) {
    const Case c = make();
    const TableLayout whole = PlanTableLayout(c.continuous(), c.grid, NoRewards());
    ASSERT_TRUE(SlabsApply(whole));
    for (int ranks : {1, 2, 3, 5}) {
      std::int64_t next = 0;
      for (int r = 0; r < ranks; ++r) {
        const SlabPlan p = PlanSlabs(whole, c.grid, ranks, r, 16, 1);
        EXPECT_EQ(p.range.own_lo, next);
        EXPECT_EQ(p.range.own_lo, p.columns * p.block_lo / 16);
        EXPECT_EQ(p.range.own_hi, p.columns * p.block_hi / 16);
        EXPECT_GE(p.block_hi - p.block_lo, 16 / ranks);
        EXPECT_EQ(p.range.lo % p.plane, 0);
        EXPECT_EQ(p.range.hi % p.plane, 0);
        EXPECT_LE(p.range.lo, std::max<std::int64_t>(0, p.range.own_lo - p.plane));
        EXPECT_GE(p.range.hi, std::min(p.columns, p.range.own_hi + p.plane));
        next = p.range.own_hi;
      }
      EXPECT_EQ(next, whole.sub_size);
    }
    EXPECT_THROW(PlanSlabs(whole, c.grid, 4, 0, 3, 1), UserError);  // fewer blocks than ranks
  }
}

// StencilReach bounds what the stencils read: on the whole table's column sweep, every
// column a rank's owned columns read lies in its held range.
TEST(Slabs, TheHaloCoversEveryStencilOfTheOwnedColumns) {
  for (auto make : {Acc, Hover}) {
    const Case c = make();
    const SuccessorTable t = Table(c);
    const ColumnSweep cs(t, Semantics::kExpected);
    const std::vector<int> reach =
        StencilReach(c.continuous(), c.grid, t.layout(), {}, 0, t.layout().sub_size);
    const int axis = t.layout().sub_node_axes.front();
    EXPECT_GE(reach[axis], 1);
    for (int ranks : {2, 3}) {
      for (int r = 0; r < ranks; ++r) {
        const SlabPlan p = PlanSlabs(t.layout(), c.grid, ranks, r, 16, reach[axis]);
        const auto [first, last] = cs.ReadColumns(p.range.own_lo, p.range.own_hi);
        EXPECT_GE(first, p.range.lo) << "rank " << r << " of " << ranks;
        EXPECT_LE(last, p.range.hi) << "rank " << r << " of " << ranks;
      }
    }
  }
}

// StencilReach bounds every stencil along every sub-node axis (not only the slab axis), and
// HaloByAxis's halo for the slab axis is what PlanSlabs gives an inner rank whose blocks
// end on hyperplanes: reach planes of plane columns on either side.
TEST(Slabs, TheReachBoundsEveryStencilAlongEveryAxisAndGivesTheHaloPerAxis) {
  auto m = Make("quad-hover");  // 13 planes of xdot: the middle third is an inner slab
  Grid g = UniformGrid(*m, {6, 6, 13, 6, 5, 6}, Interpolation::kSimplex);
  const Case c{std::move(m), std::move(g)};
  const SuccessorTable t = Table(c);
  const TableLayout& l = t.layout();
  const std::vector<int> reach = StencilReach(c.continuous(), c.grid, l, {}, 0, l.sub_size);
  const int n = c.grid.dim(), K = t.stencil_size();
  std::vector<int> most(n, 0), from(n), to(n);
  std::vector<std::int32_t> idx(K);
  std::vector<double> w(K);
  for (std::int64_t i : t.free_nodes()) {
    c.grid.Multi(i, from.data());
    for (int a = 0; a < t.num_actions(); ++a) {
      t.PairStencil(i, a, idx.data(), w.data());
      for (int k = 0; k < K; ++k) {
        if (idx[k] >= t.num_nodes() || w[k] == 0) continue;
        c.grid.Multi(idx[k], to.data());
        for (int d = 0; d < n; ++d) most[d] = std::max(most[d], std::abs(to[d] - from[d]));
      }
    }
  }
  const std::vector<HaloCandidate> halo = HaloByAxis(l, c.grid, reach);
  ASSERT_EQ(halo.size(), l.sub_node_axes.size());
  const std::int64_t rows = l.num_nodes / l.sub_size;
  for (const HaloCandidate& h : halo) {
    EXPECT_GE(h.reach, 1);
    EXPECT_LE(most[h.axis], h.reach) << c.grid.axis(h.axis).name;
    EXPECT_EQ(h.plane * c.grid.axis(h.axis).n, l.sub_size);
    EXPECT_EQ(h.inner_bytes, 16 * h.reach * h.plane * rows);
  }
  const int front = l.sub_node_axes.front(), planes = c.grid.axis(front).n;
  ASSERT_EQ(halo.front().axis, front);
  const SlabPlan inner = PlanSlabs(l, c.grid, 3, 1, planes, reach[front]);  // a block a plane
  ASSERT_GT(inner.range.lo, 0) << "reach " << reach[front];
  ASSERT_LT(inner.range.hi, inner.columns) << "reach " << reach[front];
  EXPECT_EQ(inner.HaloValues() * 8, halo.front().inner_bytes);
}

// A slab table: node kinds on all its nodes, and on its owned free nodes the very
// stencils (as grid nodes) and classes of the whole table; free_nodes lists the owned
// free nodes only, and only the owned columns were integrated.
TEST(Slabs, ASlabTableHoldsTheWholeTablesSuccessorsOfItsOwnedNodes) {
  for (auto make : {Acc, Hover}) {
    const Case c = make();
    const SuccessorTable whole = Table(c);
    const SlabPlan p = PlanSlabs(whole.layout(), c.grid, 3, 1, 16, 2);
    SuccessorOptions o = NoRewards();
    o.columns = p.range;
    const SuccessorTable slab = Table(c, o);
    const TableLayout& l = slab.layout();
    EXPECT_EQ(slab.num_nodes(), p.rows * (p.range.hi - p.range.lo));
    EXPECT_EQ(slab.stats().integrations,
              (p.range.own_hi - p.range.own_lo) * c.model->num_actions());
    const int K = whole.stencil_size();
    std::vector<std::int32_t> wi(K), si(K);
    std::vector<double> ww(K), sw(K);
    std::int64_t owned_free = 0;
    for (std::int64_t i = 0; i < slab.num_nodes(); ++i) {
      const std::int64_t g = l.GridNode(i);
      ASSERT_EQ(slab.kind(i), whole.kind(g));
      if (!l.Owned(i) || slab.kind(i) != NodeKind::kFree) continue;
      ++owned_free;
      for (int a = 0; a < whole.num_actions(); ++a) {
        ASSERT_EQ(slab.pair_class(i, a), whole.pair_class(g, a));
        whole.PairStencil(g, a, wi.data(), ww.data());
        slab.PairStencil(i, a, si.data(), sw.data());
        for (int k = 0; k < K; ++k) {
          ASSERT_EQ(sw[k], ww[k]);
          const bool sink = si[k] >= slab.num_nodes();
          ASSERT_EQ(sink ? si[k] - slab.num_nodes() + whole.num_nodes() : l.GridNode(si[k]), wi[k]);
        }
      }
    }
    EXPECT_EQ(static_cast<std::int64_t>(slab.free_nodes().size()), owned_free);
  }
}

// What a slab cannot hold is refused when its layout is planned, before anything is built:
// checks between samples, and a drift-free axis with uneven nodes (integrated at its node 0
// and copied along it across the whole grid).
TEST(Slabs, BetweenSampleChecksAndUnevenDriftFreeAxesAreRefusedAtThePlan) {
  const Case acc = Acc();
  const SlabPlan p =
      PlanSlabs(PlanTableLayout(acc.continuous(), acc.grid, NoRewards()), acc.grid, 2, 0, 16, 2);
  SuccessorOptions o = NoRewards();
  o.columns = p.range;
  EXPECT_NO_THROW(PlanTableLayout(acc.continuous(), acc.grid, o));
  o.integrator.between.on = true;
  try {
    PlanTableLayout(acc.continuous(), acc.grid, o);
    ADD_FAILURE() << "a slab with between-sample checks was planned";
  } catch (const UserError& e) {
    EXPECT_NE(std::string(e.what()).find("between samples"), std::string::npos) << e.what();
  }

  const Case hover = Hover();
  std::vector<Axis> axes = hover.grid.axes();
  axes[1].nodes = GradedNodes(axes[1].lo, axes[1].hi, axes[1].n, 0.0, 2.0);  // z, drift free
  const Grid graded(axes, hover.grid.interpolation(), "graded-z");
  const TableLayout whole = PlanTableLayout(hover.continuous(), graded, NoRewards());
  ASSERT_TRUE(whole.invariant());  // along x
  SuccessorOptions h = NoRewards();
  h.columns = PlanSlabs(whole, graded, 2, 0, 16, 2).range;
  try {
    PlanTableLayout(hover.continuous(), graded, h);
    ADD_FAILURE() << "a slab with an uneven drift-free axis was planned";
  } catch (const UserError& e) {
    EXPECT_NE(std::string(e.what()).find("uniform drift-free axes"), std::string::npos) << e.what();
  }
}

bool HaveMpirun() { return std::system("command -v mpirun >/dev/null 2>&1") == 0; }

class Mpi : public test_util::CliTest {
 protected:
  void SetUp() override {
    if (!HaveMpirun()) GTEST_SKIP() << "mpirun not found (apt-get install openmpi-bin): skipped";
    CliTest::SetUp();
    setenv("OMPI_ALLOW_RUN_AS_ROOT", "1", 1);  // containers run the suite as root
    setenv("OMPI_ALLOW_RUN_AS_ROOT_CONFIRM", "1", 1);
  }
  CliResult Mpirun(int ranks, const std::string& args, const std::string& mpirun_flags = "") {
    return test_util::Shell(Str("timeout 300 mpirun -np ", ranks, " --oversubscribe ", mpirun_flags,
                                " ", FRDP_MPI_BINARY, " solve ", args, " --threads 1 -q"));
  }
  static std::string Bytes(const std::string& path) {
    std::ifstream in(path, std::ios::binary);
    return {std::istreambuf_iterator<char>(in), std::istreambuf_iterator<char>()};
  }
  static nlohmann::json Json(const std::string& path) {
    std::ifstream in(path);
    return nlohmann::json::parse(in);
  }
  // The memory estimate per rank (the refusal's) bounds what the rank adds to its resident
  // size from before its table build to the end of its work (result.json: VmHWM then, less
  // VmRSS before), as tests/test_memory.cpp checks for one process. glibc's mmap threshold is
  // fixed at 1 MB, as there, so that freed arrays of these grids leave the heap as those of
  // large grids do. Returns the run's `distributed` record.
  nlohmann::json ExpectEveryRankWithinItsEstimate(const std::string& grid_toml, double at_least) {
    std::ofstream(Out("grid.toml")) << grid_toml;
    const CliResult r =
        Mpirun(2, "quad-hover --grid " + Out("grid.toml") + " --no-figures --out " + Out("run"),
               "-x MALLOC_MMAP_THRESHOLD_=1048576");
    EXPECT_EQ(r.code, 0) << r.output;
    const nlohmann::json d = Json(Out("run/result.json"))["distributed"];
    const auto estimate = d["memory_estimate_bytes_per_rank"].get<std::vector<double>>();
    const auto before = d["rss_before_table_bytes_per_rank"].get<std::vector<double>>();
    const auto peak = d["peak_rss_bytes_per_rank"].get<std::vector<double>>();
    EXPECT_EQ(estimate.size(), 2u);
    EXPECT_EQ(before.size(), 2u);
    EXPECT_EQ(peak.size(), 2u);
    for (std::size_t q = 0; q < std::min({estimate.size(), before.size(), peak.size()}); ++q) {
      EXPECT_GT(before[q], 0) << "rank " << q;
      const double used = peak[q] - before[q];
      EXPECT_LE(used, estimate[q]) << "rank " << q;
      EXPECT_GT(used, at_least * estimate[q]) << "rank " << q;
    }
    return d;
  }
  // `frdp solve ARGS` into one/ and two ranks of it into mpi/ give the same run.
  void ExpectTwoRanksGiveTheOneProcessRun(const std::string& args) {
    const std::string flags = " --no-figures --out ";
    const CliResult one = test_util::Frdp("solve " + args + flags + Out("one") + " -q");
    ASSERT_EQ(one.code, 0) << one.output;
    const CliResult r = Mpirun(2, args + flags + Out("mpi"));
    ASSERT_EQ(r.code, 0) << r.output;
    ExpectSameRun("one", "mpi");
  }
  // F, policy and region labels byte for byte, the sets and the solve's record alike.
  void ExpectSameRun(const std::string& one, const std::string& many) {
    for (const char* f : {"F.npy", "policy.npy", "region.npy", "convergence.csv"})
      EXPECT_EQ(Bytes(Out(one + "/" + f)), Bytes(Out(many + "/" + f))) << f;
    const nlohmann::json a = Json(Out(one + "/result.json")), b = Json(Out(many + "/result.json"));
    EXPECT_EQ(a["sets"], b["sets"]);
    EXPECT_EQ(a["nodes"], b["nodes"]);
    nlohmann::json sa = a["successors"], sb = b["successors"];
    sa.erase("seconds");
    sb.erase("seconds");
    EXPECT_EQ(sa, sb);
    EXPECT_EQ(a["out_of_box"], b["out_of_box"]);
    for (const char* k : {"sweeps", "residual", "bound", "termination", "kernel", "blocks"})
      EXPECT_EQ(a["solver"][k], b["solver"][k]) << k;
    EXPECT_EQ(a["integrator"]["integrations"], b["integrator"]["integrations"]);
    EXPECT_GT(b["distributed"]["halo_bytes_per_exchange"].get<std::int64_t>(), 0);
  }
};

TEST_F(Mpi, TwoAndThreeRanksOnAccGiveTheOneProcessRunWithTheSameBlocks) {
  const CliResult one = test_util::Frdp(
      "solve acc --grid acc-coarse --blocks 16 -q --no-figures "
      "--out " +
      Out("one"));
  ASSERT_EQ(one.code, 0) << one.output;
  for (int ranks : {2, 3}) {
    const std::string out = Str("mpi", ranks);
    const CliResult r = Mpirun(ranks, "acc --grid acc-coarse --no-figures --out " + Out(out));
    ASSERT_EQ(r.code, 0) << r.output;
    ExpectSameRun("one", out);
    EXPECT_EQ(Json(Out(out + "/result.json"))["distributed"]["ranks"], ranks);
  }
  // verify reads a distributed run like any other.
  const CliResult v = test_util::Frdp("verify " + Out("mpi2") + " --no-simulate");
  EXPECT_EQ(v.code, 0) << v.output;
}

// Held actions (--hold): the slabs' tables check every sample as the whole table does.
TEST_F(Mpi, TwoRanksOfAHeldQuadHoverSolveGiveTheOneProcessRun) {
  ExpectTwoRanksGiveTheOneProcessRun("quad-hover --grid quad-hover-coarse --hold 4 --blocks 8");
  EXPECT_EQ(Json(Out("mpi/result.json"))["integrator"]["hold"]["steps"], 4);
}

TEST_F(Mpi, TwoRanksOnQuadHoverGiveTheOneProcessRunWithTheSameBlocks) {
  ExpectTwoRanksGiveTheOneProcessRun("quad-hover --grid quad-hover-coarse --blocks 8");
  // The halo per axis: the least one named is the least, and the slab axis's is what the
  // two ranks received, each (H + f) planes on its one inner side, f in [0, 1) the part
  // plane the block bounds leave.
  const nlohmann::json d = Json(Out("mpi/result.json"))["distributed"];
  ASSERT_EQ(d["halo_by_axis"].size(), 4u);  // xdot, zdot, theta, thetadot
  const auto bytes = [&](const std::string& axis) {
    return d["halo_by_axis"][axis]["inner_slab_halo_bytes"].get<std::int64_t>();
  };
  const std::string least = d["least_halo_axis"];
  for (const auto& [axis, h] : d["halo_by_axis"].items()) EXPECT_LE(bytes(least), bytes(axis));
  const nlohmann::json& slab = d["halo_by_axis"][d["slab_axis"].get<std::string>()];
  const std::int64_t plane_bytes =
      slab["plane_columns"].get<std::int64_t>() * 81 * 8;  // 9 x 9 rows
  const std::int64_t got = d["halo_bytes_per_exchange"];
  EXPECT_GE(got, bytes(d["slab_axis"]));
  EXPECT_LT(got, bytes(d["slab_axis"]) + 2 * plane_bytes);
}

// On quad-hover's default box; the grid is large enough that the arrays dominate, so the
// bound is not vacuous.
TEST_F(Mpi, EveryRanksMemoryEstimateBoundsItsPeak) {
  ExpectEveryRankWithinItsEstimate(
      "model = \"quad-hover\"\ninterpolation = \"simplex\"\n"
      "[[axis]]\nname = \"x\"\nlo = -0.8\nhi = 0.8\nn = 15\n"
      "[[axis]]\nname = \"z\"\nlo = -0.5\nhi = 0.5\nn = 15\n"
      "[[axis]]\nname = \"xdot\"\nlo = -1\nhi = 1\nn = 7\n"
      "[[axis]]\nname = \"zdot\"\nlo = -1\nhi = 1\nn = 7\n"
      "[[axis]]\nname = \"theta\"\nlo = -0.25\nhi = 0.25\nn = 7\n"
      "[[axis]]\nname = \"thetadot\"\nlo = -1.5\nhi = 1.5\nn = 7\n",
      0.5);
}

// On a box just containing the hover's safe set nearly every x line crosses the disc
// ‖p‖ = 0.3, so the row runs exceed the estimate's budget (tests/test_memory.cpp's
// TheRevisedEstimateBoundsThePeakWhereRowRunsExceedTheirBudget, on one process). With 23
// ẋ nodes each rank's slab exceeds its own budget too (its halo columns, which hold no pair
// runs, do not make up for it): each rank revises its estimate by that excess and still
// bounds its peak (before the halo's MPI buffers were counted, rank 1 peaked 3 % above it).
TEST_F(Mpi, EveryRanksEstimateIsRevisedByItsRowRunsBeyondTheBudget) {
  const double hp = 0.6 / 9, ht = 0.4 / 5;  // x, z: ±(0.3 + h/2) on 11 nodes; θ on 7
  std::ostringstream g;
  g << std::setprecision(17) << "model = \"quad-hover\"\ninterpolation = \"simplex\"\n"
    << "[[axis]]\nname = \"x\"\nlo = " << -(0.3 + hp / 2) << "\nhi = " << 0.3 + hp / 2
    << "\nn = 11\n[[axis]]\nname = \"z\"\nlo = " << -(0.3 + hp / 2) << "\nhi = " << 0.3 + hp / 2
    << "\nn = 11\n[[axis]]\nname = \"xdot\"\nlo = -3\nhi = 3\nn = 23\n"
    << "[[axis]]\nname = \"zdot\"\nlo = -2\nhi = 2\nn = 7\n"
    << "[[axis]]\nname = \"theta\"\nlo = " << -(0.2 + ht / 2) << "\nhi = " << 0.2 + ht / 2
    << "\nn = 7\n[[axis]]\nname = \"thetadot\"\nlo = -1.5\nhi = 1.5\nn = 7\n";
  const nlohmann::json d = ExpectEveryRankWithinItsEstimate(g.str(), 0.5);
  const auto beyond =
      d["memory_estimate_runs_beyond_budget_bytes_per_rank"].get<std::vector<double>>();
  ASSERT_EQ(beyond.size(), 2u);
  for (int q = 0; q < 2; ++q) EXPECT_GT(beyond[q], 0) << "rank " << q;
}

// Refusals reach every rank: exit 2 from all of them (no hang), one message, nothing
// written.
TEST_F(Mpi, EveryRankRefusesWhatOneRankCannotDo) {
  const std::string tail = " --out " + Out("run");
  for (const auto& [args, needle] : std::vector<std::pair<std::string, std::string>>{
           {"acc --grid acc-coarse --max-memory 200k", "rank 0: a slab of grid 'acc-coarse'"},
           {"acc --grid acc-coarse --blocks 1", "2 ranks need between 2 and"},
           {"frozen-lake", "runs on one process"},
           {"quad-track --grid quad-track-coarse", "drift-free axes leading"}}) {
    const CliResult r = Mpirun(2, args + tail);
    EXPECT_EQ(r.code, 2) << args << "\n" << r.output;
    EXPECT_NE(r.output.find(needle), std::string::npos) << r.output;
    EXPECT_TRUE(std::filesystem::is_empty(dir_)) << args;
  }
}

}  // namespace
}  // namespace frdp
