// Held actions (IntegratorOptions::samples, `frdp solve --hold K`): a step holds its action
// over K samples of the model's dt, with the box, the constraints and the goal checked at
// every sample in order, and dt, gamma become K dt, gamma^K.
//
// Against a closed form: a point drifting right at 5 m/s (0.1 m per sample of 0.02 s) on a
// grid of spacing 0.05 whose held successors land on nodes (0.1 K is a whole number of
// cells), so the grid is exact: a node reaches the goal [0.015, 0.035] (around its node
// 0.025) at the first sample j with x + 0.1 j in it, or leaves the box at the first j with
// x + 0.1 j > 1.025, and F = ±(gamma^K)^ceil(j / K). A sample inside a held step decides as
// a step's end does, so the goal is reached and the box left between held steps' ends.
//
// Against the model's own single steps: a held policy is a policy of the model, so a held
// closed loop on ACC, its actions each repeated K times, replays on ACC with dt and reaches
// the goal; and the table classifies each pair as the controller does at every sample.
#include <gtest/gtest.h>

#include <cmath>
#include <filesystem>
#include <fstream>
#include <iomanip>
#include <map>
#include <memory>
#include <nlohmann/json.hpp>
#include <sstream>
#include <string>

#include "cli_util.h"
#include "common/progress.h"
#include "file_model_util.h"
#include "control/controller.h"
#include "dynamics/successors.h"
#include "model/grid_spec.h"
#include "model/registry.h"
#include "models/file_model.h"
#include "regions/regions.h"
#include "solve/solver.h"
#include "verify/witness.h"

namespace frdp {
namespace {

namespace fs = std::filesystem;
using test_util::CliTest;
using test_util::Frdp;

const std::string kDrift = DriftText(-1.025, 1.025, 0.015, 0.035);

std::string Digits(double v) {
  std::ostringstream s;
  s << std::setprecision(17) << v;
  return s.str();
}

// `defaults` with dt := K dt and gamma := gamma^K, as --hold K makes them.
ParamSet Held(ParamSet p, int K) {
  p.Set("dt", Digits(p.Double("dt") * K));
  p.Set("gamma", Digits(std::pow(p.Double("gamma"), K)));
  return p;
}

// F of node x by the closed form above; NaN where the path meets the face x = 1.025 at a
// sample (in or out of the box by rounding).
double DriftClosedForm(double x, int K) {
  if (x >= 0.015 && x <= 0.035) return 1.0;  // a goal node (terminal)
  for (int j = 1;; ++j) {
    const double y = x + 0.1 * j;
    const double level = std::pow(std::pow(0.99, K), std::ceil(double(j) / K));
    if (std::abs(y - 1.025) < 1e-9) return std::nan("");
    if (y > 1.025) return -level;
    if (y >= 0.015 && y <= 0.035) return level;
  }
}

TEST(HeldActions, ADriftPastAGoalMatchesItsClosedFormForEveryHoldAndStorage) {
  const auto file = models::ParseModelFile(kDrift, "drift.toml");
  const Grid grid{{{"x", "m", -1.025, 1.025, 42}}};
  ASSERT_NEAR(grid.axis(0).spacing(), 0.05, 1e-15);
  for (const int K : {1, 2, 3, 4}) {
    const auto model = file->entry().make(Held(file->entry().defaults(), K));
    const auto& m = dynamic_cast<const ContinuousModel&>(*model);
    ASSERT_NEAR(m.dt(), 0.02 * K, 1e-15);
    for (const TableStorage storage : {TableStorage::kInvariant, TableStorage::kExplicit}) {
      Progress quiet(false);
      SuccessorOptions o;
      o.storage = storage;
      o.integrator.samples = K;
      const SuccessorTable t = BuildSuccessors(m, grid, o, quiet);
      ASSERT_EQ(t.invariant(), storage == TableStorage::kInvariant);
      const FrSolution s = SolveRiskyBellman(t, m.gamma(), {}, quiet);
      int reach = 0, leave = 0;
      for (int i = 0; i < grid.size(); ++i) {
        const double x = grid.axis(0).node(i);
        const double exact = DriftClosedForm(x, K);
        if (std::isnan(exact)) continue;
        EXPECT_NEAR(s.F[i], exact, s.summary.bound + 1e-12)
            << "K " << K << ", node " << i << " (x = " << x << ")";
        reach += exact > 0 && exact < 1;
        leave += exact < 0;
      }
      // Nodes 0.025 - 0.1 k (k = 1..10) reach the goal; of the other 31 the nine at
      // 0.025 + 0.1 k (k = 1..9) meet the face at a sample, the 21 at -0.025 + 0.1 k
      // (k = -10..10) leave the box at 1.075 and the last node at once.
      EXPECT_EQ(reach, 10);
      EXPECT_EQ(leave, 22);
      // Pairs to the goal: the nodes 0.025 - 0.1 j whose held step meets it, j <= K.
      EXPECT_EQ(t.stats().pairs_to_goal, K) << "K " << K;
    }
  }
}

TEST(HeldActions, TheTableClassifiesEveryPairAsTheControllerDoesAtEverySample) {
  constexpr int K = 4;
  const auto model = MakeModel("quad-hover", Held(FindModel("quad-hover").defaults(), K));
  const auto& quad = dynamic_cast<const ContinuousModel&>(*model);
  // Around the goal (r = 0.032 m), finer than it, so that steps from outside reach it at
  // every sample: x, z in [-0.08, 0.08] (9 nodes), 3 nodes on each of the other axes.
  const Grid grid({{"x", "m", -0.08, 0.08, 9},
                   {"z", "m", -0.08, 0.08, 9},
                   {"xdot", "m/s", -1, 1, 3},
                   {"zdot", "m/s", -1, 1, 3},
                   {"theta", "rad", -0.1, 0.1, 3},
                   {"thetadot", "rad/s", -1, 1, 3}});
  Progress quiet(false);
  SuccessorOptions o;
  o.integrator.samples = K;
  o.rewards = false;
  const SuccessorTable t = BuildSuccessors(quad, grid, o, quiet);
  ASSERT_TRUE(t.invariant());
  const int n = grid.dim();
  FlowIntegrator flow(quad, o.integrator);
  const auto ws = quad.NewWorkspace();
  std::vector<double> scratch(K * n), out(n), x(n);
  std::int64_t pairs = 0, differ = 0, goal = 0, early_goal = 0, early_violation = 0;
  std::vector<std::int64_t> goal_at(K, 0);  // pairs reaching the goal at sample j
  for (std::int64_t i : t.free_nodes()) {
    grid.Point(i, x.data());
    for (int a = 0; a < quad.num_actions(); ++a) {
      control::Outcome end =
          control::StepBeforeItsEnd(quad, ws.get(), grid, flow, x.data(), quad.actions()[a].data(), K,
                               scratch.data(), out.data());
      const bool early = end != control::kNotTerminal;
      if (!early) end = control::SuccessorOutcome(quad, ws.get(), grid, out.data());
      const PairClass c = t.pair_class(i, a);
      const PairClass expect = end == control::Outcome::kGoal ? PairClass::kGoal
                               : end == control::kNotTerminal ? PairClass::kStencil
                                                              : PairClass::kViolation;
      ++pairs;
      differ += c != expect;
      goal += c == PairClass::kGoal;
      early_goal += early && end == control::Outcome::kGoal;
      early_violation += early && end != control::Outcome::kGoal;
      if (end == control::Outcome::kGoal)
        for (int j = 0; j < K; ++j)
          if (std::equal(out.begin(), out.end(), scratch.begin() + j * n)) ++goal_at[j];
    }
  }
  // The table shifts one integration per (sub-node, action) along x and z, the controller
  // integrates from the node itself: the same but for rounding at a set's face.
  EXPECT_GT(pairs, 50000);
  EXPECT_LE(differ, pairs / 100000) << differ << " of " << pairs << " pairs differ";
  // Held steps decide at samples before their end, both ways.
  for (int j = 0; j < K; ++j)
    EXPECT_GT(goal_at[j], 100) << "pairs reaching the goal at sample " << j + 1;
  EXPECT_EQ(goal_at[0] + goal_at[1] + goal_at[2], early_goal);
  EXPECT_EQ(early_goal + goal_at[K - 1], goal);
  EXPECT_GT(early_violation, 1000);
}

TEST(HeldActions, AHeldClosedLoopReplaysOnTheModelsOwnStepsAndReachesTheGoal) {
  constexpr int K = 4;
  const auto base_model = MakeModel("acc", FindModel("acc").defaults());
  const auto& base = dynamic_cast<const ContinuousModel&>(*base_model);
  const auto held_model = MakeModel("acc", Held(FindModel("acc").defaults(), K));
  const auto& held = dynamic_cast<const ContinuousModel&>(*held_model);
  const Grid grid = LoadGrid("acc-coarse", *held_model);
  Progress quiet(false);
  SuccessorOptions o;
  o.integrator.samples = K;
  o.rewards = false;
  const SuccessorTable t = BuildSuccessors(held, grid, o, quiet);
  const FrSolution s = SolveRiskyBellman(t, held.gamma(), {}, quiet);
  control::Controller c(held, grid, s.F.data(), nullptr, control::ControllerKind::kLookahead,
                        o.integrator);
  IntegratorOptions single;  // the model's own steps, goal and constraints at each
  int tried = 0, reached = 0, replayed = 0;
  double x0[2], x[2], next[2];
  for (std::int64_t i = 0; i < grid.size() && tried < 60; i += 211) {
    if (t.kind(i) != NodeKind::kFree || Classify(s.F[i], s.summary.bound) != RegionLabel::kFr)
      continue;
    ++tried;
    grid.Point(i, x0);
    std::copy(x0, x0 + 2, x);
    std::vector<int> actions;  // the held loop's actions, each repeated K times
    control::Outcome end = control::kNotTerminal;
    for (int step = 0; step < 500 && end == control::kNotTerminal; ++step) {
      const control::ControlStep cs = c.Act(x, next);
      for (int k = 0; k < K; ++k) actions.push_back(cs.action);
      end = cs.terminal;
      std::copy(next, next + 2, x);
    }
    if (end != control::Outcome::kGoal) continue;
    ++reached;
    // The held step that reached the goal may have reached it at an earlier sample: the
    // replay on single steps stops at the goal, so trim the sequence to where it arrives.
    std::vector<double> x_end;
    for (std::size_t len = actions.size() - K + 1; len <= actions.size(); ++len) {
      const std::vector<int> prefix(actions.begin(), actions.begin() + len);
      if (verify::ReplayWitness(base, grid, x0, prefix, single, &x_end)) {
        ++replayed;
        break;
      }
    }
  }
  EXPECT_GE(tried, 40);
  EXPECT_EQ(reached, tried) << "claimed-FR nodes whose held closed loop missed the goal";
  EXPECT_EQ(replayed, reached) << "held trajectories that are not trajectories of the model";
}

class HeldCli : public CliTest {};

TEST_F(HeldCli, HoldSetsDtAndGammaRecordsTheStepsAndVerifiesOnTheSameTable) {
  const std::string run = Out("acc-h3");
  const auto r = Frdp("solve acc --grid acc-coarse --hold 3 -q --no-figures -o " + run);
  ASSERT_EQ(r.code, 0) << r.output;
  nlohmann::json j = nlohmann::json::parse(std::ifstream(run + "/result.json"));
  EXPECT_DOUBLE_EQ(j["dt"].get<double>(), 0.1 * 3);
  EXPECT_NEAR(j["gamma"].get<double>(), std::pow(0.99, 3), 1e-15);
  EXPECT_EQ(j["integrator"]["hold"]["steps"], 3);
  EXPECT_NEAR(j["integrator"]["hold"]["sample_dt"].get<double>(), 0.1, 1e-15);
  // verify rebuilds the table from result.json: the recorded dt is not multiplied again
  // (the residual would not pass on another table), and ACC's single-step closed form is
  // not applied to held steps.
  const auto v = Frdp("verify " + run + " -q --samples 100");
  nlohmann::json vj = nlohmann::json::parse(std::ifstream(run + "/verify.json"));
  std::map<std::string, std::string> status;
  for (const auto& c : vj["checks"]) status[c["name"]] = c["status"];
  EXPECT_EQ(status["residual"], "pass") << v.output;
  EXPECT_EQ(status["bound"], "pass");
  EXPECT_EQ(status["acc_exact"], "not_applicable");
  // The closed loop and the witness search step as the table does (held, every sample
  // checked): ACC's claims hold on acc-coarse.
  EXPECT_EQ(status["witness_fr"], "pass");
  EXPECT_EQ(status["witness_infeasible"], "pass");
  // Held steps do not yet combine with the between-sample check, in verify as in solve.
  const auto refused = Frdp("verify " + run + " -q --no-simulate --between-samples true");
  EXPECT_EQ(refused.code, 2) << refused.output;
  EXPECT_NE(refused.output.find("between samples"), std::string::npos) << refused.output;
  for (const auto& c : vj["checks"])
    if (c["name"] == "witness_fr_by_level") {
      EXPECT_EQ(c["details"]["samples_per_step"], 3);
      EXPECT_NE(c["message"].get<std::string>().find("over 3 samples"), std::string::npos);
    }
}

TEST_F(HeldCli, HoldIsRefusedWhereItHasNoMeaningOrIsNotYetSupported) {
  ExpectRefused("solve acc --grid acc-coarse --hold 0", "--hold");
  ExpectRefused("solve frozen-lake --hold 2", "no time step");
  ExpectRefused("solve acc --grid acc-coarse --hold 2 --semantics sound", "--sound-hold");
  ExpectRefused("solve acc --grid acc-coarse --hold 2 --between-samples true", "between samples");
}

}  // namespace
}  // namespace frdp
