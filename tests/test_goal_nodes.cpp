// SuccessorOptions::goal_nodes_continue against closed forms. A point drifting right at 5 m/s
// (0.1 m per step of 0.02 s) on [-1, 1] towards a goal [-0.01, 0.01] narrower than a cell
// (h = 2/66 m): a start x < 0 reaches it iff some x + 0.1 k lies in the goal, i.e. iff x is
// within 0.01 of a multiple of 0.1; every other start drifts out of the box (a violation).
// With a terminal goal node (F = 1 at x = 0) the interpolation credits starts whose path only
// passes beside the node; with continuing goal nodes (the node holds the value of going on)
// it does not. And ACC, whose goal spans several cells, is nearly the same either way and
// still agrees with its exact braking condition.
#include <gtest/gtest.h>

#include <cmath>
#include <memory>
#include <string>

#include "acc_coarse_run.h"
#include "common/progress.h"
#include "file_model_util.h"
#include "dynamics/successors.h"
#include "models/file_model.h"
#include "regions/regions.h"
#include "solve/solver.h"
#include "verify/acc_exact.h"

namespace frdp {
namespace {

const std::string kDrift = DriftText(-1, 1, -0.01, 0.01);

struct Drift {
  std::shared_ptr<const models::ModelFile> file = models::ParseModelFile(kDrift, "drift.toml");
  std::unique_ptr<Model> model = file->entry().make(file->entry().defaults());
  const ContinuousModel& m = dynamic_cast<const ContinuousModel&>(*model);
  Grid grid{{{"x", "m", -1, 1, 67}}};
  FrSolution Solve(bool continuing) const {
    Progress quiet(false);
    SuccessorOptions o;
    o.goal_nodes_continue = continuing;
    return SolveRiskyBellman(BuildSuccessors(m, grid, o, quiet), m.gamma(), {}, quiet);
  }
};

bool ExactlyFr(double x) {  // x < 0, moving right by 0.1 per step
  const double k = std::round(-x / 0.1);
  return k >= 1 && std::abs(x + 0.1 * k) <= 0.01 + 1e-12;
}

TEST(GoalNodes, ContinuingGoalNodesCreditNoNearMissOfAGoalNarrowerThanACell) {
  const Drift d;
  const FrSolution terminal = d.Solve(false), continuing = d.Solve(true);
  const double bound = std::max(terminal.summary.bound, continuing.summary.bound);
  int exact = 0, over_terminal = 0, over_continuing = 0, left = 0;
  for (int i = 0; i < d.grid.size(); ++i) {
    // The only difference is the goal node's value: the value of continuing (< 1) instead
    // of 1. The operator is monotone, so the continuing F lies below the terminal one.
    EXPECT_LE(continuing.F[i], terminal.F[i] + 2 * bound) << i;
    const double x = d.grid.axis(0).node(i);
    if (x >= -0.01) continue;  // the goal and the nodes right of it: nothing to reach
    ++left;
    const bool fr = ExactlyFr(x);
    exact += fr;
    over_terminal += terminal.F[i] > bound && !fr;
    over_continuing += continuing.F[i] > bound && !fr;
  }
  ASSERT_EQ(left, 33);
  // Nodes -k h (h = 2/66) whose path x + 0.1 k meets [-0.01, 0.01]: 7 of the 33.
  EXPECT_EQ(exact, 7);
  // Claims where the path misses the goal: with a terminal goal node, also the ones whose
  // successor falls beside the node at x = 0 (x = -0.485, -0.212); the rest come from
  // interpolating beside the FR node at -0.091, the same in both.
  EXPECT_EQ(over_terminal, 4);
  EXPECT_EQ(over_continuing, 2);
  // The node at x = 0 lies in the goal: F = 1 there when terminal, the value of drifting on
  // when continuing (out of the box after 10 steps, mixed with its neighbours' values).
  const int zero = 33;
  ASSERT_NEAR(d.grid.axis(0).node(zero), 0.0, 1e-12);
  EXPECT_EQ(terminal.F[zero], 1.0);
  EXPECT_LT(continuing.F[zero], 0.0);
}

TEST(GoalNodes, OnAccWhoseGoalSpansCellsBothAgreeWithTheExactBrakingCondition) {
  const AccCoarseRun run;
  Progress quiet(false);
  SuccessorOptions o;
  o.goal_nodes_continue = true;
  const SuccessorTable t = BuildSuccessors(run.acc, run.grid, o, quiet);
  const FrSolution c = SolveRiskyBellman(t, run.acc.gamma(), {}, quiet);
  verify::AccParams p;
  std::int64_t differ = 0, fr_infeasible = 0, goal_nodes = 0;
  double x[2];
  for (std::int64_t i = 0; i < run.grid.size(); ++i) {
    run.grid.Point(i, x);
    const bool in_goal = run.acc.InGoal(x, nullptr) && !run.acc.Violates(x, nullptr);
    goal_nodes += in_goal;
    const bool a = Classify(run.solution.F[i], run.solution.summary.bound) == RegionLabel::kFr;
    const bool b = Classify(c.F[i], c.summary.bound) == RegionLabel::kFr;
    differ += a != b;
    if (b && !in_goal && !verify::AccFeasibleDiscrete(x[0], x[1], p)) ++fr_infeasible;
    if (in_goal) {
      EXPECT_LT(c.F[i], 1.0);  // the value of continuing, not the terminal 1
    }
  }
  EXPECT_GT(goal_nodes, 4);
  EXPECT_EQ(fr_infeasible, 0) << "continuing goal nodes claimed exactly infeasible states";
  EXPECT_LT(differ, run.grid.size() / 100) << differ << " nodes change region";
}

}  // namespace
}  // namespace frdp
