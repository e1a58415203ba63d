// The quadrotor hover's state box against its safe set (issue 13): a box whose position and
// angle edges are nodes of a larger grid lying beyond the constraints (|x|, |z| > err_max,
// |θ| > 0.2) gives the same successor table and the same F* at the common nodes, because
// every node of the larger grid outside it is a violation, and every successor leaving it is
// a violation in both (c is evaluated at the exact successor, SPEC §2). A box that cuts the
// safe set does not. Axes are dyadic so that the common nodes are the same doubles.
#include <gtest/gtest.h>

#include <algorithm>
#include <cmath>
#include <iterator>
#include <string>
#include <utility>
#include <vector>

#include "dynamics/successors.h"
#include "grid/grid.h"
#include "model/grid_spec.h"
#include "solve/solver.h"
#include "solver_cases.h"

namespace frdp {
namespace {

using namespace solver_cases;

// x, z on [-p, p], θ on [-t, t] (spacing 0.125 and 0.0625 below); velocities and rate fixed.
Grid HoverGrid(double p, int n_pos, double t, int n_theta) {
  return Grid({{"x", "m", -p, p, n_pos, false},
               {"z", "m", -p, p, n_pos, false},
               {"xdot", "m/s", -1, 1, 5, false},
               {"zdot", "m/s", -1, 1, 5, false},
               {"theta", "rad", -t, t, n_theta, false},
               {"thetadot", "rad/s", -1.5, 1.5, 5, false}},
              Interpolation::kSimplex);
}

// The node of `big` at the coordinates of node i of `small` (their spacings are equal and
// small's box lies on big's nodes).
std::int64_t BigNode(const Grid& small, const Grid& big, std::int64_t i) {
  int m[6];
  small.Multi(i, m);
  for (int d = 0; d < 6; ++d) {
    const double shift = (small.axis(d).lo - big.axis(d).lo) / big.axis(d).spacing();
    m[d] += static_cast<int>(std::lround(shift));
  }
  return big.Index(m);
}

// The stencil of (i, a) with its nodes named in big's indices (sinks as -1 goal, -2
// violation), merged and sorted; entries of weight 0 dropped.
std::vector<std::pair<std::int64_t, double>> Named(const SuccessorTable& t, const Grid& g,
                                                   const Grid& big, std::int64_t i, int a) {
  std::vector<std::int32_t> idx(t.stencil_size());
  std::vector<double> w(t.stencil_size());
  t.PairStencil(i, a, idx.data(), w.data());
  std::vector<std::pair<std::int64_t, double>> e;
  for (int k = 0; k < t.stencil_size(); ++k) {
    if (w[k] == 0) continue;
    const std::int64_t j = idx[k] == t.goal_sink()        ? -1
                           : idx[k] == t.violation_sink() ? -2
                           : &g == &big                   ? idx[k]
                                                          : BigNode(g, big, idx[k]);
    e.emplace_back(j, w[k]);
  }
  return MergedByNode(std::move(e));
}

TEST(HoverBox, ABoxJustBeyondTheSafeSetGivesTheSameTableAndFAtTheCommonNodes) {
  const auto model = Make("quad-hover");
  const Grid big = HoverGrid(1.0, 17, 0.5, 17);     // x, z ± 1; θ ± 0.5
  const Grid small = HoverGrid(0.375, 7, 0.25, 9);  // x, z ± 0.375 > 0.3; θ ± 0.25 > 0.2
  const SuccessorTable tb = TableOf(*model, &big), ts = TableOf(*model, &small);

  // Nothing of big outside small is free: every such node violates a constraint.
  std::vector<bool> common(big.size(), false);
  for (std::int64_t i = 0; i < small.size(); ++i) common[BigNode(small, big, i)] = true;
  std::int64_t outside_not_violating = 0;
  for (std::int64_t j = 0; j < big.size(); ++j)
    outside_not_violating += !common[j] && tb.kind(j) != NodeKind::kViolation;
  EXPECT_EQ(outside_not_violating, 0);

  // The same kinds, and per pair the same class and the same stencil: the same nodes, and
  // weights equal to the ODE tolerance, not bitwise (the flow offset is integrated from each
  // grid's own first x and z node, and SUNDIALS' error weights depend on |x|, |z|: measured
  // 5.8e-12 here at rtol 1e-10, atol 1e-12).
  std::int64_t kind_differs = 0, class_differs = 0, nodes_differ = 0, stencils = 0;
  double worst_w = 0;
  for (std::int64_t i = 0; i < small.size(); ++i) {
    const std::int64_t j = BigNode(small, big, i);
    if (ts.kind(i) != tb.kind(j)) ++kind_differs;
    if (ts.kind(i) != NodeKind::kFree) continue;
    for (int a = 0; a < ts.num_actions(); ++a) {
      const PairClass cs = ts.pair_class(i, a), cb = tb.pair_class(j, a);
      if (cs != cb) {
        ++class_differs;
        continue;
      }
      const auto es = Named(ts, small, big, i, a), eb = Named(tb, big, big, j, a);
      if (es.size() != eb.size()) {
        ++nodes_differ;
        continue;
      }
      for (std::size_t k = 0; k < es.size(); ++k) {
        nodes_differ += es[k].first != eb[k].first;
        worst_w = std::max(worst_w, std::abs(es[k].second - eb[k].second));
      }
      stencils += cs == PairClass::kStencil;
    }
  }
  EXPECT_EQ(kind_differs, 0);
  EXPECT_EQ(class_differs, 0);
  EXPECT_EQ(nodes_differ, 0);
  EXPECT_LE(worst_w, 1e-9);
  EXPECT_GT(stencils, 100000);
  EXPECT_EQ(ts.count(NodeKind::kFree), tb.count(NodeKind::kFree));

  // Hence the same F* within the two solves' certified bounds (plus what weights 1e-9 apart
  // can move a fixed point of a γ-contraction: 2e-9 γ/(1-γ) < 1e-6), and the same FR nodes.
  const FrSolution fb = Solve(tb, model->gamma()), fs = Solve(ts, model->gamma());
  double worst_f = 0;
  std::int64_t fr_small = 0, fr_differs = 0;
  for (std::int64_t i = 0; i < small.size(); ++i) {
    const double a = fs.F[i], b = fb.F[BigNode(small, big, i)];
    worst_f = std::max(worst_f, std::abs(a - b));
    fr_small += a > 0;
    fr_differs += (a > 0) != (b > 0);
  }
  EXPECT_LE(worst_f, fs.summary.bound + fb.summary.bound + 1e-6);
  EXPECT_GT(fr_small, 1000);
  EXPECT_EQ(fr_differs, 0);
  std::int64_t fr_big = 0;
  for (std::int64_t j = 0; j < big.size(); ++j) fr_big += fb.F[j] > 0;
  EXPECT_EQ(fr_big, fr_small);
}

TEST(HoverBox, ABoxThatCutsTheSafeSetChangesF) {
  // x, z ± 0.25 < err_max = 0.3: successors beyond 0.25 are safe but leave the box, so they
  // count as violations and F drops at common nodes near the cut.
  const auto model = Make("quad-hover");
  const Grid big = HoverGrid(0.375, 7, 0.25, 9), cut = HoverGrid(0.25, 5, 0.25, 9);
  const SuccessorTable tb = TableOf(*model, &big), tc = TableOf(*model, &cut);
  const FrSolution fb = Solve(tb, model->gamma()), fc = Solve(tc, model->gamma());
  double worst = 0;
  for (std::int64_t i = 0; i < cut.size(); ++i)
    worst = std::max(worst, fb.F[BigNode(cut, big, i)] - fc.F[i]);
  EXPECT_GT(worst, 0.01);
}

TEST(HoverBox, TheSafeBoxGridsLoadAsARefinementSequenceWithTheConstraintsBetweenNodes) {
  // grids/quad-hover-safe-N.toml: x, z on ±(err_max + h/2) = ±(0.3 + h/2), θ on
  // ±(theta_max + h/2) = ±(0.2 + h/2), so the boundaries lie midway between two nodes;
  // xdot ± 4.2, zdot ± 2, thetadot ± 1.5; every axis refined (or kept) from one grid to the
  // next. Every node on an x, z or θ box face violates a constraint, and the safe θ nodes'
  // widths sum to 2 theta_max exactly.
  const auto model = Make("quad-hover");
  const auto& c = dynamic_cast<const ContinuousModel&>(*model);
  const double safe[6] = {0.3, 0.3, 0, 0, 0.2, 0};
  const double half[6] = {0, 0, 4.2, 2.0, 0, 1.5};
  // -31s: -25 with zdot and theta at 31 (the axes its per-axis study finds sensitive).
  const struct {
    const char* name;
    int nx;
  } seq[9] = {{"9", 9},   {"11", 11}, {"13", 13}, {"15", 15}, {"17", 17},
              {"19", 19}, {"21", 21}, {"25", 25}, {"31s", 25}};
  std::vector<int> prev(6, 0);
  for (int k = 0; k < static_cast<int>(std::size(seq)); ++k) {
    const Grid g = LoadGrid(std::string("quad-hover-safe-") + seq[k].name, *model);
    ASSERT_EQ(g.dim(), 6);
    EXPECT_EQ(g.interpolation(), Interpolation::kSimplex);
    std::int64_t size = 1;
    for (int d = 0; d < 6; ++d) {
      const Axis& ax = g.axis(d);
      EXPECT_TRUE(ax.uniform());
      EXPECT_EQ(ax.lo, -ax.hi) << d;
      const double edge = safe[d] > 0 ? safe[d] + ax.spacing() / 2 : half[d];
      EXPECT_NEAR(ax.hi, edge, 1e-12) << d;
      EXPECT_GE(ax.n, prev[d]) << d;
      prev[d] = ax.n;
      size *= ax.n;
    }
    double safe_theta = 0;
    for (int i = 0; i < g.axis(4).n; ++i)
      if (std::abs(g.axis(4).node(i)) <= 0.2) safe_theta += g.axis(4).node_width(i);
    EXPECT_NEAR(safe_theta, 0.4, 1e-12);
    EXPECT_EQ(g.axis(0).n, seq[k].nx) << seq[k].name;
    EXPECT_EQ(g.size(), size);
    if (k > 1) continue;  // the face check on the two smallest
    const std::unique_ptr<ModelWorkspace> ws = c.NewWorkspace();
    std::int64_t face_nodes = 0, face_safe = 0;
    int m[6];
    double x[6];
    for (std::int64_t i = 0; i < g.size(); ++i) {
      g.Multi(i, m);
      const bool on_face = m[0] == 0 || m[0] == g.axis(0).n - 1 || m[1] == 0 ||
                           m[1] == g.axis(1).n - 1 || m[4] == 0 || m[4] == g.axis(4).n - 1;
      if (!on_face) continue;
      g.Point(i, x);
      ++face_nodes;
      face_safe += !c.Violates(x, ws.get());
    }
    EXPECT_GT(face_nodes, 0);
    EXPECT_EQ(face_safe, 0);
  }
}

}  // namespace
}  // namespace frdp
