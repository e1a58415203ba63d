// verify's claims_by_cell split (verify/simulate.h, CellSide): which side of the FR boundary
// the grid cell holding a point lies on, from its 2^n corner nodes, whatever the grid's
// interpolation. Planted F with a known boundary, against the cell computed by hand (floor
// of the coordinate over the spacing), on uniform, graded and periodic axes.
#include <gtest/gtest.h>

#include <algorithm>
#include <cmath>
#include <random>
#include <vector>

#include "grid/grid.h"
#include "verify/simulate.h"

namespace frdp::verify {
namespace {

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

TEST(CellSide, FollowsTheCellsCornersOnMultilinearAndSimplexGrids) {
  for (Interpolation interp : {Interpolation::kMultilinear, Interpolation::kSimplex}) {
    const Grid g({{"x", "", 0, 4, 5}, {"y", "", -1, 2, 4}, {"z", "", 0, 1, 3}}, interp);
    const std::vector<double> F = PlantedF(g, 0.5, -0.5);
    std::mt19937_64 rng(3);
    std::uniform_real_distribution<double> ux(0, 4), uy(-1, 2), uz(0, 1);
    int seen[3] = {0, 0, 0};
    for (int s = 0; s < 2000; ++s) {
      const double x[3] = {ux(rng), uy(rng), uz(rng)};
      const int i = std::min(3, static_cast<int>(std::floor(x[0])));  // spacing 1 on x
      const int side = CellSide(g, F, x, 1e-12);
      EXPECT_EQ(side, ExpectedSide(i)) << "x = " << x[0] << ", " << x[1] << ", " << x[2];
      ++seen[side + 1];
    }
    for (int c : seen) EXPECT_GT(c, 0);  // every side drawn
    // On nodes and on the box's upper face: the cell below (the last cell on each axis).
    const double on_node[3] = {2, 0, 0.5}, on_face[3] = {4, 2, 1};
    EXPECT_EQ(CellSide(g, F, on_node, 1e-12), 0);  // x = 2 lies in the cell [2, 3]
    EXPECT_EQ(CellSide(g, F, on_face, 1e-12), -1);
  }
}

TEST(CellSide, CountsValuesAtOrBelowTheToleranceAsNotFr) {
  const Grid g({{"x", "", 0, 4, 5}, {"y", "", 0, 1, 2}});
  const double x[2] = {0.5, 0.5};  // cell [0, 1]: both corners along x FR at 0.5
  EXPECT_EQ(CellSide(g, PlantedF(g, 0.5, 0.0), x, 1e-9), 1);
  EXPECT_EQ(CellSide(g, PlantedF(g, 1e-9, 0.0), x, 1e-9), -1);  // F = tol is not FR
  EXPECT_EQ(CellSide(g, PlantedF(g, 2e-9, 0.0), x, 1e-9), 1);
  const double far[2] = {3.5, 0.5};  // cell [3, 4]: F = 0 (feasible, not FR) is not FR
  EXPECT_EQ(CellSide(g, PlantedF(g, 0.5, 0.0), far, 1e-9), -1);
}

TEST(CellSide, UsesTheBracketingNodesOfAGradedAxis) {
  // x nodes 0, 0.1, 0.3, 0.7, 1.5 (non-uniform): FR at indices 0..2, the cell [0.3, 0.7]
  // straddles, [0.7, 1.5] has no FR corner.
  Axis x{"x", "", 0, 1.5, 5};
  x.nodes = {0, 0.1, 0.3, 0.7, 1.5};
  const Grid g({x, {"y", "", 0, 1, 2}});
  const std::vector<double> F = PlantedF(g, 1, -1);
  const double xs[4] = {0.05, 0.2, 0.5, 1.0};
  for (int i = 0; i < 4; ++i) {
    const double p[2] = {xs[i], 0.3};
    EXPECT_EQ(CellSide(g, F, p, 1e-12), ExpectedSide(i)) << xs[i];
  }
}

TEST(CellSide, WrapsThePeriodicAxisCellThroughItsEnd) {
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
    EXPECT_EQ(CellSide(g, F, p, 1e-12), expect[c]) << c;
  }
}

}  // namespace
}  // namespace frdp::verify
