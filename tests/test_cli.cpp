// The command line as a user meets it: what `frdp solve` writes (SPEC §5) and how bad
// input is refused (exit 2, a message naming the problem, no output directory).
#include <gtest/gtest.h>
#include <sys/wait.h>

#include <algorithm>
#include <cmath>
#include <cstdio>
#include <filesystem>
#include <fstream>
#include <iterator>
#include <nlohmann/json.hpp>
#include <sstream>

#include "cli_util.h"
#include "io/npy.h"

namespace fs = std::filesystem;

namespace {

using frdp::test_util::CliResult;
using frdp::test_util::Frdp;

using Cli = frdp::test_util::CliTest;

TEST_F(Cli, SolveWritesResultJsonAndFWhoseShapeMatchesTheAxes) {
  const CliResult r = Frdp("solve acc --grid acc-coarse -q --out " + Out("acc"));
  ASSERT_EQ(r.code, 0) << r.output;
  std::ifstream in(Out("acc/result.json"));
  const nlohmann::json j = nlohmann::json::parse(in);
  const frdp::NpyArray F = frdp::ReadNpy(Out("acc/F.npy"));
  const auto& axes = j["grid"]["axes"];
  ASSERT_EQ(F.shape.size(), axes.size());
  for (size_t d = 0; d < axes.size(); ++d) {
    EXPECT_EQ(F.shape[d], axes[d]["n"].get<std::int64_t>());
    for (const char* key : {"name", "lo", "hi", "n"}) EXPECT_TRUE(axes[d].contains(key)) << key;
  }
  EXPECT_EQ(axes[0]["name"], "ds");
  EXPECT_EQ(axes[1]["name"], "dv");
  for (double v : F.data) {
    EXPECT_GE(v, -1.0);
    EXPECT_LE(v, 1.0);
  }
  EXPECT_GT(j["solver"]["sweeps"].get<int>(), 0);
  EXPECT_LE(j["solver"]["residual"].get<double>(), 1e-9);
  EXPECT_NEAR(j["solver"]["bound"].get<double>(), 99 * j["solver"]["residual"].get<double>(),
              1e-15);
  std::int64_t total = 0;
  for (const char* set : {"fr", "infeasible", "unreachable"})
    total += j["sets"][set]["count"].get<std::int64_t>();
  EXPECT_EQ(total, F.size());
  EXPECT_EQ(j["sets"]["feasible"]["count"].get<std::int64_t>(),
            j["sets"]["fr"]["count"].get<std::int64_t>() +
                j["sets"]["unreachable"]["count"].get<std::int64_t>());
  // The cells by their corners, recounted from F.npy: a cell wholly FR has four FR corners.
  const std::int64_t n0 = F.shape[0], n1 = F.shape[1];
  const double zero_tol = j["sets"]["zero_tol"].get<double>();
  std::int64_t wholly = 0, straddling = 0;
  for (std::int64_t i = 0; i + 1 < n0; ++i)
    for (std::int64_t k = 0; k + 1 < n1; ++k) {
      int fr = 0;
      for (std::int64_t c : {i * n1 + k, i * n1 + k + 1, (i + 1) * n1 + k, (i + 1) * n1 + k + 1})
        fr += F.data[c] > zero_tol;
      wholly += fr == 4;
      straddling += fr > 0 && fr < 4;
    }
  const auto& cells = j["sets"]["cells"];
  EXPECT_EQ(cells["wholly_fr"]["count"].get<std::int64_t>(), wholly);
  EXPECT_EQ(cells["straddling"]["count"].get<std::int64_t>(), straddling);
  EXPECT_EQ(cells["not_fr"]["count"].get<std::int64_t>(),
            (n0 - 1) * (n1 - 1) - wholly - straddling);
  EXPECT_GT(wholly, 0);
  EXPECT_GT(straddling, 0);
  EXPECT_TRUE(j["out_of_box"].contains("faces"));
  EXPECT_TRUE(fs::exists(Out("acc/policy.npy")));
  EXPECT_TRUE(fs::exists(Out("acc/region.npy")));
}

// --kernel picks the risky-Bellman sweep; result.json names the one used, and both reach
// the same F within their bounds.
TEST_F(Cli, KernelOptionChoosesTheSweepAndBothAgree) {
  ExpectRefused("solve acc --grid acc-coarse --kernel fast", "unknown solver kernel 'fast'");
  std::vector<double> F[2];
  double bound[2];
  const char* kernels[2] = {"scalar", "auto"};
  for (int k = 0; k < 2; ++k) {
    const std::string out = Out(kernels[k]);
    const CliResult r = Frdp(std::string("solve acc --grid acc-coarse -q --no-figures --kernel ") +
                             kernels[k] + " --out " + out);
    ASSERT_EQ(r.code, 0) << r.output;
    std::ifstream in(out + "/result.json");
    const nlohmann::json j = nlohmann::json::parse(in);
    const std::string used = j["solver"]["kernel"].get<std::string>();
    if (k == 0) {
      EXPECT_EQ(used, "scalar");
    } else {
      EXPECT_EQ(used.rfind("columns/", 0), 0u) << used;
    }
    F[k] = frdp::ReadNpy(out + "/F.npy").data;
    bound[k] = j["solver"]["bound"].get<double>();
  }
  ASSERT_EQ(F[0].size(), F[1].size());
  for (size_t i = 0; i < F[0].size(); ++i) ASSERT_NEAR(F[0][i], F[1][i], bound[0] + bound[1]) << i;
}

// --precision float32 (and [solver] precision in a config, the same run): F within the sum
// of both certified bounds of the float64 run's, since each is within its bound of F*; a tol
// float32 cannot reach ends with exit 3 (precision_limit) and a bound that still holds; a
// kernel without float32 sweeps is refused, nothing written.
TEST_F(Cli, Float32PrecisionIsCertifiedAgainstTheFloat64RunAndItsLimitsAreHonest) {
  auto solve = [&](const std::string& name, const std::string& args, int code) {
    const CliResult r = Frdp("solve " + args + " -q --no-figures --out " + Out(name));
    EXPECT_EQ(r.code, code) << r.output;
    std::ifstream in(Out(name + "/result.json"));
    return std::make_pair(frdp::ReadNpy(Out(name + "/F.npy")).data,
                          nlohmann::json::parse(in)["solver"]);
  };
  const auto [F64, s64] = solve("f64", "acc --grid acc-coarse", 0);
  const auto [F32, s32] = solve("f32", "acc --grid acc-coarse --precision float32 --tol 1e-6", 0);
  EXPECT_EQ(s64.value("precision", "float64"), "float64");  // the default writes no key
  EXPECT_EQ(s32["precision"], "float32");
  EXPECT_EQ(s32["termination"], "converged");
  const double b = s64["bound"].get<double>() + s32["bound"].get<double>();
  ASSERT_EQ(F32.size(), F64.size());
  double max_diff = 0;
  for (size_t i = 0; i < F64.size(); ++i) max_diff = std::max(max_diff, std::abs(F32[i] - F64[i]));
  EXPECT_LE(max_diff, b);
  EXPECT_GT(max_diff, 0.0);  // the float32 path really ran

  std::ofstream(Out("f32.toml")) << "model = \"acc\"\ngrid = \"acc-coarse\"\n"
                                    "[solver]\nprecision = \"float32\"\ntol = 1e-6\n";
  const auto [Fc, sc] = solve("conf", Out("f32.toml"), 0);
  EXPECT_EQ(Fc, F32);

  const auto [Fl, sl] = solve("limit", "acc --grid acc-coarse --precision float32 --tol 1e-12", 3);
  EXPECT_EQ(sl["termination"], "precision_limit");
  const double bl = sl["bound"].get<double>() + s64["bound"].get<double>();
  EXPECT_GT(sl["bound"].get<double>(), 1e-12 * 0.99 / 0.01);  // not the bound of the tol asked
  for (size_t i = 0; i < F64.size(); ++i) ASSERT_LE(std::abs(Fl[i] - F64[i]), bl) << i;

  const CliResult r = Frdp("solve acc --grid acc-coarse --precision float32 --kernel scalar -q "
                           "--out " + Out("scalar"));
  EXPECT_EQ(r.code, 2) << r.output;
  EXPECT_NE(r.output.find("precision float32 needs the column kernel"), std::string::npos)
      << r.output;
  EXPECT_FALSE(fs::exists(Out("scalar")));
}

// `frdp models` lists every model's actions in the order policy.npy indexes them.
TEST_F(Cli, ModelsListsTheActionsInPolicyIndexOrder) {
  const CliResult r = Frdp("models");
  ASSERT_EQ(r.code, 0) << r.output;
  EXPECT_NE(r.output.find("actions, in policy.npy's index order: u = 0: -1, 1: -0.9, 2: -0.8"),
            std::string::npos)
      << r.output;
  EXPECT_NE(r.output.find("20: 1\n"), std::string::npos) << r.output;
  EXPECT_NE(r.output.find("(T1, T2) = 0: ("), std::string::npos) << r.output;
}

// --interpolation gives the same run as a grid file that names the interpolation.
TEST_F(Cli, InterpolationOptionEqualsAGridFileThatNamesIt) {
  ExpectRefused("solve acc --grid acc-coarse --interpolation cubic",
                "unknown interpolation 'cubic' (expected multilinear or simplex)");
  ExpectRefused("solve frozen-lake --interpolation simplex",
                "model 'frozen-lake' is tabular: its grid has no interpolation");
  std::ifstream in(std::string(FRDP_SOURCE_DIR) + "/grids/acc-coarse.toml");
  std::string text((std::istreambuf_iterator<char>(in)), std::istreambuf_iterator<char>());
  const std::string key = "interpolation = \"multilinear\"";
  ASSERT_NE(text.find(key), std::string::npos);
  text.replace(text.find(key), key.size(), "interpolation = \"simplex\"");
  std::ofstream(Out("simplex.toml")) << text;
  const CliResult a = Frdp(
      "solve acc --grid acc-coarse --interpolation simplex -q --no-figures "
      "--out " +
      Out("flag"));
  ASSERT_EQ(a.code, 0) << a.output;
  const CliResult b =
      Frdp("solve acc --grid " + Out("simplex.toml") + " -q --no-figures --out " + Out("file"));
  ASSERT_EQ(b.code, 0) << b.output;
  std::ifstream ja(Out("flag") + "/result.json");
  const nlohmann::json j = nlohmann::json::parse(ja);
  EXPECT_EQ(j["grid"]["interpolation"], "simplex");
  EXPECT_EQ(j["successors"]["stencil_size"], 3);
  EXPECT_EQ(frdp::ReadNpy(Out("flag") + "/F.npy").data, frdp::ReadNpy(Out("file") + "/F.npy").data);
}

TEST_F(Cli, NumpyLoadsTheArraysWithNoHelp) {
  if (!fs::exists("/usr/bin/python3") ||
      std::system("/usr/bin/python3 -c 'import numpy' >/dev/null 2>&1") != 0)
    GTEST_SKIP() << "Debian's python3-numpy is not installed";
  ASSERT_EQ(Frdp("solve frozen-lake -q --out " + Out("lake")).code, 0);
  const std::string py =
      "import json, numpy as np; d='" + Out("lake") +
      "'; j=json.load(open(d+'/result.json')); F=np.load(d+'/F.npy'); P=np.load(d+'/policy.npy');"
      " assert F.shape == tuple(a['n'] for a in j['grid']['axes']), F.shape;"
      " assert F.dtype == np.float64 and P.dtype == np.int32;"
      " assert F[10, 10] == 1.0 and F.min() >= -1 and F.max() <= 1;"
      " assert np.load(d+'/F_sure.npy').shape == F.shape";
  EXPECT_EQ(std::system(("/usr/bin/python3 -c \"" + py + "\"").c_str()), 0);
}

TEST_F(Cli, ConfigFileSetsGridParamsAndSolver) {
  const CliResult r =
      Frdp(std::string("solve ") + FRDP_TEST_DATA_DIR + "/acc-config.toml -q --out " + Out("c"));
  ASSERT_EQ(r.code, 0) << r.output;
  std::ifstream in(Out("c/result.json"));
  const nlohmann::json j = nlohmann::json::parse(in);
  EXPECT_EQ(j["grid"]["axes"][0]["n"], 41);
  EXPECT_EQ(j["gamma"], 0.95);
  EXPECT_EQ(j["solver"]["method"], "jacobi");
  EXPECT_LE(j["solver"]["residual"].get<double>(), 1e-10);
}

TEST_F(Cli, RerunReplacesAnEarlierRunButNeverForeignFiles) {
  ASSERT_EQ(Frdp("solve frozen-lake -q --out " + Out("r")).code, 0);
  ASSERT_EQ(Frdp("solve frozen-lake -q --set slippery=false --out " + Out("r")).code, 0);
  std::ifstream in(Out("r/result.json"));
  EXPECT_EQ(nlohmann::json::parse(in)["model"]["params"]["slippery"], false);
  fs::create_directories(Out("mine"));
  std::ofstream(Out("mine/notes.txt")) << "keep";
  const CliResult r = Frdp("solve frozen-lake -q --out " + Out("mine"));
  EXPECT_EQ(r.code, 2);
  EXPECT_NE(r.output.find("is not a frdp run directory"), std::string::npos) << r.output;
  EXPECT_TRUE(fs::exists(Out("mine/notes.txt")));
}

// Figures render with rsvg-convert without a single warning (SPEC §7).
void ExpectRendersCleanly(const std::string& svg) {
  ASSERT_TRUE(fs::exists(svg)) << svg;
  if (std::system("command -v rsvg-convert >/dev/null 2>&1") != 0)
    GTEST_SKIP() << "no rsvg-convert";
  const std::string err = svg + ".stderr";
  const int rc = std::system(("rsvg-convert " + svg + " -o " + svg + ".png 2>" + err).c_str());
  EXPECT_EQ(rc, 0) << svg;
  EXPECT_EQ(fs::file_size(err), 0u) << svg;
}

TEST_F(Cli, SolveWritesFiguresThatRenderCleanly) {
  ASSERT_EQ(Frdp("solve acc --grid acc-coarse -q --out " + Out("acc")).code, 0);
  ExpectRendersCleanly(Out("acc/figures/F.svg"));
  ExpectRendersCleanly(Out("acc/figures/convergence.svg"));
  ASSERT_EQ(Frdp("solve frozen-lake -q --set map=gym-4x4 --out " + Out("lake")).code, 0);
  ExpectRendersCleanly(Out("lake/figures/F.svg"));
  ExpectRendersCleanly(Out("lake/figures/F_sure.svg"));
}

TEST_F(Cli, PlotDrawsSlicesAndProjectionsOfHigherDimensionalRuns) {
  const std::string grid = Out("quad.toml");
  std::ofstream(grid)
      << "model = \"quad-hover\"\ninterpolation = \"simplex\"\n"
         "[[axis]]\nname = \"x\"\nn = 7\n[[axis]]\nname = \"z\"\nn = 7\n"
         "[[axis]]\nname = \"xdot\"\nn = 3\n[[axis]]\nname = \"zdot\"\nn = 3\n"
         "[[axis]]\nname = \"theta\"\nn = 3\n[[axis]]\nname = \"thetadot\"\nn = 3\n";
  ASSERT_EQ(Frdp("solve quad-hover --grid " + grid + " --no-figures -q --out " + Out("q")).code, 0);
  EXPECT_FALSE(fs::exists(Out("q/figures")));
  const CliResult r = Frdp("plot " + Out("q") + " --slice theta=0.2 --out " + Out("fig"));
  ASSERT_EQ(r.code, 0) << r.output;
  ExpectRendersCleanly(Out("fig/F.svg"));
  std::ifstream in(Out("fig/F.svg"));
  const std::string svg((std::istreambuf_iterator<char>(in)), {});
  EXPECT_NE(svg.find("theta = 0.25"), std::string::npos) << "slice snaps to the nearest node";
  EXPECT_EQ(Frdp("plot " + Out("q") + " --project-max --axes x,z --out " + Out("fig2")).code, 0);
  ExpectRendersCleanly(Out("fig2/F.svg"));
  const CliResult bad = Frdp("plot " + Out("q") + " --slice yaw=0 --out " + Out("fig3"));
  EXPECT_EQ(bad.code, 2);
  EXPECT_NE(bad.output.find("unknown axis 'yaw'"), std::string::npos) << bad.output;
  EXPECT_FALSE(fs::exists(Out("fig3")));
}

TEST_F(Cli, PlotOfAnFrpiRunDrawsIterationsAgainstFpiAndRegionSizes) {
  ASSERT_EQ(Frdp("frpi acc --grid acc-coarse -q --out " + Out("f")).code, 0);
  const CliResult r = Frdp("plot " + Out("f") + " --out " + Out("fig"));
  ASSERT_EQ(r.code, 0) << r.output;
  ExpectRendersCleanly(Out("fig/frpi_vs_fpi.svg"));
  ExpectRendersCleanly(Out("fig/region_sizes.svg"));
  std::ifstream in(Out("fig/frpi_vs_fpi.svg"));
  const std::string svg((std::istreambuf_iterator<char>(in)), {});
  EXPECT_NE(svg.find("FRPI iteration 0"), std::string::npos);
  EXPECT_NE(svg.find("FPI sweep 1:"), std::string::npos);
  EXPECT_NE(svg.find("maximum FR region"), std::string::npos);
}

// The tabular learners' exported regions check against the exact F* with a report. Without slip, a
// learned region can only be wrong by missing states: a state that Q-learning labels FR was reached
// from safely, so none is truly infeasible.
TEST_F(Cli, FrozenLakeLearnersRegionsCheckAgainstTheExactFStar) {
  ASSERT_EQ(
      Frdp("solve frozen-lake --set map=gym-4x4 --set slippery=false -q --out " + Out("truth"))
          .code,
      0);
  for (const char* learner : {"penalty", "fpi", "frpi"}) {
    const std::string dir = Out(std::string("learn-") + learner);
    const CliResult l =
        Frdp(std::string("learn frozen-lake --learner ") + learner +
             " --episodes 5000 --seed 7 --set map=gym-4x4 --set slippery=false -o " + dir);
    ASSERT_EQ(l.code, 0) << l.output;
    const CliResult c = Frdp("check --truth " + Out("truth") + " --learned " + dir +
                             "/region.npy --report " + dir + "/check.json -q");
    ASSERT_EQ(c.code, 0) << learner << ": " << c.output;
    std::ifstream in(dir + "/check.json");
    const nlohmann::json rep = nlohmann::json::parse(in);
    const double iou = rep["metrics"]["iou"].get<double>();
    EXPECT_GT(iou, 0.0) << learner;
    EXPECT_LE(iou, 1.0) << learner;
    EXPECT_EQ(rep["metrics"]["unsafe_inclusion"].get<double>(), 0.0) << learner;
  }
}

TEST_F(Cli, UnknownModelIsRefusedWithTheKnownNames) {
  ExpectRefused("solve acd", "unknown model 'acd' (known: acc, quad-hover");
}

TEST_F(Cli, UnknownGridIsRefused) {
  ExpectRefused("solve acc --grid acc-huge", "unknown grid 'acc-huge'");
}

TEST_F(Cli, UnknownParameterIsRefused) {
  ExpectRefused("solve acc --grid acc-coarse --set gamm=0.9", "unknown parameter 'gamm'");
}

TEST_F(Cli, IllTypedParameterIsRefused) {
  ExpectRefused("solve acc --grid acc-coarse --set gamma=high",
                "parameter 'gamma' expects a number, got 'high'");
  ExpectRefused("solve acc --grid acc-coarse --set gamma=1.5", "gamma must be in (0, 1)");
}

TEST_F(Cli, MalformedTomlIsRefusedWithFileAndLine) {
  ExpectRefused(std::string("solve ") + FRDP_TEST_DATA_DIR + "/malformed.toml",
                "malformed.toml:2:");
}

TEST_F(Cli, GridBeyondMemoryIsRefusedWithTheEstimate) {
  ExpectRefused(std::string("solve acc --grid ") + FRDP_TEST_DATA_DIR + "/huge-grid.toml",
                "needs an estimated");
  // An explicit budget below acc-medium's estimate (2.9 MB).
  ExpectRefused("solve acc --grid acc-medium --max-memory 1M", "but only 1.0 MB is available");
}

TEST_F(Cli, GridForAnotherModelIsRefused) {
  ExpectRefused("solve quad-hover --grid acc-coarse", "grid is for model 'acc', not 'quad-hover'");
}

TEST_F(Cli, HelpDocumentsEveryCommand) {
  const CliResult r = Frdp("--help");
  EXPECT_EQ(r.code, 0);
  for (const char* cmd : {"solve", "models", "grids", "plot"})
    EXPECT_NE(r.output.find(cmd), std::string::npos);
  const CliResult s = Frdp("solve --help");
  EXPECT_EQ(s.code, 0);
  for (const char* opt : {"--grid", "--set", "--out", "--tol", "--method", "--max-memory"})
    EXPECT_NE(s.output.find(opt), std::string::npos) << opt;
}

TEST_F(Cli, ModelsAndGridsAreListed) {
  const CliResult m = Frdp("models");
  EXPECT_EQ(m.code, 0);
  EXPECT_NE(m.output.find("u_max"), std::string::npos);
  EXPECT_NE(m.output.find("frozen-lake"), std::string::npos);
  const CliResult g = Frdp("grids");
  EXPECT_EQ(g.code, 0);
  for (const char* name : {"acc-coarse", "acc-fine", "quad-hover-coarse", "quad-hover-fine",
                           "quad-track-coarse", "quad-track-fine", "unicycle-fine"})
    EXPECT_NE(g.output.find(name), std::string::npos) << name;
}

// Model files: `frdp solve path/to/model.toml` treats a file model like a built-in one, and its
// runs reload from the text result.json records.
std::string Example(const std::string& name) {
  return std::string(FRDP_SOURCE_DIR) + "/models/examples/" + name;
}

TEST_F(Cli, SolveTreatsAModelFileLikeABuiltInModelAndRunsReloadWithoutTheFile) {
  const std::string model = Out("my-unicycle.toml");
  fs::copy_file(Example("unicycle.toml"), model);
  const CliResult r = Frdp("solve " + model + " -q --out " + Out("u"));
  ASSERT_EQ(r.code, 0) << r.output;
  std::ifstream in(Out("u/result.json"));
  const nlohmann::json j = nlohmann::json::parse(in);
  EXPECT_EQ(j["model"]["name"], "unicycle");
  EXPECT_EQ(j["model"]["file"], model);
  EXPECT_NE(j["model"]["file_text"].get<std::string>().find("[dynamics]"), std::string::npos);
  EXPECT_EQ(j["grid"]["name"], "unicycle-coarse");  // the file's inline [grid]
  EXPECT_EQ(j["grid"]["axes"][2]["periodic"], true);
  EXPECT_EQ(j["integrator"]["drift_free_axes"], nlohmann::json::array({0, 1}));
  EXPECT_GT(j["sets"]["fr"]["count"].get<std::int64_t>(), 0);
  EXPECT_GT(j["sets"]["infeasible"]["count"].get<std::int64_t>(), 0);
  // The model file is gone: `frdp plot` rebuilds the model from result.json.
  fs::remove(model);
  const CliResult p = Frdp("plot " + Out("u") + " --slice theta=1.57 --out " + Out("fig"));
  ASSERT_EQ(p.code, 0) << p.output;
  ExpectRendersCleanly(Out("u/figures/F.svg"));
  ExpectRendersCleanly(Out("fig/F.svg"));
}

TEST_F(Cli, ConfigFileMayNameAModelFileBesideIt) {
  fs::create_directories(Out("cfg/m"));
  fs::copy_file(Example("acc.toml"), Out("cfg/m/acc.toml"));
  std::ofstream(Out("cfg/run.toml"))
      << "model = \"m/acc.toml\"\n[grid]\n[[grid.axis]]\nname = \"ds\"\n"
         "n = 41\n[[grid.axis]]\nname = \"dv\"\nn = 21\n"
         "[params]\nu_max = 2.0\n";
  const CliResult r =
      Frdp("solve " + Out("cfg/run.toml") + " -q --set num_actions=5 --out " + Out("c"));
  ASSERT_EQ(r.code, 0) << r.output;
  std::ifstream in(Out("c/result.json"));
  const nlohmann::json j = nlohmann::json::parse(in);
  EXPECT_EQ(j["grid"]["axes"][0]["n"], 41);
  EXPECT_EQ(j["model"]["params"]["u_max"], 2.0);
  EXPECT_EQ(j["actions"], nlohmann::json::parse("[[-2.0], [-1.0], [0.0], [1.0], [2.0]]"));
  EXPECT_EQ(j["model"]["file"], Out("cfg/m/acc.toml"));
}

TEST_F(Cli, ModelFileWithANaNAtANodeIsRefusedNamingTheNode) {
  ExpectRefused(
      std::string("solve ") + FRDP_TEST_DATA_DIR + "/model-nan.toml",
      "model-nan.toml:21: [dynamics] q = \"u*sqrt(p)\" is NaN at the grid node (p = -1, q = -1) "
      "with action (u = -1)");
}

TEST_F(Cli, ModelFileWithAnUnknownSymbolIsRefusedWithFileAndLine) {
  ExpectRefused(
      std::string("solve ") + FRDP_TEST_DATA_DIR + "/model-unknown-symbol.toml",
      "model-unknown-symbol.toml:20: [dynamics] q = \"u*sqrt(abs(pp))\": unknown symbol 'pp'");
  ExpectRefused("solve " + Example("acc.toml") + " --set u_max=-1",
                "input 'u' has lo = 1 above hi = -1");
}

// Absent flags take the options structs' defaults; a given value is always used, so a
// value the struct's IsValid refuses is refused (exit 2, naming the field, nothing written).
TEST_F(Cli, ZeroTolIsRefusedNotReplacedByTheDefault) {
  ExpectRefused("solve acc --grid acc-coarse --tol 0",
                "solver options: tol must be a finite number > 0, got 0");
}

TEST_F(Cli, ZeroMaxSweepsIsRefusedNotReplacedByTheDefault) {
  ExpectRefused("solve acc --grid acc-coarse --max-sweeps 0",
                "solver options: max_sweeps must be >= 1, got 0");
}

TEST_F(Cli, ZeroRtolIsRefusedNotReplacedByTheDefault) {
  ExpectRefused("solve acc --grid acc-coarse --rtol 0",
                "integrator options: rtol must be a finite number > 0, got 0");
}

TEST_F(Cli, ZeroAtolIsRefusedNotReplacedByTheDefault) {
  ExpectRefused("solve acc --grid acc-coarse --atol 0",
                "integrator options: atol must be a finite number > 0, got 0");
}

TEST_F(Cli, ZeroThreadsIsRefusedNotReplacedByAllCores) {
  ExpectRefused("solve acc --grid acc-coarse --threads 0", "--threads must be >= 1, got 0");
  const CliResult v = Frdp("verify " + Out("nowhere") + " --threads 0");
  EXPECT_EQ(v.code, 2) << v.output;
  EXPECT_NE(v.output.find("--threads must be >= 1, got 0"), std::string::npos) << v.output;
}

TEST_F(Cli, EmptyMethodSemanticsKernelTableOrMemoryAreRefused) {
  ExpectRefused("solve acc --grid acc-coarse --method ''", "unknown method ''");
  ExpectRefused("solve acc --grid acc-coarse --semantics ''", "unknown semantics ''");
  ExpectRefused("solve acc --grid acc-coarse --kernel ''", "unknown solver kernel ''");
  ExpectRefused("solve acc --grid acc-coarse --table ''", "''");
  ExpectRefused("solve acc --grid acc-coarse --max-memory ''", "--max-memory is empty");
}

TEST_F(Cli, EmptyCheckReportOrFigurePathIsRefusedNotIgnored) {
  for (const char* option : {"--report", "--figure"}) {
    const CliResult r =
        Frdp("check --truth " + Out("t") + " --learned " + Out("l.npy") + " " + option + " ''");
    EXPECT_EQ(r.code, 2) << r.output;
    EXPECT_NE(r.output.find(std::string(option) + " is empty"), std::string::npos) << r.output;
  }
  EXPECT_TRUE(fs::is_empty(dir_));
}

TEST_F(Cli, ConfigFileValuesFollowTheSameRule) {
  const fs::path config = fs::temp_directory_path() / "frdp-cli-zero-tol.toml";
  for (const char* section : {"[solver]\ntol = 0", "[solver]\nmax_sweeps = 0",
                              "[integrator]\nrtol = 0", "[integrator]\natol = 0"}) {
    std::ofstream(config) << "model = \"acc\"\ngrid = \"acc-coarse\"\n" << section << "\n";
    const std::string field = std::string(section).substr(std::string(section).find('\n') + 1);
    ExpectRefused("solve " + config.string(), field.substr(0, field.find(' ')) + " must be");
  }
  fs::remove(config);
}

TEST_F(Cli, HelpShowsTheOptionsStructsDefaults) {
  const CliResult s = Frdp("solve --help");
  EXPECT_EQ(s.code, 0);
  for (const char* text :
       {"(default gauss-seidel)", "(default 1e-09)", "(default 1000000)", "(default expected)",
        "(default auto)", "(default 1e-10)", "(default 1e-12)"})
    EXPECT_NE(s.output.find(text), std::string::npos) << text;
}

// `frdp plot --slice` and `frdp check --slice` read the same specs as the same slice: named
// axes at their nearest node, every other hidden axis at its node nearest 0 (here theta's
// node 1 = 0 on [-0.25, 0.75], not its middle node 0.25).
TEST_F(Cli, PlotAndCheckShareOneSliceSyntaxAndMeaning) {
  const std::string grid = Out("quad.toml");
  std::ofstream(grid) << "model = \"quad-hover\"\ninterpolation = \"simplex\"\n"
                         "[[axis]]\nname = \"x\"\nn = 5\n[[axis]]\nname = \"z\"\nn = 5\n"
                         "[[axis]]\nname = \"xdot\"\nn = 3\n[[axis]]\nname = \"zdot\"\nn = 3\n"
                         "[[axis]]\nname = \"theta\"\nlo = -0.25\nhi = 0.75\nn = 5\n"
                         "[[axis]]\nname = \"thetadot\"\nn = 3\n";
  ASSERT_EQ(Frdp("solve quad-hover --grid " + grid + " --no-figures -q --out " + Out("q")).code, 0);
  std::ifstream rin(Out("q/result.json"));
  const nlohmann::json axes = nlohmann::json::parse(rin)["grid"]["axes"];
  const auto fmt = [](double v) {
    std::ostringstream os;
    os.precision(4);
    os << v;
    return os.str();
  };
  int k = 0;
  for (const std::string spec :
       {"", " --slice xdot=0.4", " --slice zdot=-1,thetadot=0.6", " --slice x=0.1,theta=0.22"}) {
    const std::string fig = Out("fig" + std::to_string(k)), rep = Out("r" + std::to_string(k));
    ++k;
    const CliResult p = Frdp("plot " + Out("q") + spec + " --out " + fig);
    ASSERT_EQ(p.code, 0) << spec << "\n" << p.output;
    const CliResult c = Frdp("check --truth " + Out("q") + " --learned " + Out("q/F.npy") + spec +
                             " --report " + rep + " -q");
    ASSERT_EQ(c.code, 0) << spec << "\n" << c.output;
    std::ifstream sin(fig + "/F.svg");
    const std::string svg((std::istreambuf_iterator<char>(sin)), {});
    std::ifstream cin(rep);
    const nlohmann::json slice = nlohmann::json::parse(cin)["slices"][0];
    std::string want = "slice: ";
    for (const auto& a : axes) {
      const std::string name = a["name"];
      if (!slice["fixed"].contains(name)) continue;
      want += (want.size() > 7 ? ", " : "") + name + " = " +
              fmt(slice["fixed"][name]["value"].get<double>());
    }
    EXPECT_NE(svg.find(want + "<"), std::string::npos) << spec << ": plot does not show " << want;
    if (spec.empty()) {
      EXPECT_EQ(slice["axes"], nlohmann::json({"x", "z"}));
      EXPECT_EQ(slice["fixed"]["theta"]["node"], 1) << "the node nearest 0, not the middle node";
      EXPECT_EQ(slice["fixed"]["theta"]["value"], 0.0);
    }
  }
  // Bad input names the axis, in both commands.
  for (const std::string& cmd :
       {"plot " + Out("q") + " --out " + Out("bad"),
        "check --truth " + Out("q") + " --learned " + Out("q/F.npy") + " --report " + Out("bad")}) {
    for (const auto& [spec, needle] :
         {std::pair{"yaw=0", "unknown axis 'yaw'"}, std::pair{"theta=abc", "theta = 'abc'"},
          std::pair{"theta=0.9", "theta = 0.9 is outside [-0.25, 0.75]"},
          std::pair{"x", "'x' is not axis=value"}}) {
      const CliResult r = Frdp(cmd + " --slice " + spec);
      EXPECT_EQ(r.code, 2) << cmd << " --slice " << spec << "\n" << r.output;
      EXPECT_NE(r.output.find(needle), std::string::npos) << r.output;
      EXPECT_FALSE(fs::exists(Out("bad")));
    }
  }
}

}  // namespace
