// What frdp verify reads from a run and how far it sweeps: the stored region labels are held
// as small integers (a label that is not one can match no region and counts as a mismatch),
// F is held once, with the two sinks appended on reading, and the interval bracket stops
// once every sign is certain.
#include <gtest/gtest.h>
#include <unistd.h>

#include <filesystem>
#include <fstream>
#include <nlohmann/json.hpp>
#include <string>

#include "cli_util.h"
#include "io/npy.h"

namespace fs = std::filesystem;
using frdp::test_util::Frdp;

namespace frdp {
namespace {

nlohmann::json Check(const std::string& dir, const std::string& name) {
  std::ifstream in(dir + "/verify.json");
  const nlohmann::json v = nlohmann::json::parse(in);
  for (const auto& c : v["checks"])
    if (c["name"] == name) return c;
  ADD_FAILURE() << "no " << name << " check";
  return {};
}

// An empty scratch directory of this process, named by `tag`.
std::string ScratchDir(const std::string& tag) {
  const std::string dir =
      (fs::temp_directory_path() / ("frdp-test-verify-" + tag + "-" + std::to_string(::getpid())))
          .string();
  fs::remove_all(dir);
  return dir;
}

// A fresh run of acc on acc-coarse (with `flags`) in a scratch directory of this process.
std::string SolvedAccCoarse(const std::string& tag, const std::string& flags = "") {
  const std::string dir = ScratchDir(tag);
  const auto r = Frdp("solve acc --grid acc-coarse -q --no-figures " + flags + " -o " + dir);
  EXPECT_EQ(r.code, 0) << r.output;
  return dir;
}

TEST(VerifyInputs, PlantedRegionLabelsAreCaughtAndANonIntegerLabelMatchesNoRegion) {
  const std::string dir = SolvedAccCoarse("inputs");
  const std::string quick = " -q --no-simulate";
  ASSERT_EQ(Frdp("verify " + dir + quick).code, 0);
  nlohmann::json c = Check(dir, "region_labels");
  EXPECT_EQ(c["status"], "pass");
  EXPECT_EQ(c["details"]["label_mismatch"], 0);

  NpyArray r = ReadNpy(dir + "/region.npy");
  std::int64_t fr = -1, infeasible = -1;
  for (std::int64_t i = 0; i < r.size() && (fr < 0 || infeasible < 0); ++i) {
    if (r.data[i] == 1 && fr < 0) fr = i;
    if (r.data[i] == -1 && infeasible < 0) infeasible = i;
  }
  ASSERT_GE(fr, 0);
  ASSERT_GE(infeasible, 0);
  r.data[infeasible] = 0;  // infeasible stored as unreachable: a plain wrong label
  r.data[fr] = 1.5;        // no label at all (truncated, it would read as FR, its true label)
  WriteNpy(dir + "/region.npy", r.shape, r.data.data());
  EXPECT_EQ(Frdp("verify " + dir + quick).code, 1);
  c = Check(dir, "region_labels");
  EXPECT_EQ(c["status"], "fail");
  EXPECT_EQ(c["details"]["label_mismatch"], 2) << c.dump();
  // The other checks read F itself: unchanged.
  EXPECT_EQ(Check(dir, "residual")["status"], "pass");
  EXPECT_EQ(Check(dir, "bound")["status"], "pass");
  fs::remove_all(dir);
}

// The interval bracket stops sweeping once every node's sign is certain (the bound it
// certifies is then looser, and still within the stored one); --interval-tighten sweeps on.
TEST(VerifyInputs, TheIntervalSweepsStopOnceEverySignIsCertainUnlessAskedToTighten) {
  const std::string dir = SolvedAccCoarse("sweeps");
  auto run = [&](const std::string& flags) {
    EXPECT_EQ(Frdp("verify " + dir + " -q --no-simulate " + flags).code, 0);
    return std::pair{Check(dir, "bound"), Check(dir, "certified_fraction")};
  };
  const auto [quick, quick_signs] = run("");
  const auto [tight, tight_signs] = run("--interval-tighten");
  EXPECT_EQ(quick["status"], "pass");
  EXPECT_EQ(tight["status"], "pass");
  EXPECT_EQ(quick_signs["details"]["undecided"], 0);
  EXPECT_EQ(tight_signs["details"]["undecided"], 0);
  const int s_quick = quick["details"]["sweeps"], s_tight = tight["details"]["sweeps"];
  EXPECT_GE(s_quick, 1);
  EXPECT_GT(s_tight, s_quick);
  const double e_quick = quick["details"]["certified_max_error"],
               e_tight = tight["details"]["certified_max_error"];
  EXPECT_LT(e_tight, e_quick);
  EXPECT_LE(e_quick, quick["details"]["tolerance"].get<double>());
  fs::remove_all(dir);
}

// A node with F* = 0 (safe forever, the goal out of reach) stays undecided under any number of
// sweeps: the top-left cell below, walled in by two holes, on a non-slippery lake. The sweeps
// stop once one of them decides nothing more, instead of running to the limit.
TEST(VerifyInputs, AnUndecidableNodeDoesNotKeepTheIntervalSweepsGoing) {
  const std::string dir = ScratchDir("zero");
  fs::create_directories(dir);
  std::ofstream(dir + "/map.txt") << "FHFG\nHFFF\nSFFF\n";
  ASSERT_EQ(Frdp("solve frozen-lake --set map=" + dir + "/map.txt --set slippery=false -q "
                 "--no-figures -o " + dir + "/run")
                .code,
            0);
  auto sweeps = [&](const std::string& flags) {
    Frdp("verify " + dir + "/run -q " + flags);  // certified_fraction fails: 1 of 12 undecided
    EXPECT_EQ(Check(dir + "/run", "certified_fraction")["details"]["undecided"], 1);
    EXPECT_EQ(Check(dir + "/run", "bound")["status"], "pass");
    return Check(dir + "/run", "bound")["details"]["sweeps"].get<int>();
  };
  EXPECT_LE(sweeps(""), 3);
  EXPECT_EQ(sweeps("--interval-tighten --interval-sweeps 20"), 20);
  fs::remove_all(dir);
}

// Beyond 20,000 free nodes self_consistency iterates D^π from F, and stops at a tenth of the
// recomputed residual r instead of at 1e-13: r_π then widens its tolerance
// (r + 3ε + r_π)/(1-γ) by at most a tenth over the a-posteriori bound (r + ε)/(1-γ).
TEST(VerifyInputs, SelfConsistencyIteratesToATenthOfTheResidual) {
  const std::string dir = ScratchDir("fpi");
  ASSERT_EQ(Frdp("solve acc --grid acc-medium -q --no-figures -o " + dir).code, 0);
  ASSERT_EQ(Frdp("verify " + dir + " -q --no-simulate").code, 0);
  const nlohmann::json sc = Check(dir, "self_consistency"), res = Check(dir, "residual");
  EXPECT_EQ(sc["status"], "pass");
  EXPECT_NE(sc["message"].get<std::string>().find("FR-operator iteration"), std::string::npos)
      << sc["message"];
  const double r = res["details"]["recomputed"], r_pi = sc["details"]["fpi_residual"];
  EXPECT_GT(r, 1e-12);
  EXPECT_LE(r_pi, 0.1 * r);
  EXPECT_GT(r_pi, 1e-3 * r);  // it stops there, not at the rounding floor (4x the sweeps)
  EXPECT_LE(sc["details"]["tolerance"].get<double>(),
            1.1 * res["details"]["a_posteriori_bound"].get<double>());
  EXPECT_LE(sc["details"]["distance"].get<double>(), sc["details"]["tolerance"].get<double>());
  fs::remove_all(dir);
}

// The contraction pairs apply D* by the column sweep where the solve's default kernel is it
// (ACC's invariant table), the scalar operator elsewhere (a tabular model): the same ratios
// up to rounding, each at most γ.
TEST(VerifyInputs, TheContractionPairsUseTheSolvesKernelForDStar) {
  const std::string dir = SolvedAccCoarse("contraction");
  ASSERT_EQ(Frdp("verify " + dir + " -q --no-simulate").code, 0);
  const nlohmann::json c = Check(dir, "contraction");
  EXPECT_EQ(c["status"], "pass");
  EXPECT_EQ(c["details"]["bellman_kernel"], "columns");
  EXPECT_EQ(c["details"]["pairs"], 8);
  EXPECT_GT(c["details"]["max_ratio_bellman"].get<double>(), 0.5);
  EXPECT_LE(c["details"]["max_ratio_bellman"].get<double>(), 0.99 + 1e-12);
  fs::remove_all(dir);
  const std::string lake = ScratchDir("lake");
  ASSERT_EQ(Frdp("solve frozen-lake -q --no-figures -o " + lake).code, 0);
  Frdp("verify " + lake + " -q");
  EXPECT_EQ(Check(lake, "contraction")["details"]["bellman_kernel"], "scalar");
  fs::remove_all(lake);
}

// A run with --goal-nodes continue records it, and verify rebuilds its table the same way
// (no goal nodes, the residual and bound hold); a tabular model refuses the option.
TEST(VerifyInputs, ARunWithContinuingGoalNodesIsVerifiedOnTheSameTable) {
  const std::string dir = SolvedAccCoarse("goal-nodes", "--goal-nodes continue");
  std::ifstream in(dir + "/result.json");
  const nlohmann::json r = nlohmann::json::parse(in);
  EXPECT_EQ(r["successors"]["goal_nodes"], "continue");
  EXPECT_EQ(r["nodes"]["goal"], 0);
  EXPECT_EQ(Frdp("verify " + dir + " -q --no-simulate").code, 0);
  EXPECT_EQ(Check(dir, "residual")["status"], "pass");
  const auto bad = Frdp("solve frozen-lake --goal-nodes continue -q -o " + dir + "-fl");
  EXPECT_EQ(bad.code, 2);
  EXPECT_NE(bad.output.find("drop --goal-nodes continue"), std::string::npos) << bad.output;
  EXPECT_FALSE(fs::exists(dir + "-fl"));
  // A config file's value is checked too, naming the file and its table.
  const std::string config = dir + "-bad.toml";
  std::ofstream(config) << "model = \"acc\"\ngrid = \"acc-coarse\"\n[solver]\ngoal_nodes = \"maybe\"\n";
  const auto cfg = Frdp("solve " + config + " -q -o " + dir + "-cfg");
  EXPECT_EQ(cfg.code, 2);
  EXPECT_NE(cfg.output.find("[solver]: goal_nodes must be terminal or continue, got 'maybe'"),
            std::string::npos)
      << cfg.output;
  EXPECT_FALSE(fs::exists(dir + "-cfg"));
  fs::remove(config);
  fs::remove_all(dir);
}

// verify checks its memory estimate (the rebuilt table and its own arrays) before the build:
// a budget below it is refused with the estimate named, exit 2, and no verify.json.
TEST(VerifyInputs, AMemoryBudgetBelowTheEstimateIsRefusedBeforeTheBuild) {
  const std::string dir = SolvedAccCoarse("memory");
  const auto r = Frdp("verify " + dir + " -q --max-memory 1k");
  EXPECT_EQ(r.code, 2) << r.output;
  EXPECT_NE(r.output.find("needs an estimated"), std::string::npos) << r.output;
  EXPECT_FALSE(fs::exists(dir + "/verify.json"));
  EXPECT_EQ(Frdp("verify " + dir + " -q --no-simulate --max-memory 1G").code, 0);
  fs::remove_all(dir);
}

}  // namespace
}  // namespace frdp
