// frdp verify's exact answers: the simplest rational of a double, and the exact rational
// (GMP) solve of a tabular model against closed forms, the shortest safe paths of a
// non-slippery lake and the floating-point solution of a slippery one (verify/exact_tabular.h).
#include <gtest/gtest.h>

#include <algorithm>
#include <cmath>
#include <deque>
#include <string>

#include "common/progress.h"
#include "dynamics/successors.h"
#include "model/registry.h"
#include "solve/solver.h"
#include "verify/exact_tabular.h"
#include "verify/verify.h"

using namespace frdp;
using namespace frdp::verify;

TEST(SimplestRational, RecoversTheFractionsTheModelsMean) {
  EXPECT_EQ(SimplestRational(1.0 / 3.0), "1/3");
  EXPECT_EQ(SimplestRational(0.99), "99/100");
  EXPECT_EQ(SimplestRational(-0.25), "-1/4");
  EXPECT_EQ(SimplestRational(1.0), "1");
}

TEST(SolveExact, GivesTheClosedFormOfAGeometricRetry) {
  // One free state: goal with probability 1/3, stay with 2/3. F = γ/3 + (2γ/3) F, so
  // F = γ / (3 - 2γ) = 0.99 / 1.02 = 33/34.
  const std::int32_t goal_sink = 1;  // one node: the goal sink is index 1
  const SuccessorTable t = SuccessorTable::Explicit({NodeKind::kFree}, 1, 2, {goal_sink, 0},
                                                    {1.0 / 3.0, 2.0 / 3.0}, {0});
  const ExactResult ex = SolveExact(t, 0.99, {0});
  EXPECT_EQ(ex.F_text[0], "33/34");
  EXPECT_DOUBLE_EQ(ex.F[0], 33.0 / 34.0);
}

namespace {
// The built-in maps by path: the core resolves bare map names relative to the working
// directory when FRDP_MODELS_DIR is not compiled in, and ctest runs in the build tree.
std::string MapPath(const std::string& name) {
  return std::string(FRDP_SOURCE_DIR) + "/models/frozen_lake/" + name + ".txt";
}

std::unique_ptr<Model> Lake(bool slippery, const std::string& map = MapPath("frpi-11x11")) {
  const ModelEntry& e = FindModel("frozen-lake");
  ParamSet p = e.defaults();
  p.Set("slippery", slippery ? "true" : "false");
  p.Set("map", map);
  return e.make(p);
}
}  // namespace

TEST(SolveExact, NonSlipperyFrozenLakeIsGammaToTheShortestSafePathLength) {
  auto m = Lake(false);
  const auto& lake = dynamic_cast<const TabularModel&>(*m);
  const SuccessorTable t = BuildSuccessors(lake, {});
  const ExactResult ex = SolveExact(t, lake.gamma(), std::vector<std::int32_t>(t.num_nodes(), 0));
  // Breadth-first search backwards from the goal through non-hole cells.
  const Grid g = lake.grid();
  const int rows = g.axis(0).n, cols = g.axis(1).n;
  std::vector<int> dist(t.num_nodes(), -1);
  std::deque<std::int64_t> queue;
  for (std::int64_t s = 0; s < t.num_nodes(); ++s)
    if (lake.InGoal(s)) {
      dist[s] = 0;
      queue.push_back(s);
    }
  while (!queue.empty()) {
    const std::int64_t s = queue.front();
    queue.pop_front();
    for (std::int64_t p = 0; p < t.num_nodes(); ++p) {
      if (dist[p] >= 0 || lake.Violates(p) || lake.InGoal(p)) continue;
      for (int a = 0; a < 4; ++a)
        if (lake.Transitions(p, a)[0].next == s) {
          dist[p] = dist[s] + 1;
          queue.push_back(p);
          break;
        }
    }
  }
  (void)rows;
  (void)cols;
  // Cells that cannot reach the goal: safe forever (F* = 0) iff they lie in the greatest set
  // S of safe cells with an action that stays in S; the others are forced into a hole
  // (F* < 0, and F* = γ max_a F*(next) holds exactly).
  std::vector<bool> in_s(t.num_nodes());
  for (std::int64_t s = 0; s < t.num_nodes(); ++s)
    in_s[s] = dist[s] < 0 && !lake.Violates(s) && !lake.InGoal(s);
  for (bool changed = true; changed;) {
    changed = false;
    for (std::int64_t s = 0; s < t.num_nodes(); ++s) {
      if (!in_s[s]) continue;
      bool stays = false;
      for (int a = 0; a < 4; ++a) stays = stays || in_s[lake.Transitions(s, a)[0].next];
      if (!stays) {
        in_s[s] = false;
        changed = true;
      }
    }
  }
  int forced = 0;
  for (std::int64_t s = 0; s < t.num_nodes(); ++s) {
    if (lake.Violates(s) || lake.InGoal(s)) continue;
    if (dist[s] >= 0) {
      EXPECT_NEAR(ex.F[s], std::pow(0.99, dist[s]), 1e-15) << "state " << s;
    } else if (in_s[s]) {
      EXPECT_EQ(ex.F[s], 0.0) << "state " << s;
    } else {
      ++forced;
      EXPECT_LT(ex.F[s], 0.0) << "state " << s;
    }
  }
  EXPECT_GE(forced, 1);  // the 11x11 map has safe cells walled in by holes
}

TEST(SolveExact, AgreesWithTheFloatingPointSolutionOnSlipperyFrozenLakeTo1em12) {
  auto m = Lake(true);
  const auto& lake = dynamic_cast<const TabularModel&>(*m);
  const SuccessorTable t = BuildSuccessors(lake, {});
  SolverOptions so;
  so.tol = 1e-15;
  Progress quiet(false);
  const FrSolution s = SolveRiskyBellman(t, lake.gamma(), so, quiet);
  const ExactResult ex = SolveExact(t, lake.gamma(), s.policy);
  double diff = 0;
  for (std::int64_t i = 0; i < t.num_nodes(); ++i)
    diff = std::max(diff, std::abs(s.F[i] - ex.F[i]));
  EXPECT_LE(diff, 1e-12);
  EXPECT_LE(diff, s.summary.bound + RoundingEpsilon(t.stencil_size()) / (1 - lake.gamma()));
}

