// Warm starts (`frdp solve --warm-start RUN`): D* is a γ-contraction (paper eq. 9), so a sweep
// started anywhere reaches the same fixed point, and the certificate ‖F - F*‖∞ ≤ γ/(1-γ)·r
// holds whatever the start. Checked: a warm start from a coarse run and a random start agree
// with the cold start within the sum of their bounds on every node, with the same sets, on
// both sweep kernels; runs of another model or state box are refused, naming the difference.
#include <gtest/gtest.h>
#include <unistd.h>

#include <filesystem>
#include <fstream>
#include <nlohmann/json.hpp>
#include <random>

#include "analysis/solve_run.h"
#include "analysis/warm_start.h"
#include "common/error.h"
#include "io/npy.h"
#include "solver_cases.h"

namespace frdp {
namespace {

namespace fs = std::filesystem;
using namespace solver_cases;

class WarmStartRuns : public ::testing::Test {
 protected:
  static void SetUpTestSuite() {
    // One directory per process: ctest runs this suite's tests as parallel processes.
    dir_ = fs::temp_directory_path() / ("frdp_test_warm_start-" + std::to_string(getpid()));
    fs::remove_all(dir_);
    fs::create_directories(dir_);
    Solve("acc-coarse", "coarse");
  }
  static void TearDownTestSuite() { fs::remove_all(dir_); }
  static analysis::SolveReport Solve(const std::string& grid, const std::string& out,
                                     std::optional<std::string> warm = std::nullopt,
                                     std::optional<std::string> kernel = std::nullopt,
                                     const std::string& model = "acc",
                                     std::optional<std::string> max_memory = std::nullopt) {
    analysis::ProblemArgs a;
    a.model_or_config = model;
    a.max_memory = max_memory;
    if (!grid.empty()) a.grid = grid;
    a.out = (dir_ / out).string();
    a.kernel = kernel;
    a.quiet = true;
    return analysis::RunSolve(a, {.figures = false, .warm_start = warm});
  }
  static std::string Path(const std::string& run) { return (dir_ / run).string(); }
  static nlohmann::json Result(const std::string& run) {
    std::ifstream in(dir_ / run / "result.json");
    return nlohmann::json::parse(in);
  }
  static fs::path dir_;
};
fs::path WarmStartRuns::dir_;

TEST_F(WarmStartRuns, ReachesTheColdStartsFixedPointAndSetsOnBothKernels) {
  for (const std::string kernel : {"columns", "scalar"}) {
    const auto cold = Solve("acc-medium", "cold-" + kernel, std::nullopt, kernel);
    const auto warm = Solve("acc-medium", "warm-" + kernel, Path("coarse"), kernel);
    ASSERT_EQ(cold.summary.termination, Termination::kConverged);
    ASSERT_EQ(warm.summary.termination, Termination::kConverged);
    const NpyArray Fc = ReadNpy(Path("cold-" + kernel) + "/F.npy");
    const NpyArray Fw = ReadNpy(Path("warm-" + kernel) + "/F.npy");
    ASSERT_EQ(Fc.shape, Fw.shape);
    const double tol = cold.summary.bound + warm.summary.bound;
    for (std::int64_t i = 0; i < Fc.size(); ++i) ASSERT_NEAR(Fc.data[i], Fw.data[i], tol) << i;
    const NpyArray rc = ReadNpy(Path("cold-" + kernel) + "/region.npy");
    const NpyArray rw = ReadNpy(Path("warm-" + kernel) + "/region.npy");
    EXPECT_EQ(rc.data, rw.data) << kernel;
    EXPECT_EQ(cold.regions.fr.count, warm.regions.fr.count);
    EXPECT_EQ(cold.regions.infeasible.count, warm.regions.infeasible.count);
    const nlohmann::json w = Result("warm-" + kernel)["warm_start"];
    EXPECT_EQ(w["grid"], "acc-coarse");
    EXPECT_EQ(w["nodes"], 201 * 101);
    EXPECT_TRUE(w["params_differ"].empty());
    EXPECT_FALSE(Result("cold-" + kernel).contains("warm_start"));
  }
}

// The coarse run's F, interpolated, reproduces it on the coarse grid's own nodes (up to the
// rounding of a node's fractional cell coordinate).
TEST_F(WarmStartRuns, InterpolatedStartEqualsTheRunOnItsOwnNodes) {
  analysis::ProblemArgs a;
  a.model_or_config = "acc";
  a.grid = "acc-coarse";
  const analysis::Problem p = analysis::ResolveProblem(a);
  const analysis::WarmStart w = analysis::LoadWarmStart(p, Path("coarse"));
  const std::vector<double> v = w.OnNodes(p.grid);
  ASSERT_EQ(v.size(), w.F.size());
  for (size_t i = 0; i < v.size(); ++i) ASSERT_NEAR(v[i], w.F[i], 1e-12) << i;
}

TEST(WarmStart, AnyStartReachesTheFixedPointWithinTheBounds) {
  const auto model = Make("acc");
  const Grid g = LoadGrid("acc-coarse", *model);
  const SuccessorTable t = TableOf(*model, &g);
  Progress quiet(false);
  const SolverOptions opt;
  const FrSolution cold = SolveRiskyBellman(t, model->gamma(), opt, quiet);
  std::mt19937 rng(3);
  std::uniform_real_distribution<double> u(-1, 1);
  std::vector<double> start(t.num_nodes());
  for (double& v : start) v = u(rng);
  const FrSolution hot = SolveRiskyBellman(t, model->gamma(), opt, quiet, start);
  ASSERT_EQ(hot.summary.termination, Termination::kConverged);
  const double tol = cold.summary.bound + hot.summary.bound;
  for (std::int64_t i = 0; i < t.num_nodes(); ++i) ASSERT_NEAR(cold.F[i], hot.F[i], tol) << i;
  EXPECT_EQ(cold.policy.size(), hot.policy.size());
  start.pop_back();
  EXPECT_THROW(SolveRiskyBellman(t, model->gamma(), opt, quiet, start), UserError);
}

// A warm start holds the earlier run's F and the start on the fine nodes beside the table
// and the solve: the estimate counts them (8 bytes each), and a limit between the cold and
// the warm estimate lets the cold solve run and refuses the warm one before the table is built.
TEST_F(WarmStartRuns, TheEstimateCountsTheStartArraysAndALimitBelowItRefusesTheWarmSolve) {
  Solve("acc-medium", "cold-estimate");
  Solve("acc-medium", "warm-estimate", Path("coarse"));
  const double cold = Result("cold-estimate")["memory_estimate_bytes"].get<double>();
  const double warm = Result("warm-estimate")["memory_estimate_bytes"].get<double>();
  const double held = 8.0 * (201 * 101 + 401 * 201);  // acc-coarse's F, acc-medium's start
  EXPECT_DOUBLE_EQ(warm, cold + held);
  const std::string limit = std::to_string(static_cast<long long>(cold + held / 2));
  Solve("acc-medium", "cold-limited", std::nullopt, std::nullopt, "acc", limit);
  EXPECT_TRUE(fs::exists(dir_ / "cold-limited" / "F.npy"));
  try {
    Solve("acc-medium", "warm-limited", Path("coarse"), std::nullopt, "acc", limit);
    FAIL() << "a warm solve above the limit ran";
  } catch (const UserError& e) {
    EXPECT_NE(std::string(e.what()).find("acc-medium"), std::string::npos) << e.what();
  }
  EXPECT_FALSE(fs::exists(dir_ / "warm-limited"));
}

TEST_F(WarmStartRuns, RefusesARunOfAnotherModel) {
  Solve("", "lake", std::nullopt, std::nullopt, "frozen-lake");
  try {
    Solve("acc-medium", "refused", Path("lake"));
    FAIL();
  } catch (const UserError& e) {
    EXPECT_NE(std::string(e.what()).find("is of model 'frozen-lake', this solve is of 'acc'"),
              std::string::npos)
        << e.what();
  }
  EXPECT_FALSE(fs::exists(dir_ / "refused"));
}

TEST_F(WarmStartRuns, RefusesARunOfAnotherStateBox) {
  const fs::path grid = dir_ / "small-box.toml";
  std::ofstream(grid) << "model = \"acc\"\n[[axis]]\nname = \"ds\"\nlo = -8.0\nhi = 8.0\nn = 81\n"
                         "[[axis]]\nname = \"dv\"\nn = 51\n";
  Solve(grid.string(), "small-box");
  try {
    Solve("acc-medium", "refused", Path("small-box"));
    FAIL();
  } catch (const UserError& e) {
    const std::string msg = e.what();
    EXPECT_NE(msg.find("has another state box: its axis 0 is 'ds' [-8, 8]"), std::string::npos)
        << msg;
    EXPECT_NE(msg.find("this grid's is 'ds' [-10, 10]"), std::string::npos) << msg;
  }
  EXPECT_FALSE(fs::exists(dir_ / "refused"));
}

}  // namespace
}  // namespace frdp
