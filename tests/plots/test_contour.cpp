// Tests for plots/contour.h: marching squares regions, level curves, Hausdorff distance, export.
//
// Error bounds used below (h = longest cell edge, L = cell diagonal, circle of radius R):
//  * On a cell edge crossing the circle, v = R - r restricted to the edge has |v''| <= 1/r_min
//    with r_min >= R - h, so linear interpolation puts the crossing where |v| <= h^2/(8(R - h)),
//    i.e. every vertex is within delta = h^2/(8(R-h)) + kEdgeEps*h of the circle (radially).
//  * A chord of length <= L between such vertices stays within radius
//    [R - delta - L^2/(4(R - delta)), R + delta] ("d" below), so the polygon and the disc differ
//    only inside the annulus R +- d, whose area is 4 pi R d.
#include <gtest/gtest.h>

#include <cmath>
#include <functional>
#include <limits>
#include <map>
#include <nlohmann/json.hpp>
#include <numbers>
#include <random>
#include <sstream>

#include "plots/contour.h"

namespace frdp::plots {
namespace {

constexpr double kPi = std::numbers::pi;

struct CircleBounds {
  double delta;  // vertex radial error
  double d;      // boundary radial error (vertices and chords)
};

CircleBounds Bounds(const Field2D& f, double r) {
  const double h = std::max(f.hx(), f.hy());
  const double l2 = f.hx() * f.hx() + f.hy() * f.hy();
  const double delta = h * h / (8 * (r - h)) + kEdgeEps * h + 1e-12;
  return {delta, delta + l2 / (4 * (r - delta))};
}

// v = R - |p - c| on a grid with unequal spacings (hx = 0.05, hy = 0.065).
Field2D Disc(double r, double cx = 0.1, double cy = -0.05, int nx = 61, int ny = 41) {
  return SampleField(-1.5, 1.5, nx, -1.3, 1.3, ny,
                     [&](double x, double y) { return r - std::hypot(x - cx, y - cy); });
}

double SignedArea(const Ring& r) {
  double a = 0;
  for (size_t i = 0; i < r.pts.size(); ++i) {
    const Point2 &p = r.pts[i], &q = r.pts[(i + 1) % r.pts.size()];
    a += p.x * q.y - q.x * p.y;
  }
  return a / 2;
}

std::vector<Point2> Circle(double r, int n, double cx = 0, double cy = 0) {
  std::vector<Point2> pts;
  for (int i = 0; i <= n; ++i) {
    const double t = 2 * kPi * (i % n) / n;
    pts.push_back({cx + r * std::cos(t), cy + r * std::sin(t)});
  }
  return pts;
}

TEST(Contour, DiscAreaMatchesExactCircle) {
  const double r = 1.0;
  const Field2D f = Disc(r);
  const auto regions = SuperlevelRegions(f, 0.0, true);
  ASSERT_EQ(regions.size(), 1u);
  EXPECT_TRUE(regions[0].holes.empty());
  const double exact = kPi * r * r;
  // The brief's coarse band, and the derived O(h^2) bound, which is ~15x tighter here.
  EXPECT_LE(std::abs(regions[0].area - exact), 2 * kPi * r * std::max(f.hx(), f.hy()));
  const CircleBounds b = Bounds(f, r);
  EXPECT_LE(std::abs(regions[0].area - exact), 4 * kPi * r * b.d);
  EXPECT_DOUBLE_EQ(TotalArea(regions), regions[0].area);
}

TEST(Contour, DiscVerticesLieOnTheCircleWithinQuadraticError) {
  const double r = 1.0;
  const Field2D f = Disc(r);
  const auto regions = SuperlevelRegions(f, 0.0, false);
  ASSERT_EQ(regions.size(), 1u);
  const double delta = Bounds(f, r).delta;
  ASSERT_GT(regions[0].outer.pts.size(), 50u);
  for (const Point2& p : regions[0].outer.pts)
    EXPECT_LE(std::abs(std::hypot(p.x - 0.1, p.y + 0.05) - r), delta) << p.x << "," << p.y;
}

TEST(Contour, DiscPerimeterMatchesCircumference) {
  const double r = 1.0;
  const Field2D f = Disc(r);
  const auto regions = SuperlevelRegions(f, 0.0, true);
  ASSERT_EQ(regions.size(), 1u);
  const auto& pts = regions[0].outer.pts;
  // The ring winds once around the centre with monotone angle, so each chord is at most
  // (R + delta) * dtheta + 2 delta long; and a curve enclosing the disc R - d is >= 2 pi (R - d).
  double winding = 0;
  for (size_t i = 0; i < pts.size(); ++i) {
    const Point2 &p = pts[i], &q = pts[(i + 1) % pts.size()];
    const double dt = std::remainder(
        std::atan2(q.y + 0.05, q.x - 0.1) - std::atan2(p.y + 0.05, p.x - 0.1), 2 * kPi);
    EXPECT_GT(dt, 0.0);
    winding += dt;
  }
  EXPECT_NEAR(winding, 2 * kPi, 1e-9);
  const CircleBounds b = Bounds(f, r);
  EXPECT_GE(regions[0].perimeter, 2 * kPi * (r - b.d));
  EXPECT_LE(regions[0].perimeter, 2 * kPi * (r + b.delta) + 2 * b.delta * pts.size());
  EXPECT_NEAR(regions[0].perimeter, 2 * kPi * r, 2 * kPi * r * 1e-2);
}

TEST(Contour, AreaAgreesWithNodeCountArea) {
  const double r = 1.0;
  const Field2D f = Disc(r);
  int count = 0;
  for (double v : f.v) count += v > 0;
  const double node_area = count * f.hx() * f.hy();
  // The node cells (hx x hy, centred on nodes) of inside nodes cover the disc R - diag/2 and lie
  // in the disc R + diag/2, so |node_area - pi R^2| <= 2 pi R diag.
  const double diag = std::hypot(f.hx(), f.hy());
  const double area = TotalArea(SuperlevelRegions(f, 0.0, true));
  EXPECT_LE(std::abs(area - node_area), 2 * kPi * r * diag + 4 * kPi * r * Bounds(f, r).d);
}

TEST(Contour, AnnulusIsOneRegionWithOneClockwiseHole) {
  const double r1 = 0.5, r2 = 1.2;
  const Field2D f = SampleField(-1.5, 1.5, 61, -1.5, 1.5, 61, [&](double x, double y) {
    const double r = std::hypot(x, y);
    return std::min(r - r1, r2 - r);
  });
  const auto regions = SuperlevelRegions(f, 0.0, false);
  ASSERT_EQ(regions.size(), 1u);
  ASSERT_EQ(regions[0].holes.size(), 1u);
  EXPECT_GT(SignedArea(regions[0].outer), 0.0);
  EXPECT_LT(SignedArea(regions[0].holes[0]), 0.0);
  const double exact = kPi * (r2 * r2 - r1 * r1);
  const double tol = 4 * kPi * r2 * Bounds(f, r2).d + 4 * kPi * r1 * Bounds(f, r1).d;
  EXPECT_NEAR(regions[0].area, exact, tol);
  EXPECT_NEAR(regions[0].area, SignedArea(regions[0].outer) + SignedArea(regions[0].holes[0]),
              1e-12);
  for (const Point2& p : regions[0].holes[0].pts)
    EXPECT_LE(std::abs(std::hypot(p.x, p.y) - r1), Bounds(f, r1).delta);
}

TEST(Contour, TwoSeparateDiscsGiveTwoRegions) {
  const double r = 0.6;
  const Field2D f = SampleField(-2, 2, 81, -1, 1, 41, [&](double x, double y) {
    return std::max(r - std::hypot(x + 1, y), r - std::hypot(x - 1, y));
  });
  const auto regions = SuperlevelRegions(f, 0.0, true);
  ASSERT_EQ(regions.size(), 2u);
  double cx[2];
  for (int k = 0; k < 2; ++k) {
    EXPECT_TRUE(regions[k].holes.empty());
    EXPECT_NEAR(regions[k].area, kPi * r * r, 4 * kPi * r * Bounds(f, r).d);
    cx[k] = regions[k].outer.pts[0].x;
  }
  EXPECT_LT(cx[0] * cx[1], 0.0);  // one on each side
}

TEST(Contour, HalfPlaneRegionIsClosedAlongTheDomainEdge) {
  const double a = 0.237;
  const Field2D f = SampleField(-1, 1, 21, -0.5, 0.7, 13, [&](double x, double) { return x - a; });
  const auto regions = SuperlevelRegions(f, 0.0, true);
  ASSERT_EQ(regions.size(), 1u);
  // A linear field is interpolated exactly: the rectangle [a, 1] x [-0.5, 0.7], with the 13
  // crossings on x = a and the two right-hand corners (edge nodes in between are dropped).
  EXPECT_NEAR(regions[0].area, (1 - a) * 1.2, 1e-12);
  EXPECT_EQ(regions[0].outer.pts.size(), 13u + 2u);
  EXPECT_NEAR(regions[0].perimeter, 2 * (1 - a) + 2 * 1.2, 1e-12);
  EXPECT_GT(SignedArea(regions[0].outer), 0.0);
}

TEST(Contour, DiagonalHalfPlaneCutsTheCornerExactly) {
  const Field2D f =
      SampleField(-1, 1, 21, -1, 1, 21, [](double x, double y) { return x + y - 0.33; });
  const auto regions = SuperlevelRegions(f, 0.0, false);
  ASSERT_EQ(regions.size(), 1u);
  EXPECT_NEAR(regions[0].area, (2 - 0.33) * (2 - 0.33) / 2, 1e-12);  // triangle at (1, 1)
  // x + y = 0.33 crosses the 17 grid lines x = -0.6 .. 1 and the 17 lines y = -0.6 .. 1 once
  // each; plus the corner (1, 1).
  EXPECT_EQ(regions[0].outer.pts.size(), 17u + 17u + 1u);
}

TEST(Contour, WholeDomainIsOneRectangle) {
  const Field2D f = SampleField(0, 3, 4, 0, 2, 3, [](double, double) { return 0.0; });
  const auto ge = SuperlevelRegions(f, 0.0, false);
  ASSERT_EQ(ge.size(), 1u);
  EXPECT_EQ(ge[0].outer.pts.size(), 4u);
  EXPECT_DOUBLE_EQ(ge[0].area, 6.0);
  EXPECT_TRUE(SuperlevelRegions(f, 0.0, true).empty());
}

// F = 0 on the square [-2, 2]^2 (exactly, by node index) with a positive bump of radius 0.5 at
// the centre, negative outside the square: feasible everywhere in the square, FR only in the bump.
Field2D Plateau() {
  Field2D f = SampleField(-3, 3, 61, -3, 3, 61, [](double, double) { return 0.0; });
  for (int i = 0; i < 61; ++i)
    for (int j = 0; j < 61; ++j) {
      const int m = std::max(std::abs(i - 30), std::abs(j - 30));
      double& v = f.v[i * 61 + j];
      if (m > 20)
        v = -0.1 * (m - 20);
      else
        v = std::max(0.0, 0.5 - std::hypot(f.x(i), f.y(j)));
    }
  return f;
}

TEST(Contour, ZeroPlateauIsARegionForNonStrictOnly) {
  const Field2D f = Plateau();
  const double h = f.hx();
  const auto ge = SuperlevelRegions(f, 0.0, false);
  ASSERT_EQ(ge.size(), 1u);
  EXPECT_TRUE(ge[0].holes.empty());
  // The boundary sits kEdgeEps * h outside the plateau's edge nodes.
  EXPECT_NEAR(ge[0].area, std::pow(4 + 2 * kEdgeEps * h, 2), 1e-12);

  const auto gt = SuperlevelRegions(f, 0.0, true);
  ASSERT_EQ(gt.size(), 1u);
  // Only the bump: its boundary runs (just inside) through the first zero nodes, which lie within
  // h of the circle r = 0.5, so the area is between the disc r = 0.5 minus chord sagitta and the
  // disc r = 0.5 + h.
  const double l2 = 2 * h * h;
  EXPECT_GE(gt[0].area, kPi * std::pow(0.5 - l2 / (4 * 0.5), 2));
  EXPECT_LE(gt[0].area, kPi * std::pow(0.5 + h, 2));
}

TEST(Contour, IsolatedZeroNodeIsATinyRegionForNonStrictOnly) {
  Field2D f = SampleField(0, 4, 5, 0, 4, 5, [](double, double) { return -1.0; });
  f.v[2 * 5 + 2] = 0.0;
  const auto ge = SuperlevelRegions(f, 0.0, false);
  ASSERT_EQ(ge.size(), 1u);
  EXPECT_EQ(ge[0].outer.pts.size(), 4u);
  EXPECT_NEAR(ge[0].area, 2 * kEdgeEps * kEdgeEps, 1e-18);  // diamond with half-diagonal eps
  EXPECT_TRUE(SuperlevelRegions(f, 0.0, true).empty());
}

TEST(Contour, SaddleCellIsResolvedByTheBilinearSaddleValue) {
  // Corners (0,0) and (1,1) at +1, (1,0) and (0,1) at -1: the saddle value is exactly 0, so the
  // two positive corners are joined for >= 0 (area 1 - 2/8) and separate for > 0 (2 x 1/8).
  Field2D f = SampleField(0, 1, 2, 0, 1, 2, [](double, double) { return 0.0; });
  f.v = {1.0, -1.0, -1.0, 1.0};  // v[ix*ny+iy]: (0,0), (0,1), (1,0), (1,1)
  const auto ge = SuperlevelRegions(f, 0.0, false);
  ASSERT_EQ(ge.size(), 1u);
  EXPECT_NEAR(ge[0].area, 0.75, 1e-12);
  const auto gt = SuperlevelRegions(f, 0.0, true);
  ASSERT_EQ(gt.size(), 2u);
  EXPECT_NEAR(gt[0].area, 0.125, 1e-12);
  EXPECT_NEAR(gt[1].area, 0.125, 1e-12);
  // Positive corners at +2: saddle value 0.5 > 0, joined either way.
  f.v = {2.0, -1.0, -1.0, 2.0};
  EXPECT_EQ(SuperlevelRegions(f, 0.0, true).size(), 1u);
}

TEST(Contour, RegionAndComplementTileTheDomainOnNoise) {
  // {v >= L} and {-v > -L} use the same crossings and complementary saddle decisions, so on any
  // field their areas add up to the domain area: exercises saddles, nesting and edge closing.
  std::mt19937 rng(7);
  std::uniform_real_distribution<double> u(-1, 1);
  Field2D f = SampleField(-2, 3, 41, -1, 2, 31, [&](double, double) { return u(rng); });
  for (int k = 0; k < 100; ++k) f.v[(k * 37) % f.v.size()] = 0.1;  // exact-level nodes
  Field2D g = f;
  for (double& v : g.v) v = -v;
  const auto a = SuperlevelRegions(f, 0.1, false);
  const auto b = SuperlevelRegions(g, -0.1, true);
  EXPECT_GT(a.size(), 10u);
  size_t holes = 0;
  for (const auto& r : a) {
    holes += r.holes.size();
    EXPECT_GT(SignedArea(r.outer), 0.0);
    for (const auto& h : r.holes) EXPECT_LT(SignedArea(h), 0.0);
  }
  EXPECT_GT(holes, 0u);
  EXPECT_NEAR(TotalArea(a) + TotalArea(b), 5.0 * 3.0, 1e-9);
}

TEST(Contour, EmptyAndMalformedFields) {
  const Field2D f = SampleField(0, 1, 3, 0, 1, 3, [](double, double) { return -1.0; });
  EXPECT_TRUE(SuperlevelRegions(f, 0.0, false).empty());
  EXPECT_TRUE(LevelCurves(f, 0.0).empty());
  Field2D bad = f;
  bad.v.pop_back();
  EXPECT_THROW(SuperlevelRegions(bad, 0.0, false), std::invalid_argument);
}

TEST(LevelCurves, DiscCurveIsWithinQuadraticHausdorffDistanceOfTheCircle) {
  const double r = 1.0;
  const Field2D f = Disc(r);
  const auto curves = LevelCurves(f, 0.0);
  ASSERT_EQ(curves.size(), 1u);
  EXPECT_EQ(curves[0].front().x, curves[0].back().x);  // closed: first point repeated
  const int n = 20000;
  const double d = HausdorffDistance(curves, {Circle(r, n, 0.1, -0.05)});
  // Every ray from the centre meets the curve within d of the circle; the sampled circle is
  // within R (1 - cos(pi/n)) of the true one.  Sampling only lowers the computed value.
  EXPECT_LE(d, Bounds(f, r).d + r * (1 - std::cos(kPi / n)));
  // It shrinks with h^2: halving h (roughly) cuts the distance by well over half.
  const Field2D fine = Disc(r, 0.1, -0.05, 121, 81);
  const double d_fine = HausdorffDistance(LevelCurves(fine, 0.0), {Circle(r, n, 0.1, -0.05)});
  EXPECT_LE(d_fine, Bounds(fine, r).d + r * (1 - std::cos(kPi / n)));
  EXPECT_LT(d_fine, 0.5 * d);
}

TEST(LevelCurves, CurvesEndingOnTheDomainEdgeAreOpen) {
  const Field2D f = SampleField(-1, 1, 11, -1, 1, 11, [](double x, double) { return x - 0.05; });
  const auto curves = LevelCurves(f, 0.0);
  ASSERT_EQ(curves.size(), 1u);
  ASSERT_EQ(curves[0].size(), 11u);
  for (const Point2& p : curves[0]) EXPECT_NEAR(p.x, 0.05, 1e-12);
  // {v >= 0} (x >= 0.05) on the left: the curve runs downwards.
  EXPECT_GT(curves[0].front().y, curves[0].back().y);
}

TEST(Hausdorff, SetWithItselfIsZero) {
  const std::vector<std::vector<Point2>> a = {Circle(1.0, 500), {{3, 3}, {4, 5}}};
  EXPECT_LE(HausdorffDistance(a, a), 1e-12);
}

TEST(Hausdorff, ConcentricCirclesAreTheirRadiusDifferenceApart) {
  const int n = 4000;
  const double step = 1e-5;
  const double d = HausdorffDistance({Circle(1.0, n)}, {Circle(1.2, n)}, step);
  // The inscribed polygons deviate from their circles by at most 1.2 (1 - cos(pi/n)); sampling
  // lowers the result by at most step / 2.
  const double tol = 1.2 * (1 - std::cos(kPi / n)) + step / 2;
  EXPECT_NEAR(d, 0.2, tol);
}

TEST(Hausdorff, EmptySets) {
  const std::vector<std::vector<Point2>> none, one = {{{0, 0}, {1, 0}}};
  EXPECT_EQ(HausdorffDistance(none, none), 0.0);
  EXPECT_EQ(HausdorffDistance(none, one), std::numeric_limits<double>::infinity());
  EXPECT_EQ(HausdorffDistance(one, none), std::numeric_limits<double>::infinity());
  EXPECT_NEAR(HausdorffDistance(one, {{{0, 2}}}), std::hypot(1.0, 2.0), 1e-12);
}

std::vector<Region> AnnulusAndDisc() {
  const Field2D f = SampleField(-3, 3, 61, -1.5, 1.5, 31, [](double x, double y) {
    const double r = std::hypot(x + 1.4, y);
    return std::max(std::min(r - 0.4, 1.2 - r), 0.8 - std::hypot(x - 1.8, y));
  });
  return SuperlevelRegions(f, 0.0, true);
}

TEST(Export, JsonRoundTripsVertexCounts) {
  const auto regions = AnnulusAndDisc();
  ASSERT_EQ(regions.size(), 2u);
  const auto j = nlohmann::json::parse(RegionsToJson(regions));
  ASSERT_EQ(j.size(), regions.size());
  for (size_t k = 0; k < regions.size(); ++k) {
    EXPECT_EQ(j[k]["outer"].size(), regions[k].outer.pts.size());
    ASSERT_EQ(j[k]["holes"].size(), regions[k].holes.size());
    for (size_t h = 0; h < regions[k].holes.size(); ++h)
      EXPECT_EQ(j[k]["holes"][h].size(), regions[k].holes[h].pts.size());
    EXPECT_DOUBLE_EQ(j[k]["area"].get<double>(), regions[k].area);
    EXPECT_DOUBLE_EQ(j[k]["outer"][0][0].get<double>(), regions[k].outer.pts[0].x);
  }
}

TEST(Export, CsvRoundTripsVertexCounts) {
  const auto regions = AnnulusAndDisc();
  std::istringstream in(RegionsToCsv(regions));
  std::string line;
  std::getline(in, line);
  EXPECT_EQ(line, "region,ring,vertex,x,y");
  std::map<std::pair<size_t, size_t>, size_t> counts;
  while (std::getline(in, line)) {
    size_t region, ring, vertex;
    double x, y;
    ASSERT_EQ(std::sscanf(line.c_str(), "%zu,%zu,%zu,%lf,%lf", &region, &ring, &vertex, &x, &y), 5)
        << line;
    EXPECT_EQ(vertex, (counts[{region, ring}]++));
    const Ring& r = ring == 0 ? regions.at(region).outer : regions.at(region).holes.at(ring - 1);
    EXPECT_EQ(x, r.pts.at(vertex).x);
    EXPECT_EQ(y, r.pts.at(vertex).y);
  }
  size_t total = 0;
  for (size_t k = 0; k < regions.size(); ++k) {
    EXPECT_EQ((counts[{k, 0}]), regions[k].outer.pts.size());
    total += regions[k].outer.pts.size();
    for (size_t h = 0; h < regions[k].holes.size(); ++h) {
      EXPECT_EQ((counts[{k, h + 1}]), regions[k].holes[h].pts.size());
      total += regions[k].holes[h].pts.size();
    }
  }
  EXPECT_EQ(counts.size(), 3u);  // annulus outer + hole, disc
  EXPECT_GT(total, 100u);
}


// ---- non-uniform axes (graded grids): node coordinates listed in Field2D::xs / ys ----

// Nodes on [lo, hi] whose spacing grows geometrically by `q` per cell away from the middle.
std::vector<double> GradedNodes(double lo, double hi, int n, double q) {
  std::vector<double> w;  // half the cells, from the middle outwards
  const int half = (n - 1) / 2;
  double sum = 0;
  for (int i = 0; i < half; ++i) w.push_back(std::pow(q, i)), sum += w.back();
  std::vector<double> x(n);
  const double mid = (lo + hi) / 2, scale = (hi - lo) / 2 / sum;
  x[half] = mid;
  for (int i = 0; i < half; ++i) {
    x[half + 1 + i] = x[half + i] + w[i] * scale;
    x[half - 1 - i] = x[half - i] - w[i] * scale;
  }
  x.front() = lo, x.back() = hi;
  return x;
}

Field2D GradedField(std::vector<double> xs, std::vector<double> ys,
                    const std::function<double(double, double)>& v) {
  Field2D f;
  f.nx = static_cast<int>(xs.size()), f.ny = static_cast<int>(ys.size());
  f.x_lo = xs.front(), f.x_hi = xs.back(), f.y_lo = ys.front(), f.y_hi = ys.back();
  for (double x : xs)
    for (double y : ys) f.v.push_back(v(x, y));
  f.xs = std::move(xs), f.ys = std::move(ys);
  return f;
}

// Linear interpolation along an edge is exact for an affine field in the nodes' own
// coordinates, so the zero level of x - 0.3 is the line x = 0.3 on any node spacing.
TEST(Contour, TheLevelOfAnAffineFieldOnGradedAxesIsExact) {
  const Field2D f = GradedField(GradedNodes(-1, 1, 21, 1.3), GradedNodes(-2, 2, 15, 1.5),
                                [](double x, double y) { return x - 0.3 + 0 * y; });
  const auto curves = LevelCurves(f, 0.0);
  ASSERT_EQ(curves.size(), 1u);
  double y_lo = 1e9, y_hi = -1e9;
  for (const Point2& p : curves[0]) {
    EXPECT_NEAR(p.x, 0.3, 1e-12);
    y_lo = std::min(y_lo, p.y), y_hi = std::max(y_hi, p.y);
  }
  EXPECT_EQ(y_lo, -2.0);
  EXPECT_EQ(y_hi, 2.0);
}

// A disc on graded axes: its area within the circle bound of the widest cell.
TEST(Contour, DiscAreaOnGradedAxesMatchesTheExactCircle) {
  const double r = 0.8;
  const std::vector<double> xs = GradedNodes(-1.5, 1.5, 41, 1.08), ys = GradedNodes(-1.3, 1.3, 31, 1.1);
  const Field2D f = GradedField(xs, ys, [&](double x, double y) { return r - std::hypot(x, y); });
  EXPECT_NO_THROW(f.Validate());
  double hx = 0, hy = 0;
  for (size_t i = 1; i < xs.size(); ++i) hx = std::max(hx, xs[i] - xs[i - 1]);
  for (size_t i = 1; i < ys.size(); ++i) hy = std::max(hy, ys[i] - ys[i - 1]);
  const double h = std::max(hx, hy), l2 = hx * hx + hy * hy;
  const double delta = h * h / (8 * (r - h)) + kEdgeEps * h + 1e-12;
  const double d = delta + l2 / (4 * (r - delta));
  const auto regions = SuperlevelRegions(f, 0.0, true);
  ASSERT_EQ(regions.size(), 1u);
  EXPECT_LE(std::abs(regions[0].area - kPi * r * r), 4 * kPi * r * d);
  // The same values drawn as if the nodes were evenly spaced give another area: the
  // coordinates are what is tested, not the topology alone.
  Field2D even = f;
  even.xs.clear(), even.ys.clear();
  EXPECT_GT(std::abs(SuperlevelRegions(even, 0.0, true)[0].area - kPi * r * r),
            4 * kPi * r * d);
}

TEST(Field2D, EvenIndexOfAGradedAxisIsTheNodesPositionAndTheIdentityOnAUniformOne) {
  const Field2D f = GradedField(GradedNodes(-1, 1, 11, 1.4), {0.0, 1.0},
                                [](double, double) { return 0.0; });
  for (int i = 0; i < f.nx; ++i)
    EXPECT_NEAR(f.EvenX(i), (f.xs[i] + 1) / 2 * 10, 1e-12) << i;
  EXPECT_NEAR(f.EvenX(2.5), ((f.xs[2] + f.xs[3]) / 2 + 1) / 2 * 10, 1e-12);
  EXPECT_EQ(f.EvenY(0.25), 0.25);  // ys [0, 1] over 2 nodes is uniform anyway
  Field2D bad = f;
  bad.xs[3] = bad.xs[2];
  EXPECT_THROW(bad.Validate(), std::invalid_argument);
}

}  // namespace
}  // namespace frdp::plots
