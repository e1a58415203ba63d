// The witness search of frdp verify against ACC's exact discrete-time answer
// (verify/acc_exact.h): it finds witnesses from states that are exactly FR but that the
// coarse grid calls infeasible, never from states that are exactly infeasible, and every
// witness it reports replays.
#include <gtest/gtest.h>

#include <random>

#include "acc_coarse_run.h"
#include "common/progress.h"
#include "dynamics/successors.h"
#include "model/grid_spec.h"
#include "model/registry.h"
#include "solve/solver.h"
#include "verify/acc_exact.h"
#include "verify/witness.h"

namespace frdp::verify {
namespace {

struct AccCoarse : AccCoarseRun {
  // Seeded uniform states that the grid claims infeasible and the closed form classifies
  // as `exactly_feasible` (with a margin of `margin` metres from the braking boundary).
  std::vector<std::vector<double>> ClaimedInfeasible(bool exactly_feasible, double margin,
                                                     int count) const {
    AccParams p;
    std::mt19937_64 rng(5);
    std::uniform_real_distribution<double> ds(-10, 10), dv(-5, 5);
    std::vector<std::vector<double>> out;
    for (int draws = 0; static_cast<int>(out.size()) < count && draws < 10000000; ++draws) {
      std::vector<double> x = {ds(rng), dv(rng)};
      if (acc.Violates(x.data(), nullptr) || acc.InGoal(x.data(), nullptr)) continue;
      if (grid.Interpolate(x.data(), solution.F.data()) >= -solution.summary.bound) continue;
      const double m = AccBrakingMargin(x[0], x[1], p);
      const bool feasible = AccFeasibleDiscrete(x[0], x[1], p);
      if (feasible != exactly_feasible || std::abs(m) < margin) continue;
      if (exactly_feasible && m < margin) continue;
      out.push_back(x);
    }
    return out;
  }
};

const AccCoarse& Fixture() {
  static const AccCoarse f;
  return f;
}

TEST(WitnessSearch, FindsWitnessesWhereTheCoarseGridWronglyClaimsInfeasible) {
  const AccCoarse& f = Fixture();
  const auto starts = f.ClaimedInfeasible(true, 0.02, 20);
  ASSERT_EQ(starts.size(), 20u) << "acc-coarse should misclassify states near the boundary";
  const WitnessSearch s = SearchWitnesses(f.acc, f.grid, f.solution.F, starts, {});
  EXPECT_EQ(s.found, static_cast<std::int64_t>(starts.size()))
      << "exactly FR states (discrete braking margin >= 0.02 m) without a witness";
  AccParams p;
  for (const Witness& w : s.witnesses) {
    if (!w.found) continue;
    std::vector<double> end;
    ASSERT_TRUE(ReplayWitness(f.acc, f.grid, w.x0.data(), w.actions, {}, &end));
    EXPECT_TRUE(f.acc.InGoal(end.data(), nullptr));
    // No sequence reaches the goal faster than the exact minimum step count.
    EXPECT_GE(static_cast<int>(w.actions.size()), AccMinSteps(w.x0[0], w.x0[1], p, 2000));
  }
}

TEST(WitnessSearch, NeverFindsOneFromAnExactlyInfeasibleState) {
  const AccCoarse& f = Fixture();
  const auto starts = f.ClaimedInfeasible(false, 0.0, 60);
  ASSERT_EQ(starts.size(), 60u);
  WitnessOptions o;
  o.budget = 20000;
  const WitnessSearch s = SearchWitnesses(f.acc, f.grid, f.solution.F, starts, o);
  EXPECT_EQ(s.found, 0);
  EXPECT_GT(s.integrations, 0);
}

TEST(WitnessSearch, ReplayRefusesSequencesThatDoNotEndInTheGoal) {
  const AccCoarse& f = Fixture();
  const auto starts = f.ClaimedInfeasible(true, 0.05, 1);
  ASSERT_EQ(starts.size(), 1u);
  const WitnessSearch s = SearchWitnesses(f.acc, f.grid, f.solution.F, starts, {});
  ASSERT_EQ(s.found, 1);
  std::vector<int> a = s.witnesses[0].actions;
  ASSERT_TRUE(ReplayWitness(f.acc, f.grid, starts[0].data(), a, {}));
  a.pop_back();  // one step short of the goal
  EXPECT_FALSE(ReplayWitness(f.acc, f.grid, starts[0].data(), a, {}));
  a = s.witnesses[0].actions;
  a.push_back(0);  // past the goal: the first arrival ends a witness
  EXPECT_FALSE(ReplayWitness(f.acc, f.grid, starts[0].data(), a, {}));
  a = s.witnesses[0].actions;
  a.assign(a.size(), f.acc.num_actions() - 1);  // full throttle towards the wall
  EXPECT_FALSE(ReplayWitness(f.acc, f.grid, starts[0].data(), a, {}));
}

TEST(WitnessSearch, RefusesInvalidOptionsNamingThem) {
  WitnessOptions o;
  o.beam = 0;
  EXPECT_EQ(o.Invalid(), "witness beam must be >= 1, got 0");
  o = {};
  o.explore = 1.5;
  EXPECT_EQ(o.Invalid(), "witness exploration share must be in [0, 1], got 1.5");
}

}  // namespace
}  // namespace frdp::verify
