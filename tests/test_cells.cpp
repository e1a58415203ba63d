// grid/cells.h: the grid's cells split by how many of their corners lie in a node set,
// against a brute-force count that enumerates every cell's 2^n corners by their multi-index,
// on uniform, graded and periodic axes (the volumes sum to the box's); and the side of the
// one cell holding a point (CellSideAt), the split of verify's claims_by_cell.
#include <gtest/gtest.h>

#include <algorithm>
#include <cmath>
#include <random>
#include <vector>

#include "grid/cells.h"

namespace frdp {
namespace {

CellCounts BruteForce(const Grid& g, const std::vector<char>& in) {
  const int n = g.dim();
  std::vector<int> cells(n);
  std::int64_t total = 1;
  for (int d = 0; d < n; ++d) {
    cells[d] = g.axis(d).periodic ? g.axis(d).n : g.axis(d).n - 1;
    total *= cells[d];
  }
  CellCounts c;
  std::vector<int> m(n), corner(n);
  for (std::int64_t k = 0; k < total; ++k) {
    std::int64_t r = k;
    double vol = 1;
    for (int d = n - 1; d >= 0; --d) {
      m[d] = static_cast<int>(r % cells[d]);
      r /= cells[d];
      const Axis& a = g.axis(d);
      vol *= a.uniform() ? a.spacing() : a.nodes[m[d] + 1] - a.nodes[m[d]];
    }
    int inside = 0;
    for (int b = 0; b < (1 << n); ++b) {
      for (int d = 0; d < n; ++d) corner[d] = (m[d] + ((b >> d) & 1)) % g.axis(d).n;
      inside += in[g.Index(corner.data())];
    }
    CellCount& e = inside == (1 << n) ? c.all : inside > 0 ? c.some : c.none;
    ++e.count;
    e.volume += vol;
  }
  return c;
}

void ExpectSame(const CellCounts& a, const CellCounts& b, double box) {
  EXPECT_EQ(a.all.count, b.all.count);
  EXPECT_EQ(a.some.count, b.some.count);
  EXPECT_EQ(a.none.count, b.none.count);
  EXPECT_NEAR(a.all.volume, b.all.volume, 1e-12 * box);
  EXPECT_NEAR(a.some.volume, b.some.volume, 1e-12 * box);
  EXPECT_NEAR(a.none.volume, b.none.volume, 1e-12 * box);
  EXPECT_NEAR(a.all.volume + a.some.volume + a.none.volume, box, 1e-12 * box);
}

TEST(CountCellsByCorners, SplitsAHalfPlaneByHand) {
  // x nodes 0..4, the set x <= 2: along x, cells 0 and 1 are wholly in, cell 2 straddles,
  // cell 3 is out; 3 cells along y each.
  const Grid g({{"x", "", 0, 4, 5}, {"y", "", 0, 1.5, 4}});
  const CellCounts c = CountCellsByCorners(g, [&](std::int64_t i) { return i / 4 <= 2; });
  EXPECT_EQ(c.all.count, 6);
  EXPECT_EQ(c.some.count, 3);
  EXPECT_EQ(c.none.count, 3);
  EXPECT_DOUBLE_EQ(c.all.volume, 6 * 0.5);
  EXPECT_DOUBLE_EQ(c.some.volume + c.none.volume, 6 * 0.5);
}

TEST(CountCellsByCorners, AgreesWithEveryCellsCornersOnRandomSets) {
  Axis graded{"g", "", -1, 2, 5};
  graded.nodes = {-1, -0.7, 0, 0.9, 2};
  Axis phase{"p", "", 0, 3, 6};
  phase.periodic = true;
  const std::vector<Grid> grids = {
      Grid({{"x", "", 0, 1, 7}}),                                           // 1-D
      Grid({{"x", "", 0, 2, 4}, {"y", "", -1, 1, 5}, {"z", "", 0, 3, 3}}),  // uniform 3-D
      Grid({graded, {"y", "", 0, 1, 3}, phase}),                            // graded, periodic
      Grid({phase, graded}),                                                // periodic first
      Grid({{"a", "", 0, 1, 3}, {"b", "", 0, 1, 2}, phase, {"c", "", 0, 2, 3}, graded})};
  std::mt19937_64 rng(11);
  for (const Grid& g : grids) {
    double box = 1;
    for (int d = 0; d < g.dim(); ++d) box *= g.axis(d).hi - g.axis(d).lo;
    for (double p : {0.0, 0.3, 0.8, 1.0}) {
      std::bernoulli_distribution bit(p);
      std::vector<char> in(g.size());
      for (char& b : in) b = bit(rng);
      const CellCounts c = CountCellsByCorners(g, [&](std::int64_t i) { return in[i] != 0; });
      ExpectSame(c, BruteForce(g, in), box);
    }
  }
}

// CellSideAt with the FR nodes of F (F > zero_tol) as the set, as verify's claims_by_cell
// calls it. Planted F with a known boundary, against the cell computed by hand (floor of the
// coordinate over the spacing), on uniform, graded and periodic axes.
int Side(const Grid& g, const std::vector<double>& F, const double* x, double zero_tol) {
  return CellSideAt(g, x, [&](std::int64_t i) { return F[i] > zero_tol; });
}

// FR (F = 0.5) at nodes with x index <= 2, else -0.5; on a second axis FR everywhere. The
// cell [i, i + 1] along x is wholly FR for i <= 1, straddles for i = 2, has no FR corner
// for i = 3: the side follows from the cell's x index alone.
int ExpectedSide(int i) { return i <= 1 ? 1 : i == 2 ? 0 : -1; }

std::vector<double> PlantedF(const Grid& g, double fr, double other) {
  std::vector<double> F(g.size());
  int m[kMaxDim];
  for (std::int64_t k = 0; k < g.size(); ++k) {
    g.Multi(k, m);
    F[k] = m[0] <= 2 ? fr : other;
  }
  return F;
}

TEST(CellSideAt, FollowsTheCellsCornersOnMultilinearAndSimplexGrids) {
  for (Interpolation interp : {Interpolation::kMultilinear, Interpolation::kSimplex}) {
    const Grid g({{"x", "", 0, 4, 5}, {"y", "", -1, 2, 4}, {"z", "", 0, 1, 3}}, interp);
    const std::vector<double> F = PlantedF(g, 0.5, -0.5);
    std::mt19937_64 rng(3);
    std::uniform_real_distribution<double> ux(0, 4), uy(-1, 2), uz(0, 1);
    int seen[3] = {0, 0, 0};
    for (int s = 0; s < 2000; ++s) {
      const double x[3] = {ux(rng), uy(rng), uz(rng)};
      const int i = std::min(3, static_cast<int>(std::floor(x[0])));  // spacing 1 on x
      const int side = Side(g, F, x, 1e-12);
      EXPECT_EQ(side, ExpectedSide(i)) << "x = " << x[0] << ", " << x[1] << ", " << x[2];
      ++seen[side + 1];
    }
    for (int c : seen) EXPECT_GT(c, 0);  // every side drawn
    // On nodes and on the box's upper face: the cell below (the last cell on each axis).
    const double on_node[3] = {2, 0, 0.5}, on_face[3] = {4, 2, 1};
    EXPECT_EQ(Side(g, F, on_node, 1e-12), 0);  // x = 2 lies in the cell [2, 3]
    EXPECT_EQ(Side(g, F, on_face, 1e-12), -1);
  }
}

TEST(CellSideAt, CountsValuesAtOrBelowTheToleranceAsNotFr) {
  const Grid g({{"x", "", 0, 4, 5}, {"y", "", 0, 1, 2}});
  const double x[2] = {0.5, 0.5};  // cell [0, 1]: both corners along x FR at 0.5
  EXPECT_EQ(Side(g, PlantedF(g, 0.5, 0.0), x, 1e-9), 1);
  EXPECT_EQ(Side(g, PlantedF(g, 1e-9, 0.0), x, 1e-9), -1);  // F = tol is not FR
  EXPECT_EQ(Side(g, PlantedF(g, 2e-9, 0.0), x, 1e-9), 1);
  const double far[2] = {3.5, 0.5};  // cell [3, 4]: F = 0 (feasible, not FR) is not FR
  EXPECT_EQ(Side(g, PlantedF(g, 0.5, 0.0), far, 1e-9), -1);
}

TEST(CellSideAt, UsesTheBracketingNodesOfAGradedAxis) {
  // x nodes 0, 0.1, 0.3, 0.7, 1.5 (non-uniform): FR at indices 0..2, the cell [0.3, 0.7]
  // straddles, [0.7, 1.5] has no FR corner.
  Axis x{"x", "", 0, 1.5, 5};
  x.nodes = {0, 0.1, 0.3, 0.7, 1.5};
  const Grid g({x, {"y", "", 0, 1, 2}});
  const std::vector<double> F = PlantedF(g, 1, -1);
  const double xs[4] = {0.05, 0.2, 0.5, 1.0};
  for (int i = 0; i < 4; ++i) {
    const double p[2] = {xs[i], 0.3};
    EXPECT_EQ(Side(g, F, p, 1e-12), ExpectedSide(i)) << xs[i];
  }
}

TEST(CellSideAt, WrapsThePeriodicAxisCellThroughItsEnd) {
  // Periodic phase with 4 nodes on [0, 4) (spacing 1): FR except at node 3, so the cells
  // [2, 3] and [3, 4 = 0] straddle, [0, 1] and [1, 2] are wholly FR.
  Axis ph{"phase", "", 0, 4, 4};
  ph.periodic = true;
  const Grid g({{"x", "", 0, 1, 2}, ph});
  std::vector<double> F(g.size());
  int m[2];
  for (std::int64_t k = 0; k < g.size(); ++k) {
    g.Multi(k, m);
    F[k] = m[1] == 3 ? -1 : 1;
  }
  const double expect[4] = {1, 1, 0, 0};
  for (int c = 0; c < 4; ++c) {
    const double p[2] = {0.5, c + 0.5};
    EXPECT_EQ(Side(g, F, p, 1e-12), expect[c]) << c;
  }
}

}  // namespace
}  // namespace frdp
