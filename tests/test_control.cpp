// The controller from a run (control/controller.h): the lookahead agrees with the solver's
// policy at nodes up to ties, and its closed loop follows ACC's closed-form flow.
#include <gtest/gtest.h>

#include <cmath>
#include <cstdio>
#include <vector>

#include "acc_coarse_run.h"
#include "control/controller.h"
#include "dynamics/successors.h"
#include "model/grid_spec.h"
#include "model/registry.h"
#include "solve/solver.h"

namespace frdp::control {
namespace {

using AccCoarse = AccCoarseRun;

TEST(Controller, LookaheadEqualsThePolicyAtNodesUpToTies) {
  AccCoarse run;
  Controller c(run.acc, run.grid, run.solution.F.data(), run.solution.policy.data(),
               ControllerKind::kLookahead, {});
  const int A = run.acc.num_actions();
  std::vector<double> x(2), next(2), q(A);
  std::int64_t nodes = 0, equal = 0, ties = 0, different = 0;
  for (std::int64_t i = 0; i < run.grid.size(); ++i) {
    const int p = run.solution.policy[i];
    if (p < 0) continue;  // terminal node: no action
    ++nodes;
    run.grid.Point(i, x.data());
    const ControlStep s = c.Act(x.data(), next.data());
    if (s.action == p) {
      ++equal;
      continue;
    }
    // A tie: the stored action's lookahead value equals the best one up to the solver's
    // rounding (its successors come from the table, the controller's from a fresh flow).
    c.ActionValues(x.data(), q.data());
    if (std::abs(q[p] - s.value) <= 1e-9) {
      ++ties;
    } else {
      ++different;
      ADD_FAILURE() << "node " << i << " (" << x[0] << ", " << x[1] << "): lookahead " << s.action
                    << " (" << s.value << "), policy " << p << " (" << q[p] << ")";
    }
  }
  std::printf("lookahead vs policy.npy on acc-coarse: %lld free nodes, %lld equal, %lld ties\n",
              static_cast<long long>(nodes), static_cast<long long>(equal),
              static_cast<long long>(ties));
  RecordProperty("nodes", static_cast<int>(nodes));
  RecordProperty("ties", static_cast<int>(ties));
  EXPECT_EQ(different, 0);
  EXPECT_GT(equal, nodes / 2);
}

TEST(Controller, TableControllerPlaysThePolicyOfTheNearestNode) {
  AccCoarse run;
  Controller c(run.acc, run.grid, run.solution.F.data(), run.solution.policy.data(),
               ControllerKind::kTable, {});
  std::vector<double> x(2), next(2);
  for (std::int64_t i = 0; i < run.grid.size(); i += 7) {
    run.grid.Point(i, x.data());
    EXPECT_EQ(NearestNode(run.grid, x.data()), i);
    x[0] += 0.3 * run.grid.axis(0).spacing();  // still nearest to node i
    EXPECT_EQ(c.Act(x.data(), next.data()).action, std::max(0, run.solution.policy[i]));
  }
  EXPECT_EQ(c.integrations(), (run.grid.size() + 6) / 7);
}

TEST(Controller, ClosedLoopFollowsAccClosedFormFlow) {
  // ACC: Δs' = Δs + Δv dt - u dt²/2, Δv' = Δv - u dt for the held action u.
  AccCoarse run;
  const double dt = run.acc.dt();
  for (const ControllerKind kind : {ControllerKind::kLookahead, ControllerKind::kTable}) {
    Controller c(run.acc, run.grid, run.solution.F.data(), run.solution.policy.data(), kind, {});
    for (const double ds0 : {-6.0, 2.0, 7.5}) {
      std::vector<double> x = {ds0, 0.0}, next(2);
      double ds = ds0, dv = 0;
      int steps = 0;
      for (; steps < 2000; ++steps) {
        const ControlStep s = c.Act(x.data(), next.data());
        const double u = run.acc.actions()[s.action][0];
        ds += dv * dt - u * dt * dt / 2;
        dv -= u * dt;
        EXPECT_NEAR(next[0], ds, 1e-8 * (1 + std::abs(ds))) << ToString(kind) << " step " << steps;
        EXPECT_NEAR(next[1], dv, 1e-8 * (1 + std::abs(dv))) << ToString(kind) << " step " << steps;
        x = next;
        if (s.terminal != kNotTerminal) break;
      }
      if (kind == ControllerKind::kLookahead) {
        EXPECT_LT(steps, 2000) << "from Δs = " << ds0 << " (claimed FR) the goal is reached";
      }
    }
  }
}

}  // namespace
}  // namespace frdp::control
