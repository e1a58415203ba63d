// Safety between samples (dynamics/integrator.h) and obstacles inflated by the cell
// (inflate = "cell"), against geometry computed by hand: tests/data/thin_wall.toml is a
// point moving one lattice step (0.5 m) per sample past a 0.2 m wall. The reference solver
// below knows nothing of SUNDIALS: a move is the straight segment p -> p + dt u, and it
// meets the open wall iff the segment's parameter intervals inside the open slabs of both
// axes overlap (exact for a segment and a box).
#include <gtest/gtest.h>

#include <algorithm>
#include <array>
#include <cmath>
#include <cstring>
#include <fstream>
#include <random>
#include <nlohmann/json.hpp>
#include <string>
#include <vector>

#include "cli_util.h"
#include "common/error.h"
#include "dynamics/integrator.h"
#include "dynamics/shifted_paths.h"
#include "dynamics/successors.h"
#include "io/npy.h"
#include "model/grid_spec.h"
#include "models/file_model.h"
#include "solve/solver.h"

namespace frdp {
namespace {

const std::string kThinWall = std::string(FRDP_TEST_DATA_DIR) + "/thin_wall.toml";
constexpr double kGamma = 0.9, kDt = 0.5;
constexpr double kWallLo[2] = {1.0, -1.0}, kWallHi[2] = {1.2, 1.7};

struct Problem {
  std::shared_ptr<const models::ModelFile> file;
  std::unique_ptr<Model> model;
  Grid grid;
  const ContinuousModel& cm() const { return dynamic_cast<const ContinuousModel&>(*model); }
};

Problem Load(const std::string& text, std::vector<std::string> sets = {}) {
  Problem p;
  p.file = models::ParseModelFile(text, "thin_wall.toml");
  ParamSet params = p.file->entry().defaults();
  for (const auto& s : sets) params.SetAssignment(s);
  p.model = p.file->entry().make(params);
  p.grid = GridFromToml(*p.file->grid(), *p.model, "thin-wall-7", "thin_wall.toml [grid]");
  return p;
}

std::string ThinWallText() {
  std::ifstream in(kThinWall);
  return std::string(std::istreambuf_iterator<char>(in), {});
}

// Whether the segment a -> b meets the open box (lo, hi): the parameters s in [0, 1] with
// lo_k < a_k + s (b_k - a_k) < hi_k form an open interval per axis; they must overlap.
bool SegmentMeetsOpenBox(const double* a, const double* b, const double* lo, const double* hi) {
  double s0 = 0, s1 = 1;
  for (int k = 0; k < 2; ++k) {
    const double d = b[k] - a[k];
    if (d == 0) {
      if (!(a[k] > lo[k] && a[k] < hi[k])) return false;
      continue;
    }
    double t0 = (lo[k] - a[k]) / d, t1 = (hi[k] - a[k]) / d;
    if (t0 > t1) std::swap(t0, t1);
    s0 = std::max(s0, t0);
    s1 = std::min(s1, t1);
  }
  return s0 < s1;
}

// F* of the lattice problem by value iteration on exact geometry: successor in the goal +1,
// out of the box or (between samples: along the segment; else at the end) in the wall -1.
std::vector<double> ReferenceF(const Problem& p, bool between) {
  const Grid& g = p.grid;
  const auto& actions = p.model->actions();
  std::vector<double> F(g.size(), 0.0);
  auto in_goal = [](const double* x) {
    return x[0] >= 2.5 && x[0] <= 3.0 && x[1] >= 0.0 && x[1] <= 0.5;
  };
  for (int sweep = 0; sweep < 200; ++sweep) {
    std::vector<double> next(F);
    for (std::int64_t i = 0; i < g.size(); ++i) {
      std::array<double, 2> x;
      g.Point(i, x.data());
      if (in_goal(x.data())) {
        next[i] = 1;
        continue;
      }
      double best = -2;
      for (const auto& u : actions) {
        const std::array<double, 2> y = {x[0] + kDt * u[0], x[1] + kDt * u[1]};
        double v;
        const bool out = y[0] < 0 || y[0] > 3 || y[1] < 0 || y[1] > 3;
        const bool hits = between ? SegmentMeetsOpenBox(x.data(), y.data(), kWallLo, kWallHi)
                                  : SegmentMeetsOpenBox(y.data(), y.data(), kWallLo, kWallHi);
        if (out || hits) {
          v = -1;
        } else if (in_goal(y.data())) {
          v = 1;
        } else {
          std::array<int, 2> m = {static_cast<int>(std::lround(y[0] / 0.5)),
                                  static_cast<int>(std::lround(y[1] / 0.5))};
          v = F[g.Index(m.data())];
        }
        best = std::max(best, kGamma * v);
      }
      next[i] = best;
    }
    F.swap(next);
  }
  return F;
}

std::vector<double> SolvedF(const Problem& p, bool between, TableStorage storage) {
  SuccessorOptions o;
  o.integrator.between.on = between;
  o.storage = storage;
  Progress quiet(false);
  const SuccessorTable t = BuildSuccessors(p.cm(), p.grid, o, quiet);
  EXPECT_EQ(t.invariant(), storage != TableStorage::kExplicit);
  return SolveRiskyBellman(t, kGamma, {}, quiet).F;
}

std::int64_t Node(const Grid& g, int i, int j) {
  const std::array<int, 2> m = {i, j};
  return g.Index(m.data());
}

TEST(BetweenSamples, ThinWallIsSteppedOverAtTheInstantsAndWalkedAroundWithTheCheck) {
  const Problem p = Load(ThinWallText());
  const std::int64_t start = Node(p.grid, 1, 1);  // (0.5, 0.5)
  for (bool between : {false, true}) {
    const std::vector<double> ref = ReferenceF(p, between);
    for (TableStorage s : {TableStorage::kInvariant, TableStorage::kExplicit}) {
      const std::vector<double> F = SolvedF(p, between, s);
      for (std::int64_t i = 0; i < p.grid.size(); ++i)
        EXPECT_NEAR(F[i], ref[i], 1e-9) << "node " << i << " between " << between;
      // By hand (tests/data/thin_wall.toml): 4 moves right over the wall, or 6 around it.
      EXPECT_NEAR(F[start], std::pow(kGamma, between ? 6 : 4), 1e-9);
    }
  }
}

TEST(BetweenSamples, StraightPathThroughTheWallIsInfeasible) {
  const Problem p = Load(ThinWallText(), {"ux_min=1", "uy_max=0"});  // east only
  const std::int64_t start = Node(p.grid, 1, 1);
  for (TableStorage s : {TableStorage::kInvariant, TableStorage::kExplicit}) {
    // Instants only: 4 moves east over the wall to x = 2.5.
    EXPECT_NEAR(SolvedF(p, false, s)[start], std::pow(kGamma, 4), 1e-9);
    const std::vector<double> F = SolvedF(p, true, s);
    const std::vector<double> ref = ReferenceF(p, true);
    // The second move, (1.0, 0.5) -> (1.5, 0.5), crosses the wall: F = -gamma^2.
    EXPECT_NEAR(F[start], -std::pow(kGamma, 2), 1e-9);
    for (std::int64_t i = 0; i < p.grid.size(); ++i) EXPECT_NEAR(F[i], ref[i], 1e-9) << i;
    // Above the wall's top (y = 2) the straight path is clear and never reaches the goal
    // row: from x = 0.5 the sixth move leaves the box (x = 3.5).
    EXPECT_NEAR(F[Node(p.grid, 1, 4)], -std::pow(kGamma, 6), 1e-9);
  }
}

TEST(BetweenSamples, InvariantShiftedPathsClassifyEveryPairAsRootFindingDoes) {
  const Problem p = Load(ThinWallText());
  SuccessorOptions o;
  o.integrator.between.on = true;
  Progress quiet(false);
  o.storage = TableStorage::kInvariant;
  const SuccessorTable inv = BuildSuccessors(p.cm(), p.grid, o, quiet);
  o.storage = TableStorage::kExplicit;
  const SuccessorTable exp = BuildSuccessors(p.cm(), p.grid, o, quiet);
  const int K = inv.stencil_size();
  std::vector<std::int32_t> i1(K), i2(K);
  std::vector<double> w1(K), w2(K);
  std::int64_t met = 0;
  for (std::int64_t i : inv.free_nodes()) {
    std::array<double, 2> x;
    p.grid.Point(i, x.data());
    for (int a = 0; a < inv.num_actions(); ++a) {
      inv.PairStencil(i, a, i1.data(), w1.data());
      exp.PairStencil(i, a, i2.data(), w2.data());
      const int h1 = static_cast<int>(std::max_element(w1.begin(), w1.end()) - w1.begin());
      const int h2 = static_cast<int>(std::max_element(w2.begin(), w2.end()) - w2.begin());
      EXPECT_EQ(i1[h1], i2[h2]) << "node (" << x[0] << ", " << x[1] << ") action " << a;
      const auto& u = p.model->actions()[a];
      const std::array<double, 2> y = {x[0] + kDt * u[0], x[1] + kDt * u[1]};
      const bool crosses = SegmentMeetsOpenBox(x.data(), y.data(), kWallLo, kWallHi) &&
                           !SegmentMeetsOpenBox(y.data(), y.data(), kWallLo, kWallHi) &&
                           y[0] >= 0 && y[0] <= 3 && y[1] >= 0 && y[1] <= 3;
      met += crosses;
      if (crosses) {
        EXPECT_EQ(i1[h1], inv.violation_sink()) << x[0] << ", " << x[1] << " a " << a;
      }
    }
  }
  EXPECT_GT(met, 0);
  EXPECT_EQ(inv.stats().pairs_between_samples, met);
  EXPECT_EQ(exp.stats().pairs_between_samples, met);
}

TEST(BetweenSamples, RootFindingLocatesTheEntryAndIgnoresAFace) {
  const Problem p = Load(ThinWallText());
  IntegratorOptions o;
  o.between.on = true;
  FlowIntegrator flow(p.cm(), o);
  double x1[2], t = 0;
  // From (0.9, 1.0) at (1, 0): enters the wall's face x = 1.0 at t = 0.1.
  const double a[2] = {0.9, 1.0}, right[2] = {1, 0}, down[2] = {0, -1};
  EXPECT_TRUE(flow.StepChecked(a, right, kDt, x1, &t));
  EXPECT_NEAR(t, 0.1, 1e-6);
  EXPECT_NEAR(x1[0], 1.0, 1e-6);
  // Starting on the face and entering at once (SUNDIALS ignores a root function that is
  // zero at the start; the internal step ends catch it).
  const double on_face[2] = {1.0, 1.0};
  EXPECT_TRUE(flow.StepChecked(on_face, right, kDt, x1, &t));
  EXPECT_LE(t, kDt / o.between.substeps + 1e-12);
  // Above the wall: no hit, the true successor.
  const double above[2] = {0.9, 2.0};
  EXPECT_FALSE(flow.StepChecked(above, right, kDt, x1, &t));
  EXPECT_NEAR(x1[0], 1.4, 1e-12);
  EXPECT_EQ(t, kDt);
  // Sliding down the face x = 1.0 (h = 0 from y = 1.7 on) is safe: obstacles are open.
  const double slide[2] = {1.0, 2.0};
  EXPECT_FALSE(flow.StepChecked(slide, down, kDt, x1, &t));
  EXPECT_NEAR(x1[1], 1.5, 1e-12);
  // Without the check: the plain step, never a hit.
  FlowIntegrator plain(p.cm(), {});
  EXPECT_FALSE(plain.StepChecked(a, right, kDt, x1, &t));
  EXPECT_NEAR(x1[0], 1.4, 1e-12);
}

TEST(BetweenSamples, MemoryEstimateCountsTheRecordedPaths) {
  const Problem p = Load(ThinWallText());
  SuccessorOptions o;
  const TableLayout off = PlanTableLayout(p.cm(), p.grid, o);
  o.integrator.between.on = true;
  const TableLayout on = PlanTableLayout(p.cm(), p.grid, o);
  // One sub-node (x and y are drift-free) x 9 actions, (8 + 1) points of 2 doubles each,
  // a vector (24 bytes), its source (8) and one 64-bit word of candidate bits for the
  // 7 x 7 shifts.
  EXPECT_EQ(on.between_path_doubles, 18);
  EXPECT_EQ(on.between_shifts, 49);
  EXPECT_DOUBLE_EQ(EstimateTableBytes(on) - EstimateTableBytes(off),
                   9 * (8.0 * 18 + 24 + 8 + 8));
}

// ------------------------------------------------------------ pruning the shifted paths

// The table built with pruned shifts (dynamics/shifted_paths.h) against the one checking
// every shift: the same pair classes and stencils (indices and weights bitwise) and the same
// F bitwise. Returns the pairs that violate only between samples.
std::int64_t ExpectPrunedEqualsUnpruned(const ContinuousModel& m, const Grid& g,
                                        double rtol = 1e-10) {
  SuccessorOptions o;
  o.integrator.rtol = rtol;
  o.integrator.between.on = true;
  o.storage = TableStorage::kInvariant;
  Progress quiet(false);
  const SuccessorTable pruned = BuildSuccessors(m, g, o, quiet);
  o.prune_shifts = false;
  const SuccessorTable all = BuildSuccessors(m, g, o, quiet);
  EXPECT_EQ(pruned.stats().pairs_between_samples, all.stats().pairs_between_samples);
  EXPECT_EQ(pruned.stats().pairs_to_violation, all.stats().pairs_to_violation);
  EXPECT_EQ(pruned.stats().pairs_to_goal, all.stats().pairs_to_goal);
  EXPECT_EQ(pruned.free_nodes(), all.free_nodes());
  const int K = pruned.stencil_size();
  std::vector<std::int32_t> i1(K), i2(K);
  std::vector<double> w1(K), w2(K);
  std::int64_t differ = 0;
  for (std::int64_t i : pruned.free_nodes())
    for (int a = 0; a < pruned.num_actions(); ++a) {
      pruned.PairStencil(i, a, i1.data(), w1.data());
      all.PairStencil(i, a, i2.data(), w2.data());
      differ += i1 != i2 || std::memcmp(w1.data(), w2.data(), K * sizeof(double)) != 0;
    }
  EXPECT_EQ(differ, 0);
  const std::vector<double> F1 = SolveRiskyBellman(pruned, m.gamma(), {}, quiet).F;
  const std::vector<double> F2 = SolveRiskyBellman(all, m.gamma(), {}, quiet).F;
  EXPECT_EQ(F1.size(), F2.size());
  EXPECT_EQ(std::memcmp(F1.data(), F2.data(), F1.size() * sizeof(double)), 0);
  return all.stats().pairs_between_samples;
}

TEST(ShiftedPaths, PrunedTableEqualsTheUnprunedOneOnTheThinWall) {
  for (const std::vector<std::string>& sets :
       {std::vector<std::string>{}, std::vector<std::string>{"ux_min=1", "uy_max=0"}}) {
    const Problem p = Load(ThinWallText(), sets);
    EXPECT_GT(ExpectPrunedEqualsUnpruned(p.cm(), p.grid), 0);
  }
}

// The Safety Gym models (8 hazards as outside_circle constraints) on small grids (the car's
// stiff flows with a looser tolerance, to keep the test short: both tables use it).
TEST(ShiftedPaths, PrunedTableEqualsTheUnprunedOneOnPointAndCarGoal) {
  struct Case {
    std::string file;
    std::vector<int> sizes;
    double rtol;
  };
  for (const auto& [file, sizes, rtol] :
       {Case{"point_goal.toml", {21, 21, 8, 5}, 1e-10}, Case{"car_goal.toml", {21, 21, 4, 3, 3}, 1e-6}}) {
    const auto mf = models::ReadModelFile(std::string(FRDP_SOURCE_DIR) + "/models/safety/" + file);
    const std::unique_ptr<Model> model = mf->entry().make(mf->entry().defaults());
    const auto& cm = dynamic_cast<const ContinuousModel&>(*model);
    std::vector<Axis> axes;
    const std::vector<StateAxis> st = cm.state();
    for (size_t d = 0; d < st.size(); ++d)
      axes.push_back({st[d].name, st[d].unit, st[d].lo, st[d].hi, sizes[d], st[d].periodic, {}});
    const Grid g(axes, Interpolation::kSimplex, "small");
    EXPECT_GT(ExpectPrunedEqualsUnpruned(cm, g, rtol), 0) << file;
  }
}

// A disc hazard of radius 0.5 at (1.5, 1.5), an expression constraint (a wavy ceiling) and a
// small box, on the 7 x 7 lattice of spacing 0.5; drift-free x and y.
constexpr const char* kDisc = R"toml(name = "disc"
dt = 0.5
gamma = 0.9
[[state]]
name = "x"
unit = "m"
lo = 0.0
hi = 3.0
[[state]]
name = "y"
unit = "m"
lo = 0.0
hi = 3.0
[[action]]
name = "ux"
unit = "m/s"
lo = -1.0
hi = 1.0
levels = 3
[dynamics]
x = "ux"
y = "0"
[[constraint]]
outside_circle = { center = { x = 1.5, y = 1.5 }, radius = 0.5 }
[[constraint]]
h = "y - 2.9 + 0.05*sin(3*x)"
[[constraint]]
outside_box = { x = [2.6, 2.7], y = [0.2, 0.4] }
)toml";

struct Disc {
  std::shared_ptr<const models::ModelFile> file = models::ParseModelFile(kDisc, "disc.toml");
  std::unique_ptr<Model> model = file->entry().make(file->entry().defaults());
  Grid grid{{{"x", "m", 0, 3, 7, false, {}}, {"y", "m", 0, 3, 7, false, {}}},
            Interpolation::kMultilinear,
            "disc-7"};
  const ContinuousModel& cm() const { return dynamic_cast<const ContinuousModel&>(*model); }
};

// For one recorded path (all points but the last checked): the pruned check and the
// unpruned one agree at every shift. Returns the shifts pruned.
std::int64_t ExpectPrunedShiftsAgree(const Disc& d, const std::vector<double>& path,
                                     std::vector<bool>* meets = nullptr) {
  ShiftedPaths pruned(d.cm(), d.grid, {0, 1}, 1), all(d.cm(), d.grid, {0, 1}, 1, false);
  EXPECT_TRUE(pruned.pruning());
  EXPECT_FALSE(all.pruning());
  const double x0[2] = {0, 0};
  for (ShiftedPaths* s : {&pruned, &all}) {
    *s->path(0) = path;
    s->Finish(0, 0, x0);
  }
  const auto ws = d.cm().NewWorkspace();
  std::int64_t pruned_shifts = 0;
  for (int i = 0; i < 7; ++i)
    for (int j = 0; j < 7; ++j) {
      const int multi[2] = {i, j};
      const double x[2] = {d.grid.axis(0).node(i), d.grid.axis(1).node(j)};
      // The reference: h at every shifted point but the last, by hand.
      bool ref = false;
      for (size_t k = 0; k + 2 < path.size(); k += 2) {
        const double y[2] = {x[0] + path[k], x[1] + path[k + 1]};
        ref |= d.cm().Violates(y, ws.get());
      }
      EXPECT_EQ(all.Meets(0, x, multi, ws.get()), ref) << i << ", " << j;
      EXPECT_EQ(pruned.Meets(0, x, multi, ws.get()), ref) << i << ", " << j;
      EXPECT_TRUE(!ref || pruned.MayMeet(0, multi)) << i << ", " << j;
      pruned_shifts += !pruned.MayMeet(0, multi);
      if (meets) meets->push_back(ref);
    }
  EXPECT_EQ(pruned.Candidates(0), 49 - pruned_shifts);
  EXPECT_EQ(all.Candidates(0), 49);
  return pruned_shifts;
}

TEST(ShiftedPaths, PruningKeepsAShiftWhosePathGrazesAHazard) {
  const Disc d;
  // From the node (1.0, 1.0) the first point lies 1e-12 inside the disc, the second on its
  // circle (h = 0: safe, obstacles are open) from the node (1.0, 1.5); the last point (far
  // inside) is the successor, not checked here.
  const double a = 0.5 - (0.5 - 1e-12) / std::sqrt(2.0);
  const std::vector<double> path = {a, a, 0.0, 0.0, 0.5, 0.5};
  const auto ws = d.cm().NewWorkspace();
  const double graze[2] = {1.0 + a, 1.0 + a}, face[2] = {1.0, 1.5};
  ASSERT_TRUE(d.cm().Violates(graze, ws.get()));
  ASSERT_FALSE(d.cm().Violates(face, ws.get()));
  std::vector<bool> meets;
  EXPECT_GT(ExpectPrunedShiftsAgree(d, path, &meets), 0);
  EXPECT_TRUE(meets[2 * 7 + 2]);  // (1.0, 1.0): the grazing point
  ShiftedPaths pruned(d.cm(), d.grid, {0, 1}, 1);
  *pruned.path(0) = path;
  const double x0[2] = {0, 0};
  pruned.Finish(0, 0, x0);
  const int far[2] = {0, 0}, graze_at[2] = {2, 2};
  EXPECT_TRUE(pruned.MayMeet(0, graze_at));
  EXPECT_FALSE(pruned.MayMeet(0, far));
  // Only the point on the circle: every shift safe, the touching one still a candidate.
  const std::vector<double> touch = {0.0, 0.0, 0.1, 0.0};
  ShiftedPaths t(d.cm(), d.grid, {0, 1}, 1);
  *t.path(0) = touch;
  t.Finish(0, 0, x0);
  const int on_circle[2] = {2, 3};  // (1.0, 1.5)
  const double at[2] = {1.0, 1.5};
  EXPECT_TRUE(t.MayMeet(0, on_circle));
  EXPECT_FALSE(t.Meets(0, at, on_circle, ws.get()));
  // The agreement at every shift; the shifts that meet a constraint are the nodes that
  // violate themselves (the first point is the node): the disc's centre and the row
  // y = 3 above the ceiling.
  std::vector<bool> self;
  ExpectPrunedShiftsAgree(d, touch, &self);
  EXPECT_EQ(std::count(self.begin(), self.end(), true), 1 + 7);
}

TEST(ShiftedPaths, PrunedShiftsAreSafeOnRandomPaths) {
  const Disc d;
  std::mt19937_64 rng(7);
  std::uniform_real_distribution<double> step(-0.3, 0.3);
  std::int64_t pruned = 0, met = 0;
  for (int trial = 0; trial < 300; ++trial) {
    std::vector<double> path;
    double px = 0, py = 0;
    for (int k = 0; k < 6; ++k) {
      px += step(rng);
      py += step(rng);
      path.insert(path.end(), {px, py});
    }
    std::vector<bool> meets;
    pruned += ExpectPrunedShiftsAgree(d, path, &meets);
    met += std::count(meets.begin(), meets.end(), true);
  }
  // Both outcomes occur often, and most safe shifts are pruned.
  EXPECT_GT(met, 300 * 49 / 10);
  EXPECT_GT(pruned, (300 * 49 - met) / 2);
}

// A drift-free axis that is not uniform on the grid is a sub-node axis whose flows are
// copied from its first node: each copy must check its source's path from its own start.
TEST(ShiftedPaths, FlowsCopiedAlongANonUniformDriftFreeAxisAreChecked) {
  Problem p = Load(ThinWallText());
  std::vector<Axis> axes = {p.grid.axis(0), p.grid.axis(1)};
  axes[0].nodes = {0, 0.5, 1.0, 1.5, 2.0, 2.5, 3.0};  // the same nodes, given as a list
  p.grid = Grid(axes, p.grid.interpolation(), "thin-wall-listed-x");
  const std::vector<double> ref = ReferenceF(p, true);
  const std::vector<double> F = SolvedF(p, true, TableStorage::kInvariant);
  for (std::int64_t i = 0; i < p.grid.size(); ++i) EXPECT_NEAR(F[i], ref[i], 1e-9) << i;
}

TEST(InflateCell, ObstacleGrowsByHalfTheSpacingOnEachSide) {
  std::string text = ThinWallText();
  const std::string wall = "outside_box = { x = [1.0, 1.2], y = [-1.0, 1.7] }";
  text.replace(text.find(wall), wall.size(), wall + "\ninflate = \"cell\"");
  const auto file = models::ParseModelFile(text, "thin_wall.toml");
  EXPECT_TRUE(file->inflates_by_cell());
  for (int n : {7, 13}) {  // spacing 0.5 and 0.25
    const double h = 3.0 / (n - 1);
    const std::unique_ptr<Model> plain = file->entry().make(file->entry().defaults());
    std::vector<Axis> axes = {{"x", "m", 0, 3, n, false}, {"y", "m", 0, 3, n, false}};
    const Grid g(axes, Interpolation::kMultilinear, "g");
    const auto m = file->MakeOnGrid(file->entry().defaults(), g);
    const auto& cm = dynamic_cast<const ContinuousModel&>(*m);
    const auto& cp = dynamic_cast<const ContinuousModel&>(*plain);
    const auto ws = cm.NewWorkspace(), wp = cp.NewWorkspace();
    // The open box (1.0 - h/2, 1.2 + h/2) x (-1 - h/2, 1.7 + h/2), probed just inside and
    // just outside each face.
    const double e = 1e-9;
    const double lo[2] = {1.0 - h / 2, -1.0 - h / 2}, hi[2] = {1.2 + h / 2, 1.7 + h / 2};
    for (int k = 0; k < 2; ++k) {
      double in[2] = {1.1, 0.5}, out[2] = {1.1, 0.5};
      in[k] = lo[k] + e;
      out[k] = lo[k] - e;
      EXPECT_TRUE(cm.Violates(in, ws.get())) << n << " lo " << k;
      EXPECT_FALSE(cm.Violates(out, ws.get())) << n << " lo " << k;
      in[k] = hi[k] - e;
      out[k] = hi[k] + e;
      EXPECT_TRUE(cm.Violates(in, ws.get())) << n << " hi " << k;
      EXPECT_FALSE(cm.Violates(out, ws.get())) << n << " hi " << k;
    }
    // The convention: a node is unsafe iff its open cell (x ± h/2) meets the open wall.
    std::int64_t unsafe = 0, by_cell = 0;
    for (std::int64_t i = 0; i < g.size(); ++i) {
      double x[2];
      g.Point(i, x);
      unsafe += cm.Violates(x, ws.get());
      const double clo[2] = {x[0] - h / 2, x[1] - h / 2}, chi[2] = {x[0] + h / 2, x[1] + h / 2};
      bool meets = true;
      for (int k = 0; k < 2; ++k) meets &= clo[k] < kWallHi[k] && chi[k] > kWallLo[k];
      by_cell += meets;
      EXPECT_EQ(cm.Violates(x, ws.get()), meets) << x[0] << ", " << x[1];
      EXPECT_FALSE(cp.Violates(x, wp.get()));  // no node lies inside the wall as written
    }
    EXPECT_EQ(unsafe, by_cell);
    EXPECT_EQ(unsafe, n == 7 ? 4 : 16);  // by hand: column x = 1.0 (and 1.25), y < 1.7 + h/2
  }
}

TEST(InflateCell, RefusedOnOtherShapesAndValues) {
  const std::string text = ThinWallText();
  const std::string wall = "outside_box = { x = [1.0, 1.2], y = [-1.0, 1.7] }";
  std::string t1 = text, t2 = text;
  t1.replace(t1.find(wall), wall.size(), wall + "\ninflate = \"half\"");
  t2.replace(
      t2.find(wall), wall.size(),
      "outside_circle = { center = { x = 1.0, y = 1.0 }, radius = 0.1 }\ninflate = \"cell\"");
  for (const auto& [t, msg] : {std::pair{t1, "inflate must be \"cell\""},
                               std::pair{t2, "applies to outside_box obstacles only"}}) {
    try {
      models::ParseModelFile(t, "thin_wall.toml");
      ADD_FAILURE() << "accepted: " << msg;
    } catch (const UserError& e) {
      EXPECT_NE(std::string(e.what()).find(msg), std::string::npos) << e.what();
      EXPECT_NE(std::string(e.what()).find("thin_wall.toml:"), std::string::npos) << e.what();
    }
  }
}

using test_util::CliTest;
using test_util::Frdp;
using BetweenSamplesCli = CliTest;

nlohmann::json ReadJson(const std::string& path) {
  std::ifstream in(path);
  return nlohmann::json::parse(in);
}

TEST_F(BetweenSamplesCli, ModelFilesWithObstaclesCheckByDefaultAndSimulateNamesTheViolation) {
  const std::string east = kThinWall + " --set ux_min=1 --set uy_max=0 -q --no-figures";
  ASSERT_EQ(Frdp("solve " + east + " -o " + Out("on")).code, 0);
  ASSERT_EQ(Frdp("solve " + east + " --between-samples false -o " + Out("off")).code, 0);
  const nlohmann::json on = ReadJson(Out("on") + "/result.json");
  ASSERT_TRUE(on["integrator"].contains("between_samples"));
  EXPECT_EQ(on["integrator"]["between_samples"]["substeps"], 8);
  EXPECT_FALSE(ReadJson(Out("off") + "/result.json")["integrator"].contains("between_samples"));
  // F at (0.5, 0.5) = node (1, 1) of the 7 x 7 grid, C order: index 1 * 7 + 1.
  EXPECT_NEAR(ReadNpy(Out("on") + "/F.npy").data[8], -kGamma * kGamma, 1e-9);
  EXPECT_NEAR(ReadNpy(Out("off") + "/F.npy").data[8], std::pow(kGamma, 4), 1e-9);

  // The closed loop from (0.45, 0.5): the second step crosses the wall, found inside it.
  const auto r = Frdp("simulate " + Out("on") + " --from 0.45,0.5 --steps 10 -o " + Out("sim"));
  ASSERT_EQ(r.code, 0) << r.output;
  const nlohmann::json s = ReadJson(Out("sim") + "/simulate.json");
  EXPECT_EQ(s["trajectories"][0]["outcome"], "violation_between_samples");
  EXPECT_EQ(s["trajectories"][0]["steps"], 2);
  const double x_end = s["trajectories"][0]["x_end"][0];
  EXPECT_GT(x_end, kWallLo[0]);
  EXPECT_LT(x_end, kWallHi[0]);
  EXPECT_EQ(s["outcomes"]["violation_between_samples"], 1);
  EXPECT_EQ(ReadNpy(Out("sim") + "/outcome.npy").data[0], 4.0);
  // The instants-only run steps over the wall (0.95 -> 1.45) and reaches x >= 2.5 in 5.
  ASSERT_EQ(Frdp("simulate " + Out("off") + " --from 0.45,0.5 --steps 10 -o " + Out("sim0")).code,
            0);
  const nlohmann::json s0 = ReadJson(Out("sim0") + "/simulate.json");
  EXPECT_EQ(s0["trajectories"][0]["outcome"], "goal");
  EXPECT_EQ(s0["trajectories"][0]["steps"], 5);
  EXPECT_FALSE(s0["outcomes"].contains("violation_between_samples"));
}

TEST_F(BetweenSamplesCli, VerifyCountsViolationsBetweenSamplesOfAnInstantsOnlyRun) {
  const std::string east = kThinWall + " --set ux_min=1 --set uy_max=0 -q --no-figures";
  ASSERT_EQ(Frdp("solve " + east + " --between-samples false -o " + Out("off")).code, 0);
  auto details = [&](const std::string& flags, const std::string& name = "simulation_fr") {
    Frdp("verify " + Out("off") + " --samples 200 -q " + flags);
    const nlohmann::json v = ReadJson(Out("off") + "/verify.json");
    for (const auto& c : v["checks"])
      if (c["name"] == name) return c;
    ADD_FAILURE() << "no " << name << " check";
    return nlohmann::json();
  };
  const nlohmann::json plain = details("");
  EXPECT_FALSE(plain["details"].contains("violated_between_samples"));
  const nlohmann::json checked = details("--between-samples true");
  // Claimed FR: the rows y <= 0.5 that run east into the goal; the starts west of the wall
  // (x < 1.0: a third of them) cross it between samples.
  const std::int64_t between = checked["details"]["violated_between_samples"];
  const std::int64_t samples = checked["details"]["samples"];
  EXPECT_GT(between, samples / 5);
  EXPECT_EQ(checked["status"], "info");  // the policy's rate; witness_fr decides the claim
  // No trajectory from west of the wall reaches the goal without crossing it: the search
  // confirms none of them, and the claim fails.
  const nlohmann::json confirmed = details("--between-samples true", "witness_fr");
  EXPECT_EQ(confirmed["status"], "fail");
  EXPECT_LE(confirmed["details"]["fraction_with_witness"].get<double>(),
            1 - double(between) / double(samples));
  EXPECT_NE(checked["message"].get<std::string>().find("between samples"), std::string::npos);
}

TEST_F(BetweenSamplesCli, BadValuesAreRefusedNamingTheOption) {
  ExpectRefused("solve frozen-lake --between-samples true", "tabular: it has no time between");
  ExpectRefused("solve " + kThinWall + " --between-substeps 0", "--between-substeps");
  std::string text = ThinWallText();
  text.insert(0, "between_substeps = 0\n");
  const std::string file = Out("bad.toml");
  std::ofstream(file) << text;
  const auto r = Frdp("solve " + file + " -q -o " + Out("run"));
  EXPECT_EQ(r.code, 2);
  EXPECT_NE(r.output.find("bad.toml:1: between_substeps must be an integer"), std::string::npos)
      << r.output;
}

}  // namespace
}  // namespace frdp
