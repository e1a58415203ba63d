#include <gtest/gtest.h>

#include <cmath>
#include <ostream>
#include <random>
#include <string>
#include <vector>

#include "common/error.h"
#include "grid/grid.h"

namespace frdp {

// gtest prints the parameter by name (ADL finds this in Interpolation's namespace).
void PrintTo(Interpolation i, std::ostream* os) { *os << ToString(i); }

namespace {

Grid Make3d(Interpolation interp) {
  return Grid({{"a", "", -1, 2, 7, false}, {"b", "", 0, 1, 5, false}, {"c", "", -3, 3, 4, true}},
              interp);
}

TEST(Grid, IndexMultiAndPointRoundTrip) {
  const Grid g = Make3d(Interpolation::kMultilinear);
  ASSERT_EQ(g.size(), 7 * 5 * 4);
  std::vector<int> multi(3);
  std::vector<double> x(3);
  for (std::int64_t i = 0; i < g.size(); ++i) {
    g.Multi(i, multi.data());
    EXPECT_EQ(g.Index(multi.data()), i);
    g.Point(i, x.data());
    for (int d = 0; d < 3; ++d) EXPECT_DOUBLE_EQ(x[d], g.axis(d).node(multi[d]));
  }
  // C order: the last axis is fastest.
  EXPECT_EQ(g.stride(2), 1);
  EXPECT_EQ(g.stride(1), 4);
  EXPECT_EQ(g.stride(0), 20);
}

TEST(Grid, NodesHitTheBoxEndsAndAreSymmetricAboutZero) {
  const Axis a{"ds", "m", -10, 10, 201, false};
  EXPECT_EQ(a.node(0), -10.0);
  EXPECT_EQ(a.node(200), 10.0);
  for (int i = 0; i <= 200; ++i) EXPECT_EQ(a.node(i), -a.node(200 - i)) << i;
  EXPECT_EQ(a.node(101), 0.1);  // the goal edge |ds| <= 0.1 is a node
}

TEST(Grid, PeriodicAxisExcludesItsUpperEnd) {
  const Axis a{"phase", "rad", 0, 2 * M_PI, 8, true};
  EXPECT_DOUBLE_EQ(a.spacing(), 2 * M_PI / 8);
  EXPECT_LT(a.node(7), a.hi);
}

// Multilinear and Kuhn-simplex interpolation are both exact on affine functions, with
// non-negative weights summing to one: checked at random points, to rounding (1e-12).
class InterpolationExactness : public ::testing::TestWithParam<Interpolation> {};

TEST_P(InterpolationExactness, ReproducesAffineFunctionsWithConvexWeights) {
  const Grid g = Make3d(GetParam());
  // A periodic axis breaks affinity across the seam, so use only a and b there.
  auto f = [](const double* x) { return 0.3 + 1.7 * x[0] - 2.2 * x[1]; };
  std::vector<double> values(g.size());
  std::vector<double> x(3);
  for (std::int64_t i = 0; i < g.size(); ++i) {
    g.Point(i, x.data());
    values[i] = f(x.data());
  }
  std::mt19937 rng(7);
  std::uniform_real_distribution<double> ua(-1, 2), ub(0, 1), uc(-3, 3);
  std::vector<std::int32_t> idx(g.stencil_size());
  std::vector<double> w(g.stencil_size());
  for (int trial = 0; trial < 2000; ++trial) {
    x = {ua(rng), ub(rng), uc(rng)};
    g.Stencil(x.data(), idx.data(), w.data());
    double sum = 0;
    for (double wk : w) {
      EXPECT_GE(wk, 0.0);
      sum += wk;
    }
    EXPECT_NEAR(sum, 1.0, 1e-12);
    EXPECT_NEAR(g.Interpolate(x.data(), values.data()), f(x.data()), 1e-12);
  }
}

INSTANTIATE_TEST_SUITE_P(Grid, InterpolationExactness,
                         ::testing::Values(Interpolation::kMultilinear, Interpolation::kSimplex),
                         [](const auto& info) { return ToString(info.param); });

TEST(Grid, StencilSizeIsTwoToTheNOrNPlusOne) {
  EXPECT_EQ(Make3d(Interpolation::kMultilinear).stencil_size(), 8);
  EXPECT_EQ(Make3d(Interpolation::kSimplex).stencil_size(), 4);
}

TEST(Grid, PeriodicInterpolationWrapsAcrossTheSeam) {
  const Grid g({{"phase", "rad", 0, 1, 4, true}});
  const std::vector<double> values = {10, 20, 30, 40};
  double x = 0.875;  // halfway between node 3 (0.75) and node 0 (1.0 ≡ 0)
  EXPECT_NEAR(g.Interpolate(&x, values.data()), 25.0, 1e-12);
  double y = 1.25;
  g.Wrap(&y);
  EXPECT_NEAR(y, 0.25, 1e-15);
}

TEST(Grid, OutsideFaceNamesAxisAndSide) {
  const Grid g = Make3d(Interpolation::kMultilinear);
  double below_b[3] = {0, -0.1, 0};
  double above_a[3] = {2.5, 0.5, 0};
  double periodic_far[3] = {0, 0.5, 100};
  EXPECT_EQ(g.OutsideFace(below_b), 2);  // axis 1, lo
  EXPECT_EQ(g.OutsideFace(above_a), 1);  // axis 0, hi
  EXPECT_EQ(g.OutsideFace(periodic_far), -1);
}

TEST(Grid, BadAxesThrowNamingTheAxis) {
  try {
    Grid({{"speed", "m/s", 1, 1, 5, false}});
    FAIL() << "expected UserError";
  } catch (const UserError& e) {
    EXPECT_NE(std::string(e.what()).find("axis 'speed' needs finite lo < hi"), std::string::npos)
        << e.what();
  }
  try {
    Grid({{"gap", "m", 0, 1, 1, false}});
    FAIL() << "expected UserError";
  } catch (const UserError& e) {
    EXPECT_NE(std::string(e.what()).find("axis 'gap' needs n >= 2"), std::string::npos) << e.what();
  }
}

// kMaxDim axes at most, and stencils of at most kMaxStencil nodes: 2^11 multilinear corners
// are refused where 11 axes with simplex interpolation (12 nodes) are not.
TEST(Grid, AxesAndStencilsBeyondTheLimitsAreRefused) {
  auto axes = [](int n) {
    std::vector<Axis> a;
    for (int d = 0; d < n; ++d)
      a.push_back({std::string(1, static_cast<char>('a' + d)), "", 0, 1, 2, false});
    return a;
  };
  EXPECT_EQ(Grid(axes(10)).stencil_size(), kMaxStencil);
  EXPECT_EQ(Grid(axes(11), Interpolation::kSimplex).stencil_size(), 12);
  EXPECT_EQ(Grid(axes(kMaxDim), Interpolation::kSimplex).dim(), kMaxDim);
  try {
    Grid{axes(11)};
    FAIL() << "expected UserError";
  } catch (const UserError& e) {
    EXPECT_NE(std::string(e.what()).find("use simplex interpolation"), std::string::npos)
        << e.what();
  }
  try {
    Grid(axes(kMaxDim + 1), Interpolation::kSimplex);
    FAIL() << "expected UserError";
  } catch (const UserError& e) {
    EXPECT_NE(std::string(e.what()).find("a grid has at most 16 axes"), std::string::npos)
        << e.what();
  }
}

}  // namespace
}  // namespace frdp
