// FRPI (Alg. 2), V* (eq. 8), the baselines and the learners against closed forms, against
// the risky Bellman F* (eq. 9) and against the paper's properties (Theorem 5.5).
#include <gtest/gtest.h>

#include <algorithm>
#include <cmath>
#include <cstdlib>
#include <filesystem>
#include <fstream>
#include <limits>
#include <memory>
#include <ostream>
#include <string>
#include <vector>

#include "baselines/constraint_decay.h"
#include "baselines/discounted_hj.h"
#include "analysis/problem.h"
#include "frpi/feasible_reachable_bellman.h"
#include "frpi/frpi.h"
#include "io/npy.h"
#include "learn/learners.h"
#include "model/registry.h"

namespace frdp {
namespace {

// A deterministic chain of n free nodes 0..n-1 with two actions: 0 steps left, 1 steps
// right; stepping left of node 0 violates, stepping right of node n-1 reaches the goal.
// Reward r(x, u) = -1 per step. Closed forms (d = n - i steps to the goal):
//   F*(i) = γ^d,  V^π(i) = -(1 - γ^d)/(1 - γ) + γ^d v_goal under "always right".
SuccessorTable Chain(int n, bool right_steps_left = false) {
  const std::int32_t goal = n, violation = n + 1;  // the sinks
  std::vector<std::int32_t> idx(2 * n);
  for (int i = 0; i < n; ++i) {
    idx[2 * i] = i == 0 ? violation : i - 1;
    idx[2 * i + 1] = right_steps_left ? idx[2 * i] : i == n - 1 ? goal : i + 1;
  }
  return SuccessorTable::Explicit(std::vector<NodeKind>(n, NodeKind::kFree), 2, 1, std::move(idx),
                                  std::vector<double>(2 * n, 1.0),
                                  std::vector<double>(2 * n, -1.0));
}

FrpiOptions DirectOptions(double goal_value) {
  FrpiOptions o;
  o.evaluation = Evaluation::kDirect;
  o.goal_value = goal_value;
  return o;
}

TEST(CompareRegions, ListsTheNodesThatLeftTheFrRegion) {
  // A synthetic shrinking sequence: node 1 leaves the FR region, node 2 joins it.
  const std::vector<std::int8_t> before{1, 1, 0, -1}, after{1, 0, 1, -1};
  const RegionChange c = CompareRegions(before, after);
  EXPECT_TRUE(c.shrank());
  EXPECT_EQ(c.lost, 1);
  EXPECT_EQ(c.gained, 1);
  ASSERT_EQ(c.lost_nodes.size(), 1u);
  EXPECT_EQ(c.lost_nodes[0], 1);
  EXPECT_FALSE(CompareRegions(after, after).shrank());
}

TEST(CompareSets, CountsIouAndSymmetricDifferenceAgainstTheReference) {
  // A = {0, 1, 2}, B = {1, 2, 3, 4}: |A ∩ B| = 2, |A ∪ B| = 5, |A Δ B| = 3, |A \ B| = 1.
  const std::vector<bool> a{true, true, true, false, false, false},
      b{false, true, true, true, true, false};
  const SetComparison c = CompareSets(a, b);
  EXPECT_EQ(c.count, 3);
  EXPECT_EQ(c.reference_count, 4);
  EXPECT_EQ(c.SymmetricDifference(), 3);
  EXPECT_EQ(c.OutsideReference(), 1);
  EXPECT_EQ(c.MissedReference(), 2);
  EXPECT_DOUBLE_EQ(c.Iou(), 2.0 / 5.0);
  EXPECT_EQ(CompareSets({false, false}, {false, false}).Iou(), 1.0);  // both empty
}

// Observations at sweeps 3 (2 of 4 nodes wrong), 5 (right), 8 (1 wrong), 10, 12 (right):
// first within at 5, stays within from 10 (not 9: sweep 9 was never observed).
TEST(RegionTracker, StaysWithinFromTheFirstObservationAfterTheLastOneOutside) {
  RegionTracker tr({true, true, false, false}, 0.01);
  const std::vector<std::vector<bool>> seen = {{true, false, true, false},
                                               {true, true, false, false},
                                               {true, true, true, false},
                                               {true, true, false, false},
                                               {true, true, false, false}};
  const std::int64_t sweeps[] = {3, 5, 8, 10, 12};
  for (int k = 0; k < 5; ++k) tr.Observe(sweeps[k], [&](std::size_t i) { return seen[k][i]; });
  EXPECT_EQ(tr.first_within, 5);
  EXPECT_EQ(tr.SweepsToRegion(), 10);
  EXPECT_EQ(tr.final_size, 2);
  tr.Observe(13, [](std::size_t) { return true; });  // 2 of 2 wrong: outside again
  EXPECT_EQ(tr.SweepsToRegion(), -1);
}

TEST(Frpi, OnAChainReachesTheClosedFormsOfFAndV) {
  const int n = 12;
  const double gamma = 0.9, v_goal = 5;
  const SuccessorTable t = Chain(n);
  FrpiOptions o = DirectOptions(v_goal);
  o.initial_policy.assign(n, 0);  // always left: every node starts infeasible
  Progress quiet(false);
  const FrpiResult r = RunFrpi(t, gamma, o, quiet);
  ASSERT_EQ(r.termination, Termination::kConverged);
  // A direct solve's certified bound is the residual's; the closed forms hold within it
  // plus rounding in the closed form itself (a few ulps of the largest |V|).
  const double tolV = r.V_bound + 64 * std::numeric_limits<double>::epsilon() * 10;
  for (int i = 0; i < n; ++i) {
    const int d = n - i;
    EXPECT_EQ(r.policy[i], 1) << "node " << i;
    EXPECT_NEAR(r.F[i], std::pow(gamma, d), r.F_bound + 1e-15) << "node " << i;
    EXPECT_NEAR(r.V[i], -(1 - std::pow(gamma, d)) / (1 - gamma) + std::pow(gamma, d) * v_goal, tolV)
        << "node " << i;
  }
  for (std::size_t k = 1; k < r.trace.size(); ++k)
    EXPECT_FALSE(r.trace[k].change.shrank()) << "iteration " << k;
  EXPECT_EQ(r.trace.back().fr, n);
}

TEST(FeasibleReachableBellman, OnAChainEqualsTheClosedForm) {
  const int n = 8;
  const double gamma = 0.95, v_goal = 2;
  const SuccessorTable t = Chain(n);
  std::vector<double> F = t.InitialValues();
  for (int i = 0; i < n; ++i) F[i] = std::pow(gamma, n - i);
  SolverOptions so;
  SolveSummary s;
  const auto V = SolveFeasibleReachableBellman(t, gamma, F, 0, v_goal, 0, so, &s);
  ASSERT_EQ(s.termination, Termination::kConverged);
  for (int i = 0; i < n; ++i) {
    const double g = std::pow(gamma, n - i);
    EXPECT_NEAR(V[i], -(1 - g) / (1 - gamma) + g * v_goal, s.bound + 1e-12) << "node " << i;
  }
}

TEST(ConstraintDecay, OnAChainWithoutGoalIsGammaToTheStepsToViolation) {
  // Every action steps left (both actions of the chain point left), so G(i) = γ^{i+1}.
  const int n = 6;
  const double gamma = 0.9;
  const SuccessorTable t = Chain(n, /*right_steps_left=*/true);
  SolverOptions so;
  const FrSolution g = SolveConstraintDecay(t, gamma, so, nullptr);
  for (int i = 0; i < n; ++i) EXPECT_NEAR(g.F[i], std::pow(gamma, i + 1), g.summary.bound + 1e-15);
  // With the goal reachable, G = 0: violation can be avoided forever.
  const FrSolution g2 = SolveConstraintDecay(Chain(n), gamma, so, nullptr);
  for (int i = 0; i < n; ++i) EXPECT_NEAR(g2.F[i], 0.0, g2.summary.bound + 1e-15);
}

TEST(DiscountedHj, OnAChainWithoutGoalMatchesTheClosedForm) {
  // Forced left from node i with h = -1 on free nodes and h = +1 at the violation sink:
  // V_h(i) = (1-γ)(-1) + γ max{-1, V_h(i-1)} with V_h(-1) = 1, so V_h(i) = -1 + 2 γ^{i+1}.
  const int n = 6;
  const double gamma = 0.8;
  const SuccessorTable t = Chain(n, /*right_steps_left=*/true);
  std::vector<double> h(n, -1.0);
  SolverOptions so;
  const FrSolution v = SolveDiscountedHj(t, gamma, h, so);
  for (int i = 0; i < n; ++i)
    EXPECT_NEAR(v.F[i], -1 + 2 * std::pow(gamma, i + 1), v.summary.bound + 1e-15) << i;
}

struct Case {
  std::string map;
  bool slippery;
};
// So that ctest lists the parameter by name, not as its bytes.
void PrintTo(const Case& c, std::ostream* os) {
  *os << c.map << (c.slippery ? " slippery" : " not slippery");
}

// How far FRPI's V may be from V* of eq. 8 given both bounds: a policy greedy within
// v_tie = 2γ b_V (+ rounding) of an evaluation within b_V is within (v_tie + 2γ b_V)/(1-γ)
// of optimal, and V* itself is within its bound.
double VTolerance(double gamma, const SolveSummary& vs, const FrpiResult& r) {
  double vmax = 1;
  for (double v : r.V) vmax = std::max(vmax, std::abs(v));
  return vs.bound + r.V_bound + (4 * gamma * r.V_bound + 2e-12 * vmax) / (1 - gamma);
}

// One FrozenLake map: its table and F*.
class FrozenLakeFrpi : public ::testing::TestWithParam<Case> {
 protected:
  void SetUp() override {
    analysis::ProblemArgs args;
    args.model_or_config = "frozen-lake";
    args.sets = {"map=" + GetParam().map,
                 std::string("slippery=") + (GetParam().slippery ? "true" : "false")};
    problem_ = std::make_unique<analysis::Problem>(analysis::ResolveProblem(args));
    Progress quiet(false);
    table_ = std::make_unique<SuccessorTable>(analysis::BuildTable(*problem_, quiet));
    star_ = std::make_unique<FrSolution>(SolveRiskyBellman(t(), gamma(), problem_->solver, quiet));
  }
  const SuccessorTable& t() const { return *table_; }
  const FrSolution& star() const { return *star_; }
  double gamma() const { return problem_->model->gamma(); }
  FrpiResult Run(const FrpiOptions& o) const {
    Progress quiet(false);
    return RunFrpi(t(), gamma(), o, quiet);
  }
  /// r's region is F*'s, and its V is V* of eq. 8 on it within the bounds.
  void ExpectStarsRegionAndVStar(const FrpiResult& r) const {
    SolveSummary vs;
    const auto v_star = SolveFeasibleReachableBellman(t(), gamma(), star().F, star().summary.bound,
                                                      0, 0, problem_->solver, &vs);
    const double tolV = VTolerance(gamma(), vs, r);
    for (std::int64_t i = 0; i < t().num_nodes(); ++i) {
      EXPECT_EQ(Classify(r.F[i], r.F_bound), Classify(star().F[i], star().summary.bound))
          << "state " << i;
      if (Classify(star().F[i], star().summary.bound) == RegionLabel::kFr) {
        EXPECT_NEAR(r.V[i], v_star[i], tolV) << "state " << i;
      }
    }
  }

 private:
  std::unique_ptr<analysis::Problem> problem_;
  std::unique_ptr<SuccessorTable> table_;
  std::unique_ptr<FrSolution> star_;
};

// FRPI's final region equals the maximum FR region of F*, and its V equals V* of eq. 8 on it.
TEST_P(FrozenLakeFrpi, FinalRegionIsTheRiskyBellmanRegionAndVIsVStar) {
  const FrpiResult r = Run(FrpiOptions());
  ASSERT_EQ(r.termination, Termination::kConverged);
  ExpectStarsRegionAndVStar(r);
  // Without slipping V^π = F^π/γ on the region, so maximising V maximises F: F^π = F*.
  if (!GetParam().slippery) {
    for (std::int64_t i = 0; i < t().num_nodes(); ++i)
      EXPECT_NEAR(r.F[i], star().F[i], r.F_bound + star().summary.bound) << "state " << i;
  }
  for (const FrpiIteration& it : r.trace) EXPECT_FALSE(it.change.shrank()) << it.iteration;
}

// Truncated evaluation (modified policy iteration, one sweep of V and of F per iteration)
// ends at the same answer: F*'s region and V = V* within the final iteration's bounds, since
// FRPI stops only once both evaluations have converged and the policy is stable.
TEST_P(FrozenLakeFrpi, TruncatedEvaluationEndsAtTheSameRegionAndV) {
  FrpiOptions o;
  o.evaluation = Evaluation::kIterative;
  o.evaluation_sweeps = 1;
  o.max_iterations = 20000;
  const FrpiResult r = Run(o);
  ASSERT_EQ(r.termination, Termination::kConverged);
  ASSERT_TRUE(r.trace.back().evaluation_converged());
  EXPECT_FALSE(r.trace.front().evaluation_converged()) << "one sweep should not converge";
  ExpectStarsRegionAndVStar(r);
}

INSTANTIATE_TEST_SUITE_P(AllMaps, FrozenLakeFrpi,
                         ::testing::Values(Case{"gym-4x4", true}, Case{"gym-4x4", false},
                                           Case{"gym-8x8", true}, Case{"gym-8x8", false},
                                           Case{"frpi-11x11", true}, Case{"frpi-11x11", false}),
                         [](const auto& info) {
                           std::string s = info.param.map +
                                           (info.param.slippery ? "_slippery" : "_not_slippery");
                           for (char& c : s)
                             if (c == '-') c = '_';
                           return s;
                         });

TEST(Learners, AreDeterministicForAGivenSeed) {
  ParamSet params = FindModel("frozen-lake").defaults();
  params.SetAssignment("map=gym-4x4");
  const auto model = FindModel("frozen-lake").make(params);
  const auto& tab = dynamic_cast<const TabularModel&>(*model);
  for (Learner l : {Learner::kPenalty, Learner::kFpi, Learner::kFrpi}) {
    LearnOptions o;
    o.learner = l;
    o.episodes = 300;
    o.seed = 42;
    const LearnResult a = Learn(tab, o), b = Learn(tab, o);
    EXPECT_EQ(a.Q, b.Q) << ToString(l);
    EXPECT_EQ(a.Qc, b.Qc) << ToString(l);
    EXPECT_EQ(a.visits, b.visits) << ToString(l);
    EXPECT_EQ(a.episode_return, b.episode_return) << ToString(l);
    o.seed = 43;
    EXPECT_NE(Learn(tab, o).visits, a.visits) << ToString(l) << ": the seed has no effect";
  }
}

TEST(Learners, RejectBadOptionsNamingTheValue) {
  LearnOptions o;
  o.alpha = 1.5;
  std::string why;
  EXPECT_FALSE(o.IsValid(&why));
  EXPECT_NE(why.find("alpha must be in (0, 1], got 1.5"), std::string::npos) << why;
}

TEST(FrpiCommand, RefusesAPolicyOfTheWrongShapeWithExitTwoAndNoOutput) {
  namespace fs = std::filesystem;
  const fs::path dir = fs::temp_directory_path() / "frdp_test_frpi_eval";
  fs::remove_all(dir);
  fs::create_directories(dir);
  // A 3x3 int32 policy for the 4x4 map.
  const std::string pol = (dir / "policy.npy").string();
  {
    std::vector<std::int32_t> p(9, 0);
    WriteNpy(pol, {3, 3}, p.data());
  }
  const std::string out = (dir / "run").string();
  const std::string cmd = std::string(FRDP_BINARY) +
                          " frpi frozen-lake --set map=gym-4x4 -q --evaluate " + pol + " -o " +
                          out + " 2> " + (dir / "err.txt").string();
  const int rc = std::system(cmd.c_str());
  EXPECT_EQ(WEXITSTATUS(rc), 2);
  EXPECT_FALSE(fs::exists(out));
  std::ifstream in(dir / "err.txt");
  const std::string err((std::istreambuf_iterator<char>(in)), {});
  EXPECT_NE(err.find("has shape (3, 3), expected the run's grid shape (4, 4)"), std::string::npos)
      << err;
  fs::remove_all(dir);
}

TEST(FrpiCommand, RefusesTruncatedEvaluationWithADirectSolveOrNegativeSweeps) {
  namespace fs = std::filesystem;
  const fs::path dir = fs::temp_directory_path() / "frdp_test_frpi_trunc";
  fs::remove_all(dir);
  fs::create_directories(dir);
  const std::string out = (dir / "run").string();
  for (const auto& [flags, message] :
       {std::pair<std::string, std::string>{"--evaluation-sweeps -1",
                                            "--evaluation-sweeps must be >= 0"},
        {"--evaluation-sweeps 3 --evaluation direct",
         "--evaluation-sweeps needs iterative evaluation"}}) {
    const std::string cmd = std::string(FRDP_BINARY) + " frpi frozen-lake --set map=gym-4x4 -q " +
                            flags + " -o " + out + " 2> " + (dir / "err.txt").string();
    const int rc = std::system(cmd.c_str());
    EXPECT_EQ(WEXITSTATUS(rc), 2) << flags;
    EXPECT_FALSE(fs::exists(out)) << flags;
    std::ifstream in(dir / "err.txt");
    const std::string err((std::istreambuf_iterator<char>(in)), {});
    EXPECT_NE(err.find(message), std::string::npos) << flags << ": " << err;
  }
  fs::remove_all(dir);
}

// ACC on acc-coarse, built and solved for F* once for the tests below.
class AccFrpi : public ::testing::Test {
 protected:
  static void SetUpTestSuite() {
    analysis::ProblemArgs args;
    args.model_or_config = "acc";
    args.grid = "acc-coarse";
    problem_ = std::make_unique<analysis::Problem>(analysis::ResolveProblem(args));
    Progress quiet(false);
    table_ = std::make_unique<SuccessorTable>(analysis::BuildTable(*problem_, quiet));
    star_ = std::make_unique<FrSolution>(
        SolveRiskyBellman(*table_, problem_->model->gamma(), problem_->solver, quiet));
  }
  static void TearDownTestSuite() {
    star_.reset();
    table_.reset();
    problem_.reset();
  }
  const SuccessorTable& t() const { return *table_; }
  const FrSolution& star() const { return *star_; }
  double gamma() const { return problem_->model->gamma(); }
  double GoalReward() const { return problem_->model->params().Double("goal_reward"); }
  /// V* of eq. 8 on F*'s region for this goal value; `*vs` receives its sweep summary.
  std::vector<double> VStar(double goal_value, SolveSummary* vs) const {
    return SolveFeasibleReachableBellman(t(), gamma(), star().F, star().summary.bound, goal_value,
                                         0, problem_->solver, vs);
  }

 private:
  static std::unique_ptr<analysis::Problem> problem_;
  static std::unique_ptr<SuccessorTable> table_;
  static std::unique_ptr<FrSolution> star_;
};
std::unique_ptr<analysis::Problem> AccFrpi::problem_;
std::unique_ptr<SuccessorTable> AccFrpi::table_;
std::unique_ptr<FrSolution> AccFrpi::star_;

// FRPI's final region equals F*'s and V = V* of eq. 8 on it, with the goal value large
// enough that every goal-reaching return beats staying put (10 goal_reward/(1-γ)). With the
// CLI's default v_goal = goal_reward/(1-γ) the final region misses 26 of 15831 boundary
// nodes; the next test shows why (eq. 8's own optimal policy misses them too).
TEST_F(AccFrpi, WithADominantGoalValueReachesTheMaximumFrRegionAndVStar) {
  Progress quiet(false);
  FrpiOptions o;
  o.evaluation = Evaluation::kDirect;
  o.goal_value = 10 * GoalReward() / (1 - gamma());
  const FrpiResult r = RunFrpi(t(), gamma(), o, quiet);
  ASSERT_EQ(r.termination, Termination::kConverged);
  SolveSummary vs;
  const auto v_star = VStar(o.goal_value, &vs);
  std::int64_t mismatches = 0;
  double dV = 0;
  for (std::int64_t i = 0; i < t().num_nodes(); ++i) {
    const RegionLabel want = Classify(star().F[i], star().summary.bound);
    mismatches += Classify(r.F[i], r.F_bound) != want;
    if (want == RegionLabel::kFr) dV = std::max(dV, std::abs(r.V[i] - v_star[i]));
  }
  EXPECT_EQ(mismatches, 0);
  EXPECT_LE(dV, VTolerance(gamma(), vs, r));
}

// At the CLI's default goal value goal_reward/(1-γ), FRPI converges to the optimum of eq. 8
// — the same policy, V = V* within the bounds, the same FR region — and the boundary nodes
// of {F* > 0} that FRPI's region misses are nodes where eq. 8's own optimal policy π_8 is
// infeasible (F^{π_8} < 0). So on this stochastic (interpolated) grid no policy attaining V*
// has the maximum FR region: "F^π = F* and V = V*" cannot both hold, and FRPI
// gets the V* half exactly. (With a dominant goal value, the test above, both hold.)
TEST_F(AccFrpi, AtTheDefaultGoalValueIsEq8sOptimumWhoseOwnRegionMissesBoundaryNodes) {
  Progress quiet(false);
  FrpiOptions o;
  o.evaluation = Evaluation::kDirect;
  o.goal_value = GoalReward() / (1 - gamma());
  const FrpiResult r = RunFrpi(t(), gamma(), o, quiet);
  ASSERT_EQ(r.termination, Termination::kConverged);
  SolveSummary vs;
  const auto v_star = VStar(o.goal_value, &vs);
  const auto pol8 =
      FeasibleReachableBellmanPolicy(t(), gamma(), star().F, v_star, star().summary.bound);
  std::vector<std::int32_t> pol8_actions = pol8;
  for (auto& a : pol8_actions) a = std::max(a, 0);
  const PolicyEvaluation e8 = EvaluatePolicyFrAndValue(t(), gamma(), pol8_actions, o);
  std::int64_t missing = 0, outside_star = 0, region_diff = 0, missing_not_infeasible = 0;
  double dV = 0;
  for (std::int64_t i = 0; i < t().num_nodes(); ++i) {
    const bool in_star = Classify(star().F[i], star().summary.bound) == RegionLabel::kFr;
    const bool in_frpi = Classify(r.F[i], r.F_bound) == RegionLabel::kFr;
    const bool in_8 = Classify(e8.F[i], e8.f_eval.bound) == RegionLabel::kFr;
    region_diff += in_frpi != in_8;
    outside_star += in_frpi && !in_star;
    if (in_star && !in_frpi) {
      ++missing;
      missing_not_infeasible += !(e8.F[i] < -e8.f_eval.bound);
    }
    if (in_frpi) dV = std::max(dV, std::abs(r.V[i] - v_star[i]));
  }
  EXPECT_EQ(region_diff, 0) << "FRPI's region differs from eq. 8's optimal policy's";
  EXPECT_EQ(outside_star, 0) << "FRPI's region leaves the maximum FR region";
  EXPECT_LE(dV, VTolerance(gamma(), vs, r)) << "V differs from V* of eq. 8 on FRPI's region";
  EXPECT_EQ(missing_not_infeasible, 0)
      << "a node of {F* > 0} missed by FRPI where eq. 8's own policy is not infeasible";
  // The shortfall is real on this grid (26 of 15 831 nodes when this was written); if it
  // vanishes, FRPI reaches the maximum FR region here and the test above can say so.
  EXPECT_GT(missing, 0);
  EXPECT_LT(missing, 100);
}

// Truncated evaluation (5 sweeps of V and F per iteration) stops at the same policy as full
// evaluation: eq. 8's optimum, with the same region and V = V*.
TEST_F(AccFrpi, TruncatedEvaluationEndsAtTheSameOptimum) {
  Progress quiet(false);
  FrpiOptions o;
  o.evaluation = Evaluation::kIterative;
  o.evaluation_sweeps = 5;
  o.goal_value = GoalReward() / (1 - gamma());
  const FrpiResult r = RunFrpi(t(), gamma(), o, quiet);
  ASSERT_EQ(r.termination, Termination::kConverged);
  ASSERT_TRUE(r.trace.back().evaluation_converged());
  SolveSummary vs;
  const auto v_star = VStar(o.goal_value, &vs);
  const auto pol8 =
      FeasibleReachableBellmanPolicy(t(), gamma(), star().F, v_star, star().summary.bound);
  std::int64_t policy_diff = 0;
  double dV = 0;
  for (std::int64_t i : t().free_nodes()) {
    policy_diff += r.policy[i] != pol8[i];
    if (Classify(r.F[i], r.F_bound) == RegionLabel::kFr)
      dV = std::max(dV, std::abs(r.V[i] - v_star[i]));
  }
  EXPECT_EQ(policy_diff, 0);
  EXPECT_LE(dV, VTolerance(gamma(), vs, r));
}

}  // namespace
}  // namespace frdp
