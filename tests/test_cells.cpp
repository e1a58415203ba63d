// grid/cells.h: the grid's cells split by how many of their corners lie in a node set,
// against a brute-force count that enumerates every cell's 2^n corners by their multi-index,
// on uniform, graded and periodic axes; the volumes sum to the box's.
#include <gtest/gtest.h>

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

}  // namespace
}  // namespace frdp
