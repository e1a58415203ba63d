// The witness search of frdp verify against ACC's exact discrete-time answer
// (verify/acc_exact.h): it finds witnesses from states that are exactly FR but that the
// coarse grid calls infeasible, never from states that are exactly infeasible, and every
// witness it reports replays.
#include <gtest/gtest.h>

#include <cmath>
#include <cstdio>
#include <random>
#include <string>

#include "acc_coarse_run.h"
#include "common/progress.h"
#include "dynamics/successors.h"
#include "model/grid_spec.h"
#include "models/file_model.h"
#include "model/registry.h"
#include "solve/solver.h"
#include "verify/acc_exact.h"
#include "verify/check_parts.h"
#include "verify/run_verify.h"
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

// The default search from 20 states that are exactly FR (discrete braking margin >= 0.02 m)
// but that acc-coarse claims infeasible.
const WitnessSearch& DefaultSearchOfExactlyFeasible() {
  static const WitnessSearch s = SearchWitnesses(
      Fixture().acc, Fixture().grid, Fixture().solution.F,
      Fixture().ClaimedInfeasible(true, 0.02, 20), {});
  return s;
}

TEST(WitnessSearch, FindsWitnessesWhereTheCoarseGridWronglyClaimsInfeasible) {
  const AccCoarse& f = Fixture();
  const auto starts = f.ClaimedInfeasible(true, 0.02, 20);
  ASSERT_EQ(starts.size(), 20u) << "acc-coarse should misclassify states near the boundary";
  const WitnessSearch& s = DefaultSearchOfExactlyFeasible();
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

TEST(WitnessSearch, TheLooseSearchFindsThePlantedWitnessesOfTheStrictOne) {
  // acc's flow (ds' = dv, dv' = -u) is a quadratic in t, which ERKStep's 4th-order table
  // integrates exactly at any tolerance: searching at 1e-6 and at the run's 1e-10 must find
  // a witness from the same exactly-FR starts, and each must replay at 1e-12.
  const AccCoarse& f = Fixture();
  const auto starts = f.ClaimedInfeasible(true, 0.02, 20);
  WitnessOptions strict;
  strict.search_rtol = 0;
  const WitnessSearch& loose = DefaultSearchOfExactlyFeasible();
  const WitnessSearch exact = SearchWitnesses(f.acc, f.grid, f.solution.F, starts, strict);
  EXPECT_EQ(loose.found, static_cast<std::int64_t>(starts.size()));
  EXPECT_EQ(exact.found, static_cast<std::int64_t>(starts.size()));
  EXPECT_EQ(loose.searched_again, 0);
  IntegratorOptions tight;
  tight.rtol = 1e-12;
  tight.atol = 1e-14;
  for (const Witness& w : loose.witnesses)
    EXPECT_TRUE(ReplayWitness(f.acc, f.grid, w.x0.data(), w.actions, tight));
  WitnessOptions o;
  o.integrator.rtol = 1e-4;  // a run looser than the search's own tolerance: kept
  EXPECT_EQ(o.SearchIntegrator().rtol, 1e-4);
  EXPECT_EQ(WitnessOptions{}.SearchIntegrator().rtol, 1e-6);
  EXPECT_EQ(WitnessOptions{}.SearchIntegrator().atol, 1e-8);
}

TEST(WitnessSearch, WithoutRevisitsTheBeamStillFindsThePlantedWitnesses) {
  // The closed set of cells (a successor may not re-enter a cell an earlier beam held)
  // against the search that may: both find all 20 exactly-FR starts of acc-coarse, and the
  // closed set spends no more integrations on the exactly infeasible ones.
  const AccCoarse& f = Fixture();
  const auto feasible = f.ClaimedInfeasible(true, 0.02, 20);
  const auto infeasible = f.ClaimedInfeasible(false, 0.0, 30);
  WitnessOptions open;
  open.revisit = true;
  EXPECT_EQ(DefaultSearchOfExactlyFeasible().found, 20);
  EXPECT_EQ(SearchWitnesses(f.acc, f.grid, f.solution.F, feasible, open).found, 20);
  WitnessOptions closed_budget, open_budget = open;
  closed_budget.budget = open_budget.budget = 20000;
  const WitnessSearch closed =
      SearchWitnesses(f.acc, f.grid, f.solution.F, infeasible, closed_budget);
  const WitnessSearch reopen =
      SearchWitnesses(f.acc, f.grid, f.solution.F, infeasible, open_budget);
  EXPECT_EQ(closed.found, 0);
  EXPECT_EQ(reopen.found, 0);
  EXPECT_LE(closed.integrations, reopen.integrations);
}

// A harmonic oscillator p' = q, q' = -p with one action and dt = 1 from (1, 0): the exact
// orbit is the unit circle, (cos k, -sin k) after k steps. At a tolerance of 1e3 ERKStep's
// state after one step lies off the circle by ~3e-4; a goal box of half-width 1e-4 around
// that state excludes the circle. The loose search proposes the one-step "witness", the
// replay at 1e-12 refuses it, and the search at the run's tolerances (which cannot find one:
// the true orbit never meets the box) decides.
std::string OscillatorText(double p, double q, double half) {
  char goal[200];
  std::snprintf(goal, sizeof goal, "inside_box = { p = [%.12f, %.12f], q = [%.12f, %.12f] }",
                p - half, p + half, q - half, q + half);
  return std::string(R"(name = "oscillator"
dt = 1.0
gamma = 0.9
[[state]]
name = "p"
lo = -2.0
hi = 2.0
[[state]]
name = "q"
lo = -2.0
hi = 2.0
[[action]]
name = "u"
values = [0]
[dynamics]
p = "q"
q = "-p"
[[goal]]
)") + goal + "\n";
}

TEST(WitnessSearch, AProposalOfTheLooseSearchCountsOnlyIfTheStrictReplayConfirmsIt) {
  WitnessOptions o;
  o.horizon = 20;
  o.search_rtol = 1e3;
  o.revisit = true;  // one action: the orbit re-enters its cells
  const std::vector<std::vector<double>> starts = {{1.0, 0.0}};
  double loose[2];
  {
    const auto file = models::ParseModelFile(OscillatorText(0, 0, 0.1), "oscillator.toml");
    const auto model = file->entry().make(file->entry().defaults());
    FlowIntegrator flow(dynamic_cast<const ContinuousModel&>(*model), o.SearchIntegrator());
    const double u = 0;
    flow.Step(starts[0].data(), &u, 1.0, loose);
  }
  const double off_circle = 1 - std::hypot(loose[0], loose[1]);
  ASSERT_GT(off_circle, 2e-4) << "the loose step should miss the unit circle";
  const auto file = models::ParseModelFile(OscillatorText(loose[0], loose[1], 1e-4), "osc.toml");
  const auto model = file->entry().make(file->entry().defaults());
  const auto& m = dynamic_cast<const ContinuousModel&>(*model);
  ASSERT_TRUE(m.InGoal(loose, nullptr));
  const Grid grid({{"p", "", -2, 2, 9}, {"q", "", -2, 2, 9}});
  const std::vector<double> F(grid.size(), 0.0);
  const WitnessSearch s = SearchWitnesses(m, grid, F, starts, o);
  EXPECT_EQ(s.searched_again, 1);
  EXPECT_EQ(s.found, 0);
  EXPECT_FALSE(s.witnesses[0].found);
  EXPECT_EQ(s.witnesses[0].end, SearchEnd::kHorizon);  // the strict search's end
  EXPECT_EQ(s.witnesses[0].steps, 20);
  o.search_rtol = 0;
  const WitnessSearch strict = SearchWitnesses(m, grid, F, starts, o);
  EXPECT_EQ(strict.searched_again, 0);
  EXPECT_EQ(strict.found, 0);
}

// verify's witness_fr: the FR claim is existential, so a claimed-FR sample that frdp's own
// closed loop fails is searched from, and a replayed witness confirms it. Planted: the
// stored policy replaced by full throttle towards the wall everywhere, followed as a table.
// The simulation then takes almost no claimed-FR sample to the goal (simulation_fr is
// reported, "info", not a gate); the search must confirm every sample the closed form calls
// FR with a margin, and none it calls infeasible.
TEST(WitnessSearch, ConfirmsClaimedFrSamplesThePolicyFailsAndOnlyExactlyFeasibleOnes) {
  const AccCoarse& f = Fixture();
  VerifyInputs in;
  in.model = &f.acc;
  in.grid = &f.grid;
  in.F.assign(f.solution.F.begin(), f.solution.F.begin() + f.grid.size());
  in.policy.assign(f.grid.size(), f.acc.num_actions() - 1);
  VerifyOptions opt;
  opt.simulation.samples = 40;
  opt.simulation.policy = ControllerKind::kTable;
  opt.simulation.worst = 1000;  // list every witness
  Report rep;
  nlohmann::json summary;
  parts::VerifySimulation(in, opt, in.F, f.solution.summary.bound, rep, summary);
  const Check *sim = nullptr, *wit = nullptr, *by_level = nullptr;
  for (const Check& c : rep.checks) {
    if (c.name == "simulation_fr") sim = &c;
    if (c.name == "witness_fr") wit = &c;
    if (c.name == "witness_fr_by_level") by_level = &c;
  }
  ASSERT_TRUE(sim && wit && by_level);
  EXPECT_EQ(by_level->status, "info");
  EXPECT_EQ(sim->status, "info");
  const nlohmann::json& d = wit->details;
  const std::int64_t n = d["samples"], by_sim = d["by_simulation"], by_search = d["by_search"];
  ASSERT_EQ(n, 40);
  EXPECT_LT(by_sim, n / 4) << "full throttle should crash from most claimed-FR states";
  EXPECT_EQ(static_cast<std::int64_t>(d["starts"]), n - by_sim);
  AccParams p;
  std::int64_t exact = 0;
  for (const auto& w : d["witnesses"]) {
    const double ds = w["x0"]["ds"], dv = w["x0"]["dv"];
    EXPECT_TRUE(AccFeasibleDiscrete(ds, dv, p)) << "a witness from an exactly infeasible state";
    const std::vector<double> x0 = {ds, dv};
    EXPECT_TRUE(ReplayWitness(f.acc, f.grid, x0.data(), w["actions"].get<std::vector<int>>(), {}));
    ++exact;
  }
  EXPECT_EQ(exact, by_search);
  // acc-coarse's claimed FR is the exact region up to a band of a few cells: nearly all of
  // it is exactly FR, and the search finds those.
  EXPECT_GE(by_sim + by_search, n * 95 / 100) << d.dump();
  EXPECT_EQ(wit->status, (by_sim + by_search) >= 0.99 * n ? "pass" : "fail");
  // By level: within the samples and the confirmations, fewer samples at higher levels.
  std::int64_t previous = n;
  for (const auto& l : by_level->details["levels"]) {
    const std::int64_t at = l["samples"], ok = l["confirmed"],
                       in_time = l["confirmed_within_steps"];
    EXPECT_LE(at, previous);
    EXPECT_LE(ok, at);
    EXPECT_LE(in_time, ok);
    EXPECT_GE(ok, at - (n - by_sim - by_search));  // the unconfirmed are the witness_fr's
    previous = at;
  }
}

// Where verify's counterexamples lie: 8 claimed-FR runs with x = 0..7 and F = 1 - x/10,
// the two at x = 6, 7 violating, split into quartiles of two runs each along x (and along F,
// where they are the first quartile).
TEST(ClaimedFrCounterexamples, AreCountedPerQuartileOfEachAxisAndOfTheClaimedF) {
  ClassResult c;
  for (int i = 0; i < 8; ++i) {
    Trajectory t;
    t.x0 = {double(7 - i), 0.5};  // out of order: the bins sort by value
    t.x_end = t.x0;
    t.claimed_F = 1 - t.x0[0] / 10;
    t.outcome = t.x0[0] >= 6 ? Outcome::kViolation : Outcome::kGoal;
    c.runs.push_back(t);
  }
  const nlohmann::json j = c.ToJson({"x", "y"}, 10, true);
  EXPECT_EQ(j["counterexamples_total"], 2);
  const auto& x = j["counterexamples_by_quartile"]["x"];
  ASSERT_EQ(x.size(), 4u);
  for (int q = 0; q < 4; ++q) {
    EXPECT_EQ(x[q]["samples"], 2);
    EXPECT_EQ(x[q]["from"], 2.0 * q);
    EXPECT_EQ(x[q]["to"], 2.0 * q + 1);
    EXPECT_EQ(x[q]["counterexamples"], q == 3 ? 2 : 0);
  }
  EXPECT_EQ(x[3]["fraction"], 1.0);
  const auto& F = j["counterexamples_by_quartile"]["claimed_F"];
  EXPECT_EQ(F[0]["counterexamples"], 2);
  EXPECT_NEAR(F[0]["to"].get<double>(), 0.4, 1e-15);
  std::int64_t on_y = 0;  // y is constant: the ties keep every sample in some bin
  for (const auto& b : j["counterexamples_by_quartile"]["y"]) on_y += b["counterexamples"].get<int>();
  EXPECT_EQ(on_y, 2);
}

// The FR claims by level, counted by hand: six claimed-FR runs (claimed F, outcome, steps),
// the witness search's results for the two the policy failed, in their order, and ACC's
// levels 0.1, 0.2, 0.3 (γ = 0.99) with 0.25, 0.5, 0.75.
TEST(ClaimedFrByLevel, CountsTheConfirmedClaimsAndThoseWithinTheLevelsSteps) {
  const AccCoarse& f = Fixture();
  ClassResult c;
  const struct {
    double F;
    Outcome outcome;
    int steps;
  } runs[] = {{0.9, Outcome::kGoal, 5},       {0.8, Outcome::kGoal, 40},
              {0.6, Outcome::kViolation, 12}, {0.4, Outcome::kGoal, 50},
              {0.15, Outcome::kViolation, 9}, {0.05, Outcome::kGoal, 300}};
  for (const auto& r : runs) {
    Trajectory t;
    t.x0 = t.x_end = {0.0, 0.0};
    t.claimed_F = r.F;
    t.outcome = r.outcome;
    t.steps = r.steps;
    c.runs.push_back(t);
  }
  WitnessSearch ws;
  ws.witnesses.resize(2);
  ws.witnesses[0].found = true;  // from the F = 0.6 run: 30 steps to the goal
  ws.witnesses[0].actions.assign(30, 0);
  ws.witnesses[1].found = false;  // from the F = 0.15 run
  const nlohmann::json levels = parts::FrClaimsByLevel(f.acc, c, ws);
  const double level[] = {0.1, 0.2, 0.25, 0.3, 0.5, 0.75};
  const int samples[] = {5, 4, 4, 4, 3, 2}, confirmed[] = {4, 4, 4, 4, 3, 2},
            within[] = {4, 4, 4, 4, 3, 1};  // F >= 0.75: 28 steps, the 40-step run is not
  ASSERT_EQ(levels.size(), 6u) << levels.dump();
  for (int k = 0; k < 6; ++k) {
    EXPECT_EQ(levels[k]["level"].get<double>(), level[k]);
    EXPECT_EQ(levels[k]["steps"].get<int>(),
              static_cast<int>(std::floor(std::log(level[k]) / std::log(0.99))));
    EXPECT_EQ(levels[k]["samples"], samples[k]) << k;
    EXPECT_EQ(levels[k]["confirmed"], confirmed[k]) << k;
    EXPECT_EQ(levels[k]["confirmed_within_steps"], within[k]) << k;
  }
  EXPECT_EQ(levels[5]["steps"], 28);
  const Interval w = WilsonInterval(1, 2);
  EXPECT_EQ(levels[5]["within_steps_wilson95"][0].get<double>(), w.lo);
  EXPECT_EQ(levels[5]["within_steps_wilson95"][1].get<double>(), w.hi);
}

TEST(WitnessSearch, RefusesInvalidOptionsNamingThem) {
  WitnessOptions o;
  o.beam = 0;
  EXPECT_EQ(o.Invalid(), "witness beam must be >= 1, got 0");
  o = {};
  o.explore = 1.5;
  EXPECT_EQ(o.Invalid(), "witness exploration share must be in [0, 1], got 1.5");
  o = {};
  o.search_rtol = -1;
  EXPECT_EQ(o.Invalid(), "witness search tolerance must be 0 or a finite number > 0, got -1");
}

}  // namespace
}  // namespace frdp::verify
