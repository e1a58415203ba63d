// frdp verify: the checks against mathematics (known closed forms, brute force; the exact
// rationals are in test_verify_exact.cpp) and the command's contract (exit codes,
// verify.json, a corrupted run fails).
#include <gtest/gtest.h>
#include <sys/wait.h>
#include <unistd.h>

#include <cmath>
#include <cstdlib>
#include <filesystem>
#include <fstream>
#include <nlohmann/json.hpp>
#include <random>
#include <set>
#include <sstream>

#include "common/progress.h"
#include "dynamics/successors.h"
#include "io/npy.h"
#include "model/registry.h"
#include "solve/solver.h"
#include "verify/acc_exact.h"
#include "verify/verify.h"

namespace fs = std::filesystem;
using namespace frdp;
using namespace frdp::verify;

namespace {

// A deterministic chain: free node i moves to i+1, the last free node to the goal sink;
// node `bad` moves to the violation sink; node `stay` loops on itself. F*(i) = γ^(n-i),
// F*(bad) = -γ, F*(stay) = 0.
SuccessorTable Chain(int n) {
  const std::int32_t nodes = n + 2, goal = nodes, violation = nodes + 1;  // the sinks
  std::vector<std::int32_t> idx(nodes);
  for (int i = 0; i < n; ++i) idx[i] = i + 1 < n ? i + 1 : goal;
  idx[n] = violation;
  idx[n + 1] = n + 1;
  return SuccessorTable::Explicit(std::vector<NodeKind>(nodes, NodeKind::kFree), 1, 1,
                                  std::move(idx), std::vector<double>(nodes, 1.0),
                                  std::vector<double>(nodes, 0.0));
}

double ChainExact(int n, double gamma, int i) {
  if (i < n) return std::pow(gamma, n - i);
  return i == n ? -gamma : 0.0;
}

std::string TempDir(const std::string& name) {
  const fs::path p =
      fs::temp_directory_path() / ("frdp-test-verify-" + name + "-" + std::to_string(::getpid()));
  fs::remove_all(p);
  return p.string();
}

int RunFrdp(const std::string& args, std::string* out = nullptr) {
  const std::string log = TempDir("log") + ".txt";
  const std::string cmd = std::string(FRDP_BINARY) + " " + args + " > " + log + " 2>&1";
  const int status = std::system(cmd.c_str());
  std::ifstream in(log);
  std::stringstream ss;
  ss << in.rdbuf();
  if (out) *out = ss.str();
  fs::remove(log);
  return WIFEXITED(status) ? WEXITSTATUS(status) : -1;
}

nlohmann::json ReadJson(const std::string& path) {
  std::ifstream in(path);
  return nlohmann::json::parse(in);
}

// The check named `name` of a verify.json into *out; false if there is none.
bool FindCheck(const nlohmann::json& v, const std::string& name, nlohmann::json* out) {
  for (const auto& c : v.at("checks"))
    if (c.at("name") == name) {
      *out = c;
      return true;
    }
  return false;
}

}  // namespace

// ---------------------------------------------------------------------------------------
// Wilson interval.

TEST(WilsonInterval, MatchesTheClosedFormForZeroSuccessesInTenTrials) {
  // k = 0: lo = 0, hi = (z²/n) / (1 + z²/n) = 3.8415/13.8415 = 0.27753.
  const Interval ci = WilsonInterval(0, 10);
  EXPECT_DOUBLE_EQ(ci.lo, 0.0);
  EXPECT_NEAR(ci.hi, 0.27753, 1e-5);
  EXPECT_DOUBLE_EQ(WilsonInterval(10, 10).hi, 1.0);
}

TEST(WilsonInterval, IsSymmetricUnderSwappingSuccessesAndFailures) {
  const Interval a = WilsonInterval(3, 50), b = WilsonInterval(47, 50);
  EXPECT_NEAR(a.lo, 1 - b.hi, 1e-15);
  EXPECT_NEAR(a.hi, 1 - b.lo, 1e-15);
  EXPECT_LT(a.lo, 3.0 / 50);
  EXPECT_GT(a.hi, 3.0 / 50);
}

// ---------------------------------------------------------------------------------------
// Interval iteration on a problem with a known fixed point.

TEST(CertifyIntervals, BracketsTheExactFixedPointOfAChainStartingFromItsIterate) {
  const int n = 30;
  const double gamma = 0.9;
  const SuccessorTable t = Chain(n);
  SolverOptions so;
  so.tol = 1e-6;  // deliberately loose: the bracket must still contain F*
  Progress quiet(false);
  const FrSolution s = SolveRiskyBellman(t, gamma, so, quiet);
  const IntervalResult iv = CertifyIntervals(t, gamma, s.F, Semantics::kExpected, {});
  ASSERT_TRUE(iv.bracket_verified);
  for (int i = 0; i < n + 2; ++i) {
    EXPECT_LE(iv.L[i], ChainExact(n, gamma, i)) << "node " << i;
    EXPECT_GE(iv.U[i], ChainExact(n, gamma, i)) << "node " << i;
  }
  // Positive chain nodes are certainly FR, the violating one certainly infeasible, and the
  // self-loop (F* = 0 exactly) can never be decided by intervals.
  EXPECT_EQ(iv.certain_fr, n);
  EXPECT_EQ(iv.certain_infeasible, 1);
  EXPECT_EQ(iv.undecided, 1);
}

TEST(CertifyIntervals, NeverCertifiesAWrongSignForAPerturbedArray) {
  const int n = 20;
  const double gamma = 0.95;
  const SuccessorTable t = Chain(n);
  std::vector<double> F = t.InitialValues();
  std::mt19937_64 rng(7);
  std::uniform_real_distribution<double> noise(-0.2, 0.2);
  for (int i = 0; i < n + 2; ++i)
    F[i] = std::clamp(ChainExact(n, gamma, i) + noise(rng), -1.0, 1.0);
  const IntervalResult iv = CertifyIntervals(t, gamma, F, Semantics::kExpected, {500, 0});
  ASSERT_TRUE(iv.bracket_verified);
  for (int i = 0; i < n + 2; ++i) {
    EXPECT_LE(iv.L[i], ChainExact(n, gamma, i));
    EXPECT_GE(iv.U[i], ChainExact(n, gamma, i));
  }
}

TEST(RecomputeResidual, IsZeroUpToRoundingOnTheExactFixedPoint) {
  const int n = 10;
  const double gamma = 0.99;
  const SuccessorTable t = Chain(n);
  std::vector<double> F = t.InitialValues();
  for (int i = 0; i < n + 2; ++i) F[i] = ChainExact(n, gamma, i);
  const ResidualResult r = RecomputeResidual(t, gamma, F, Semantics::kExpected);
  // pow and the repeated products differ by a few ulps per step.
  EXPECT_LE(r.residual, 4 * n * RoundingEpsilon(t.stencil_size()));
  EXPECT_EQ(r.terminal_mismatch, 0);
}

TEST(CheckContraction, RatiosNeverExceedGammaOnAChain) {
  const SuccessorTable t = Chain(15);
  const std::vector<std::int32_t> pi(t.num_nodes(), 0);
  const ContractionResult c =
      CheckContraction(t, 0.9, t.InitialValues(), pi, Semantics::kExpected, 6, 3);
  EXPECT_EQ(c.pairs, 6);
  EXPECT_LE(c.max_ratio_bellman, 0.9 + 1e-12);
  EXPECT_LE(c.max_excess, 0.0);
}

// ---------------------------------------------------------------------------------------
// ACC: braking condition and minimum step counts against brute force.

namespace {
// Exact ZOH flow of the ACC: Δs' = Δs + Δv dt - u dt²/2, Δv' = Δv - u dt.
void AccStep(double& ds, double& dv, double u, double dt) {
  ds += dv * dt - u * dt * dt / 2;
  dv -= u * dt;
}
}  // namespace

TEST(AccFeasibleDiscrete, AgreesWithExhaustiveSearchOverAllActionSequencesNearTheWall) {
  // With 0 < Δv ≤ 0.3 the braking apex is within 3 steps; the sampled maximum of Δs over
  // 4 steps, minimised over all 21^4 action sequences, decides feasibility.
  AccParams p;
  std::vector<double> actions;
  for (int a = 0; a < 21; ++a) actions.push_back((2.0 * a - 20) / 20);
  std::mt19937_64 rng(11);
  std::uniform_real_distribution<double> uds(9.9, 10.0), udv(0.01, 0.3);
  for (int trial = 0; trial < 12; ++trial) {
    const double ds0 = uds(rng), dv0 = udv(rng);
    double best = 1e9;
    for (int code = 0; code < 21 * 21 * 21 * 21; ++code) {
      double ds = ds0, dv = dv0, peak = ds0;
      int c = code;
      for (int k = 0; k < 4; ++k) {
        AccStep(ds, dv, actions[c % 21], p.dt);
        c /= 21;
        peak = std::max(peak, ds);
      }
      best = std::min(best, peak);
    }
    if (std::abs(best - p.ds_max) < 1e-12) continue;  // a tie: either answer is right
    EXPECT_EQ(AccFeasibleDiscrete(ds0, dv0, p), best <= p.ds_max)
        << "ds " << ds0 << " dv " << dv0 << " best peak " << best;
  }
}

TEST(AccFeasibleDiscrete, ContainsTheContinuousSetAndApproachesItAsDtShrinks) {
  AccParams p, fine = p;
  fine.dt = 1e-7;
  std::mt19937_64 rng(5);
  std::uniform_real_distribution<double> uds(-10, 10), udv(-5, 5);
  int checked = 0;
  for (int trial = 0; trial < 20000; ++trial) {
    const double ds = uds(rng), dv = udv(rng);
    if (AccFeasibleContinuous(ds, dv, p)) {
      EXPECT_TRUE(AccFeasibleDiscrete(ds, dv, p)) << ds << " " << dv;
    }
    // Away from the boundary (the sampled apex is at most u_max dt²/8 below the true one).
    if (std::abs(AccBrakingMargin(ds, dv, p)) > 1e-6 && std::abs(ds) < 10 - 1e-6) {
      EXPECT_EQ(AccFeasibleDiscrete(ds, dv, fine), AccFeasibleContinuous(ds, dv, p));
      ++checked;
    }
  }
  EXPECT_GT(checked, 19000);
}

TEST(AccMinSteps, EqualsBreadthFirstSearchOverActionSequences) {
  // Three actions {-1, 0, 1}, horizon 8: 3^8 sequences per state, exhaustively.
  AccParams p;
  p.num_actions = 3;
  std::mt19937_64 rng(3);
  std::uniform_real_distribution<double> uds(-0.6, 0.6), udv(-0.5, 0.5);
  int found = 0;
  for (int trial = 0; trial < 40; ++trial) {
    const double ds0 = uds(rng), dv0 = udv(rng);
    int brute = -1;
    for (int k = 0; k <= 8 && brute < 0; ++k) {
      int combos = 1;
      for (int j = 0; j < k; ++j) combos *= 3;
      for (int code = 0; code < combos && brute < 0; ++code) {
        double ds = ds0, dv = dv0;
        int c = code;
        for (int j = 0; j < k; ++j) {
          AccStep(ds, dv, (c % 3) - 1.0, p.dt);
          c /= 3;
        }
        if (std::abs(ds) <= p.goal_ds && std::abs(dv) <= p.goal_dv) brute = k;
      }
    }
    const int fast = AccMinSteps(ds0, dv0, p, 8);
    EXPECT_EQ(fast, brute) << "ds " << ds0 << " dv " << dv0;
    found += brute >= 0;
  }
  EXPECT_GT(found, 5);
}

TEST(AccMinSteps, MatchesExhaustiveSearchWithTheDefault21Actions) {
  AccParams p;
  std::mt19937_64 rng(8);
  std::uniform_real_distribution<double> uds(-0.2, 0.2), udv(-0.15, 0.15);
  for (int trial = 0; trial < 30; ++trial) {
    const double ds0 = uds(rng), dv0 = udv(rng);
    int brute = -1;
    for (int k = 0; k <= 3 && brute < 0; ++k) {
      int combos = 1;
      for (int j = 0; j < k; ++j) combos *= 21;
      for (int code = 0; code < combos && brute < 0; ++code) {
        double ds = ds0, dv = dv0;
        int c = code;
        for (int j = 0; j < k; ++j) {
          AccStep(ds, dv, ((c % 21) * 2.0 - 20) / 20, p.dt);
          c /= 21;
        }
        if (std::abs(ds) <= p.goal_ds && std::abs(dv) <= p.goal_dv) brute = k;
      }
    }
    EXPECT_EQ(AccMinSteps(ds0, dv0, p, 3), brute) << "ds " << ds0 << " dv " << dv0;
  }
}

namespace {
// The built-in maps by path: the core resolves bare map names relative to the working
// directory when FRDP_MODELS_DIR is not compiled in, and ctest runs in the build tree.
std::string MapPath(const std::string& name) {
  return std::string(FRDP_SOURCE_DIR) + "/models/frozen_lake/" + name + ".txt";
}
}  // namespace

// ---------------------------------------------------------------------------------------
// The command.

class VerifyCommand : public ::testing::Test {
 protected:
  static void SolveOnce(const std::string& args, const std::string& dir) {
    ASSERT_EQ(RunFrdp("solve " + args + " -q --out " + dir), 0);
  }
};

TEST_F(VerifyCommand, PassesOnAnAccCoarseRunAndTouchesOnlyVerifyJson) {
  const std::string dir = TempDir("acc");
  SolveOnce("acc --grid acc-coarse", dir);
  std::set<std::string> before;
  for (const auto& e : fs::directory_iterator(dir)) before.insert(e.path().filename());
  const auto f_time = fs::last_write_time(fs::path(dir) / "F.npy");
  std::string out;
  ASSERT_EQ(RunFrdp("verify " + dir + " -q --no-simulate", &out), 0) << out;
  std::set<std::string> after;
  for (const auto& e : fs::directory_iterator(dir)) after.insert(e.path().filename());
  before.insert("verify.json");
  EXPECT_EQ(before, after);
  EXPECT_EQ(fs::last_write_time(fs::path(dir) / "F.npy"), f_time);
  const auto v = ReadJson(dir + "/verify.json");
  EXPECT_TRUE(v.at("passed").get<bool>());
  nlohmann::json c;
  ASSERT_TRUE(FindCheck(v, "certified_fraction", &c));
  EXPECT_GE(c["details"]["fraction_certified"].get<double>(), 0.99);
  ASSERT_TRUE(FindCheck(v, "acc_braking", &c));
  EXPECT_EQ(c["status"], "pass");
  fs::remove_all(dir);
}

// On a graded Δv axis the braking check's areas are sums of the disagreeing nodes' own
// volumes (half of each neighbouring interval per axis, the whole adjacent one at a box end),
// recounted here from F.npy, result.json's node list and the exact discrete-time condition.
TEST_F(VerifyCommand, WeighsTheBrakingDisagreementsOfAGradedGridByTheirNodeVolumes) {
  const std::string dir = TempDir("acc-graded");
  const std::string spec = dir + "-grid.toml";
  std::ofstream(spec) << "model = \"acc\"\n[[axis]]\nname = \"ds\"\nlo = -10.0\nhi = 10.0\n"
                         "n = 41\n[[axis]]\nname = \"dv\"\nlo = -5.0\nhi = 5.0\nn = 21\n"
                         "grade = {at = 0.0, ratio = 4.0}\n";
  SolveOnce("acc --grid " + spec, dir);
  std::string out;
  ASSERT_EQ(RunFrdp("verify " + dir + " -q --no-simulate", &out), 0) << out;
  const auto r = ReadJson(dir + "/result.json");
  const std::vector<double> dv = r["grid"]["axes"][1]["nodes"].get<std::vector<double>>();
  ASSERT_EQ(dv.size(), 21u);
  const double b = r["sets"]["zero_tol"].get<double>();
  const NpyArray F = ReadNpy(dir + "/F.npy");
  auto width = [](const std::vector<double>& x, size_t i) {
    if (i == 0) return x[1] - x[0];
    if (i + 1 == x.size()) return x[i] - x[i - 1];
    return (x[i + 1] - x[i - 1]) / 2;
  };
  const AccParams p;  // the model's defaults
  double area = 0;
  std::int64_t nodes = 0;
  for (size_t i = 0; i < F.data.size(); ++i) {
    const size_t a = i / dv.size(), c = i % dv.size();
    const double ds = -10.0 + 0.5 * static_cast<double>(a);
    if ((F.data[i] > b) == AccFeasibleDiscrete(ds, dv[c], p)) continue;
    area += 0.5 * width(dv, c);
    ++nodes;
  }
  ASSERT_GT(nodes, 0);
  nlohmann::json c;
  ASSERT_TRUE(FindCheck(ReadJson(dir + "/verify.json"), "acc_braking", &c));
  EXPECT_EQ(c["details"]["unsafe_nodes"].get<std::int64_t>() +
                c["details"]["conservative_nodes"].get<std::int64_t>(),
            nodes);
  EXPECT_NEAR(c["details"]["disagreement_area"].get<double>(), area, 1e-9 * area);
  fs::remove_all(dir);
  fs::remove(spec);
}

// ACC's exact checks belong to the built-in model's type: the same dynamics as a model
// file named "acc" (models/examples/acc.toml) declare no exact reference and get none.
TEST_F(VerifyCommand, GivesTheAccExactChecksToTheBuiltInAccOnlyNotToAModelFileNamedAcc) {
  const std::string dir = TempDir("acc-file");
  SolveOnce(std::string(FRDP_SOURCE_DIR) + "/models/examples/acc.toml --grid acc-coarse", dir);
  std::string out;
  ASSERT_EQ(RunFrdp("verify " + dir + " -q --no-simulate", &out), 0) << out;
  const auto v = ReadJson(dir + "/verify.json");
  EXPECT_EQ(v.at("model"), "acc");
  nlohmann::json c;
  EXPECT_FALSE(FindCheck(v, "acc_braking", &c));
  EXPECT_FALSE(FindCheck(v, "acc_level_sets", &c));
  ASSERT_TRUE(FindCheck(v, "certified_fraction", &c));  // the generic checks still run
  fs::remove_all(dir);
}

TEST_F(VerifyCommand, SimulatesAccCoarseWithoutSuccessesFromExactlyInfeasibleStates) {
  // Whatever the grid claims, no action sequence saves a start outside the exact
  // discrete-time braking condition; the simulation must agree.
  const std::string dir = TempDir("accsim");
  SolveOnce("acc --grid acc-coarse", dir);
  std::string out;
  const int rc = RunFrdp("verify " + dir + " -q --sim-policy nearest --samples 300", &out);
  EXPECT_TRUE(rc == 0 || rc == 1) << out;
  const auto v = ReadJson(dir + "/verify.json");
  nlohmann::json c;
  ASSERT_TRUE(FindCheck(v, "acc_simulation_consistency", &c)) << out;
  EXPECT_EQ(c["status"], "pass") << c.dump();
  EXPECT_GT(c["details"]["exactly_infeasible_starts"].get<int>(), 0);
  ASSERT_TRUE(FindCheck(v, "simulation_fr", &c));
  const double lo = c["details"]["wilson95"][0], hi = c["details"]["wilson95"][1],
               f = c["details"]["fraction_reached"];
  EXPECT_LE(lo, f);
  EXPECT_GE(hi, f);
  fs::remove_all(dir);
}

// --no-witness leaves out the witness search (the simulation checks still run);
// --witness-budget caps its integrations per claimed-infeasible start (a start stops
// searching at the first beam step that reaches the cap); --witness-beam and
// --witness-revisit set the beam; a budget or a beam below 1 is refused.
TEST_F(VerifyCommand, BoundsOrSkipsTheWitnessSearch) {
  const std::string dir = TempDir("accwitness");
  SolveOnce("acc --grid acc-coarse", dir);
  auto verify = [&](const std::string& flags) {
    std::string out;
    const int rc = RunFrdp("verify " + dir + " -q --samples 20 " + flags, &out);
    EXPECT_TRUE(rc == 0 || rc == 1) << out;
    return ReadJson(dir + "/verify.json");
  };
  nlohmann::json c, capped;
  const auto skipped = verify("--no-witness");
  EXPECT_FALSE(FindCheck(skipped, "witness_infeasible", &c));
  EXPECT_TRUE(FindCheck(skipped, "simulation_infeasible", &c));
  EXPECT_TRUE(FindCheck(skipped, "simulation_fr", &c));
  ASSERT_TRUE(FindCheck(verify("--witness-budget 5"), "witness_infeasible", &capped));
  const nlohmann::json& b = capped["details"];
  EXPECT_EQ(b["budget_integrations"], 5);
  ASSERT_GT(b["starts"].get<int>(), 0);
  // One beam step of one state is the model's 21 actions: at most that many per start,
  // and every search ends on the budget unless its first step already ended it (the default
  // budget, 100000, lets them run to the goal, an empty beam or the horizon).
  const std::int64_t A = 21;
  EXPECT_LE(b["integrations"].get<std::int64_t>(), b["starts"].get<std::int64_t>() * A);
  EXPECT_EQ(b["search_ends"]["horizon"], 0);
  EXPECT_GT(b["search_ends"]["budget"].get<int>(), 0);
  // --witness-beam and --witness-revisit reach the search (its recorded settings).
  nlohmann::json narrow;
  ASSERT_TRUE(
      FindCheck(verify("--witness-beam 1 --witness-revisit"), "witness_infeasible", &narrow));
  EXPECT_EQ(narrow["details"]["beam"], 1);
  EXPECT_EQ(narrow["details"]["revisit_cells"], true);
  const nlohmann::json full = verify("");
  ASSERT_TRUE(FindCheck(full, "witness_infeasible", &c));
  EXPECT_EQ(c["details"]["beam"], 32);
  EXPECT_EQ(c["details"]["revisit_cells"], false);
  // claims_by_cell splits the same samples by their cell and counts the same confirmations:
  // its two parts sum to witness_fr's and witness_infeasible's samples and trajectories.
  nlohmann::json fr, by_cell;
  ASSERT_TRUE(FindCheck(full, "witness_fr", &fr));
  ASSERT_TRUE(FindCheck(full, "claims_by_cell", &by_cell));
  EXPECT_EQ(by_cell["status"], "info");
  auto sum = [](const nlohmann::json& a, const nlohmann::json& b, const char* key) {
    return a[key].get<std::int64_t>() + b[key].get<std::int64_t>();
  };
  const nlohmann::json& cf = by_cell["details"]["claimed_fr"];
  const nlohmann::json& ci = by_cell["details"]["claimed_infeasible"];
  EXPECT_EQ(sum(cf["cell_wholly_fr"], cf["cell_straddles"], "samples"), fr["details"]["samples"]);
  EXPECT_EQ(sum(cf["cell_wholly_fr"], cf["cell_straddles"], "with_trajectory_to_goal"),
            fr["details"]["by_simulation"].get<std::int64_t>() +
                fr["details"]["by_search"].get<std::int64_t>());
  EXPECT_EQ(sum(ci["cell_without_fr_corner"], ci["cell_straddles"], "samples"),
            c["details"]["samples"]);
  EXPECT_EQ(sum(ci["cell_without_fr_corner"], ci["cell_straddles"], "with_trajectory_to_goal"),
            c["details"]["by_simulation"].get<std::int64_t>() +
                c["details"]["by_search"].get<std::int64_t>());
  // acc-coarse's samples lie on both sides: some cells wholly FR, some without an FR corner.
  EXPECT_GT(cf["cell_wholly_fr"]["samples"].get<std::int64_t>(), 0);
  EXPECT_GT(ci["cell_without_fr_corner"]["samples"].get<std::int64_t>(), 0);
  std::string out;
  EXPECT_EQ(RunFrdp("verify " + dir + " -q --witness-budget 0", &out), 2);
  EXPECT_NE(out.find("--witness-budget"), std::string::npos) << out;
  EXPECT_EQ(RunFrdp("verify " + dir + " -q --witness-beam 0", &out), 2);
  EXPECT_NE(out.find("--witness-beam"), std::string::npos) << out;
  fs::remove_all(dir);
}

TEST_F(VerifyCommand, FailsNamingTheResidualCheckWhenFIsPerturbed) {
  const std::string dir = TempDir("corrupt");
  SolveOnce("acc --grid acc-coarse", dir);
  NpyArray F = ReadNpy(dir + "/F.npy");
  // Perturb one free node in the FR interior by 1e-4: far above the certified bound.
  const std::int64_t node = 100 * 101 + 60;  // ds = 0, dv = 1
  F.data[node] += 1e-4;
  WriteNpy(dir + "/F.npy", F.shape, F.data.data());
  std::string out;
  EXPECT_EQ(RunFrdp("verify " + dir + " -q --no-simulate", &out), 1) << out;
  EXPECT_NE(out.find("failed checks: "), std::string::npos) << out;
  EXPECT_NE(out.find("residual"), std::string::npos) << out;
  const auto v = ReadJson(dir + "/verify.json");
  EXPECT_FALSE(v.at("passed").get<bool>());
  const auto failed = v.at("failed_checks").get<std::vector<std::string>>();
  EXPECT_NE(std::find(failed.begin(), failed.end(), "residual"), failed.end());
  EXPECT_NE(std::find(failed.begin(), failed.end(), "bound"), failed.end());
  fs::remove_all(dir);
}

TEST_F(VerifyCommand, RejectsADirectoryThatIsNotARunWithExitCode2) {
  const std::string dir = TempDir("notrun");
  fs::create_directories(dir);
  std::string out;
  EXPECT_EQ(RunFrdp("verify " + dir, &out), 2) << out;
  EXPECT_NE(out.find("result.json"), std::string::npos) << out;
  fs::remove_all(dir);
}

TEST_F(VerifyCommand, RejectsAMissingOrWronglyShapedFWithExitCode2) {
  const std::string dir = TempDir("shape");
  SolveOnce("frozen-lake --set map=" + MapPath("gym-4x4"), dir);
  std::vector<double> wrong(15, 0.0);
  WriteNpy(dir + "/F.npy", {3, 5}, wrong.data());
  std::string out;
  EXPECT_EQ(RunFrdp("verify " + dir, &out), 2) << out;
  EXPECT_NE(out.find("shape"), std::string::npos) << out;
  fs::remove(dir + "/F.npy");
  EXPECT_EQ(RunFrdp("verify " + dir, &out), 2) << out;
  EXPECT_NE(out.find("F.npy"), std::string::npos) << out;
  std::ofstream(dir + "/F.npy") << "not a numpy file";
  EXPECT_EQ(RunFrdp("verify " + dir, &out), 2) << out;
  fs::remove_all(dir);
}

TEST_F(VerifyCommand, ChecksFrozenLakeExactlyAndTheRegionExpansionOfATrace) {
  const std::string dir = TempDir("lake");
  SolveOnce("frozen-lake --tol 1e-15 --set map=" + MapPath("frpi-11x11"), dir);
  std::string out;
  ASSERT_EQ(RunFrdp("verify " + dir + " -q", &out), 0) << out;
  auto v = ReadJson(dir + "/verify.json");
  nlohmann::json c;
  ASSERT_TRUE(FindCheck(v, "exact_rational", &c));
  EXPECT_EQ(c["status"], "pass");
  EXPECT_LE(c["details"]["max_abs_difference"].get<double>(), 1e-12);
  ASSERT_TRUE(FindCheck(v, "region_expansion", &c));
  EXPECT_EQ(c["status"], "not_applicable");
  // A trace whose FR region grows passes; one that shrinks violates Theorem 5.5.
  std::ofstream(dir + "/trace.json")
      << R"({"iterations": [{"fr_count": 3}, {"fr_count": 7}, {"fr_count": 7}]})";
  ASSERT_EQ(RunFrdp("verify " + dir + " -q", &out), 0) << out;
  std::ofstream(dir + "/trace.json") << R"({"iterations": [{"fr_count": 7}, {"fr_count": 5}]})";
  EXPECT_EQ(RunFrdp("verify " + dir + " -q", &out), 1) << out;
  EXPECT_NE(out.find("region_expansion"), std::string::npos) << out;
  fs::remove_all(dir);
}
