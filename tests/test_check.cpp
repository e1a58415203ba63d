// frdp check as a user meets it: truth runs are made with `frdp solve ... -q --out TMP`, the
// learned files are written here, and every expected metric is counted here independently of
// src/check (the definitions are in check/check.h).
#include <gtest/gtest.h>
#include <sys/wait.h>
#include <unistd.h>

#include <cmath>
#include <cstdio>
#include <filesystem>
#include <fstream>
#include <limits>
#include <nlohmann/json.hpp>

#include "check/check.h"
#include "cli_util.h"
#include "common/error.h"
#include "io/npy.h"

namespace fs = std::filesystem;

namespace {

using frdp::test_util::CliResult;
using frdp::test_util::Frdp;

nlohmann::json ReadJson(const std::string& path) {
  std::ifstream in(path);
  return nlohmann::json::parse(in);
}

void WriteText(const std::string& path, const std::string& text) { std::ofstream(path) << text; }

// A truth run and its F, as numpy.load would see them.
struct TruthRun {
  std::string dir;
  std::vector<std::int64_t> shape;
  std::vector<double> F;
  double b = 0;  // zero tolerance (certified bound)
};

class Check : public ::testing::Test {
 protected:
  void SetUp() override {
    dir_ = fs::temp_directory_path() /
           ("frdp-check-" + std::to_string(getpid()) + "-" +
            ::testing::UnitTest::GetInstance()->current_test_info()->name());
    fs::remove_all(dir_);
    fs::create_directories(dir_);
  }
  void TearDown() override { fs::remove_all(dir_); }
  std::string Out(const std::string& name) const { return (dir_ / name).string(); }

  TruthRun Solve(const std::string& name, const std::string& args) {
    TruthRun r;
    r.dir = Out(name);
    const CliResult s = Frdp("solve " + args + " -q --out " + r.dir);
    EXPECT_EQ(s.code, 0) << s.output;
    const frdp::NpyArray F = frdp::ReadNpy(r.dir + "/F.npy");
    r.shape = F.shape;
    r.F = F.data;
    r.b = ReadJson(r.dir + "/result.json")["sets"]["zero_tol"].get<double>();
    return r;
  }
  TruthRun Acc() { return Solve("acc", "acc --grid acc-coarse"); }
  TruthRun Lake() { return Solve("lake", "frozen-lake"); }

  std::string Npy(const std::string& name, const std::vector<std::int64_t>& shape,
                  const std::vector<double>& v) {
    frdp::WriteNpy(Out(name), shape, v.data());
    return Out(name);
  }
  // Exit 2, the message names `file` and contains `problem`, and neither the report nor the
  // figure was written.
  void ExpectRefused(const std::string& args, const std::string& file, const std::string& problem) {
    const CliResult r =
        Frdp("check " + args + " --report " + Out("report.json") + " --figure " + Out("fig.svg"));
    EXPECT_EQ(r.code, 2) << r.output;
    EXPECT_NE(r.output.find(file), std::string::npos) << "message does not name " << file << ":\n"
                                                      << r.output;
    EXPECT_NE(r.output.find(problem), std::string::npos) << r.output;
    EXPECT_FALSE(fs::exists(Out("report.json")));
    EXPECT_FALSE(fs::exists(Out("fig.svg")));
  }
  fs::path dir_;
};

// The expected metrics, counted from the definitions: T = {F > b}, I = {F < -b}, L = learned.
struct Expected {
  std::int64_t T = 0, I = 0, L = 0, LT = 0, LI = 0, U = 0;
  double iou() const { return double(LT) / double(U); }
  double unsafe() const { return double(LI) / double(L); }
  double missed() const { return double(T - LT) / double(T); }
};
Expected Count(const TruthRun& r, const std::vector<double>& learned_value, bool cost = false) {
  Expected e;
  for (size_t i = 0; i < r.F.size(); ++i) {
    const bool t = r.F[i] > r.b, inf = r.F[i] < -r.b;
    const bool l = cost ? learned_value[i] <= 0 : learned_value[i] > 0;
    e.T += t, e.I += inf, e.L += l, e.LT += l && t, e.LI += l && inf, e.U += l || t;
  }
  return e;
}

void ExpectMetrics(const nlohmann::json& rep, const Expected& e) {
  EXPECT_EQ(rep["counts"]["truth_region"], e.T);
  EXPECT_EQ(rep["counts"]["learned_region"], e.L);
  EXPECT_EQ(rep["counts"]["intersection"], e.LT);
  EXPECT_EQ(rep["counts"]["union"], e.U);
  EXPECT_EQ(rep["counts"]["unsafe"], e.LI);
  // Ratios of the same integers: equal to the last bit.
  EXPECT_EQ(rep["metrics"]["iou"].get<double>(), e.iou());
  EXPECT_EQ(rep["metrics"]["unsafe_inclusion"].get<double>(), e.unsafe());
  EXPECT_EQ(rep["metrics"]["missed_fraction"].get<double>(), e.missed());
}

TEST_F(Check, TruthAgainstItselfHasIouOneNoUnsafeInclusionHausdorffZeroAndPasses) {
  const TruthRun acc = Acc();
  const CliResult r = Frdp("check --truth " + acc.dir + " --learned " + acc.dir +
                           "/F.npy --min-iou 1 --max-unsafe 0 --max-hausdorff 0 --report " +
                           Out("r.json") + " --figure " + Out("f.svg"));
  ASSERT_EQ(r.code, 0) << r.output;
  const nlohmann::json rep = ReadJson(Out("r.json"));
  EXPECT_EQ(rep["metrics"]["iou"], 1.0);
  EXPECT_EQ(rep["metrics"]["unsafe_inclusion"], 0.0);
  EXPECT_EQ(rep["metrics"]["missed_fraction"], 0.0);
  EXPECT_EQ(rep["metrics"]["hausdorff"], 0.0);
  EXPECT_EQ(rep["verdict"], "pass");
  ASSERT_EQ(rep["slices"].size(), 1u);
  EXPECT_EQ(rep["slices"][0]["axes"], nlohmann::json({"ds", "dv"}));
  EXPECT_GT(rep["slices"][0]["truth_curves"]["count"].get<int>(), 0);
  EXPECT_EQ(rep["checks"].size(), 3u);
  // Volumes: node count × cell volume (0.1 m × 0.1 m/s).
  EXPECT_NEAR(rep["volumes"]["truth_region"].get<double>(),
              rep["counts"]["truth_region"].get<double>() * 0.01, 1e-9);
  std::ifstream svg(Out("f.svg"));
  const std::string text((std::istreambuf_iterator<char>(svg)), {});
  EXPECT_NE(text.find("<svg"), std::string::npos);
  EXPECT_NE(text.find("truth boundary"), std::string::npos);
  EXPECT_NE(text.find("unsafe inclusion"), std::string::npos);
  if (std::system("command -v rsvg-convert >/dev/null 2>&1") == 0) {
    EXPECT_EQ(std::system(("rsvg-convert -o " + Out("f.png") + " " + Out("f.svg")).c_str()), 0);
  }
}

// Learned = truth shifted by k nodes along Δs. On acc-coarse the box edge Δs = 10 would cut
// the shifted boundary (its vertex sits on the edge), so the truth grid is widened to
// Δs ∈ [-12, 12] at the same spacing: nodes beyond |Δs| = 10 violate (F = -1) and the whole
// boundary stays inside the box after the shift. The shifted curves are then the truth's
// curves translated by (k·h, 0): d_H ≤ k·h exactly, and the vertical stretch along Δs = 10
// (where the constraint cuts the FR region) keeps it within the contour resolution h/2 of k·h.
TEST_F(Check, ShiftedTruthReportsTheCountedIouUnsafeMissedAndHausdorffOfKCells) {
  WriteText(Out("wide.toml"),
            "model = \"acc\"\n[[axis]]\nname = \"ds\"\nlo = -12.0\nhi = 12.0\nn = 241\n"
            "[[axis]]\nname = \"dv\"\nlo = -5.0\nhi = 5.0\nn = 101\n");
  const TruthRun acc = Solve("wide", "acc --grid " + Out("wide.toml"));
  const int k = 3, nx = static_cast<int>(acc.shape[0]), ny = static_cast<int>(acc.shape[1]);
  const double h = 0.1;
  std::vector<double> L(acc.F.size());
  for (int i = 0; i < nx; ++i)
    for (int j = 0; j < ny; ++j) L[i * ny + j] = acc.F[std::max(i - k, 0) * ny + j];
  const std::string file = Npy("shifted.npy", acc.shape, L);
  const CliResult r =
      Frdp("check --truth " + acc.dir + " --learned " + file + " --report " + Out("r.json"));
  ASSERT_EQ(r.code, 0) << r.output;
  const nlohmann::json rep = ReadJson(Out("r.json"));
  const Expected e = Count(acc, L);
  ASSERT_GT(e.LI, 0);  // the shift moves the region over the Δs = 10 constraint
  ASSERT_GT(e.T - e.LT, 0);
  ExpectMetrics(rep, e);
  const double dh = rep["metrics"]["hausdorff"].get<double>();
  EXPECT_LE(dh, k * h * (1 + 1e-12));
  EXPECT_GE(dh, k * h - h / 2);
}

TEST_F(Check, AFailedThresholdExitsOneAndStillWritesTheReportWithTheVerdict) {
  const TruthRun acc = Acc();
  std::vector<double> L = acc.F;
  for (size_t i = 0; i < L.size(); ++i)
    if (acc.F[i] < -acc.b && i % 7 == 0) L[i] = 0.5;  // claim some infeasible nodes
  const std::string file = Npy("unsafe.npy", acc.shape, L);
  const CliResult r = Frdp("check --truth " + acc.dir + " --learned " + file +
                           " --min-iou 0.5 --max-unsafe 0 --report " + Out("r.json"));
  EXPECT_EQ(r.code, 1) << r.output;
  EXPECT_NE(r.output.find("FAIL"), std::string::npos);
  const nlohmann::json rep = ReadJson(Out("r.json"));
  EXPECT_EQ(rep["verdict"], "fail");
  EXPECT_EQ(rep["thresholds"]["max_unsafe"], 0.0);
  EXPECT_TRUE(rep["thresholds"]["max_hausdorff"].is_null());
  EXPECT_EQ(rep["checks"][0]["pass"], true);   // IoU
  EXPECT_EQ(rep["checks"][1]["pass"], false);  // unsafe inclusion
  ExpectMetrics(rep, Count(acc, L));
}

TEST_F(Check, CostConventionTakesValuesAtOrBelowTheLevelAsTheLearnedRegion) {
  const TruthRun acc = Acc();
  std::vector<double> G(acc.F.size());  // a certificate: feasible where G <= ρ
  const double rho = 0.05;
  for (size_t i = 0; i < G.size(); ++i) G[i] = rho - acc.F[i];
  const std::string file = Npy("cost.npy", acc.shape, G);
  const CliResult r = Frdp("check --truth " + acc.dir + " --learned " + file +
                           " --convention cost --level 0.05 --report " + Out("r.json"));
  ASSERT_EQ(r.code, 0) << r.output;
  const nlohmann::json rep = ReadJson(Out("r.json"));
  std::vector<double> shifted(G.size());
  for (size_t i = 0; i < G.size(); ++i) shifted[i] = G[i] - rho;
  ExpectMetrics(rep, Count(acc, shifted, /*cost=*/true));
  EXPECT_EQ(rep["learned"]["region"], "{value <= 0.05}");
}

// A learned table on its own (coarser) grid is resampled multilinearly; a linear function is
// reproduced exactly, so the learned region on the truth's nodes is {Δs > 0.05} exactly.
TEST_F(Check, LearnedGridIsResampledOntoTheTruthNodes) {
  const TruthRun acc = Acc();
  const int nx = 5, ny = 3;  // Δs ∈ [-10, 10], Δv ∈ [-5, 5]
  std::vector<double> v;
  for (int i = 0; i < nx; ++i)
    for (int j = 0; j < ny; ++j) v.push_back(-10 + 5.0 * i - 0.05);
  const std::string file = Npy("coarse.npy", {nx, ny}, v);
  WriteText(Out("coarse.json"),
            R"({"axes": [{"name": "ds", "lo": -10, "hi": 10, "n": 5},
                         {"name": "dv", "lo": -5, "hi": 5, "n": 3}]})");
  WriteText(Out("coarse.toml"),
            "model = \"acc\"\n[[axis]]\nname = \"ds\"\nn = 5\n[[axis]]\nname = \"dv\"\nn = 3\n");
  std::vector<double> expected(acc.F.size());
  for (int i = 0; i < acc.shape[0]; ++i)
    for (int j = 0; j < acc.shape[1]; ++j) expected[i * acc.shape[1] + j] = -10 + 0.1 * i - 0.05;
  for (const char* grid : {"coarse.json", "coarse.toml"}) {
    const CliResult r = Frdp("check --truth " + acc.dir + " --learned " + file +
                             " --learned-grid " + Out(grid) + " --report " + Out("r.json"));
    ASSERT_EQ(r.code, 0) << r.output;
    const nlohmann::json rep = ReadJson(Out("r.json"));
    ExpectMetrics(rep, Count(acc, expected));
    EXPECT_EQ(rep["learned"]["learned_grid"]["axes"][0]["n"], 5);
  }
}

// CSV points at nodes: the interpolated truth is the node value; metrics are point fractions.
TEST_F(Check, CsvPointsAreComparedWithTheTruthAtEachPointAsFractionsOfPoints) {
  const TruthRun acc = Acc();
  std::string csv = "dv,ds,value\n";  // any column order
  Expected e;
  const int ny = static_cast<int>(acc.shape[1]);
  for (size_t i = 0; i < acc.F.size(); i += 37) {
    const double ds = -10 + 0.1 * (i / ny), dv = -5 + 0.1 * (i % ny);
    const double f = acc.F[i], v = (i % 3 == 0) ? -f : f;  // every third point flipped
    csv += frdp::Str(dv, ",", ds, ",", v, "\n");
    const bool t = f > acc.b, inf = f<-acc.b, l = v> 0;
    e.T += t, e.I += inf, e.L += l, e.LT += l && t, e.LI += l && inf, e.U += l || t;
  }
  WriteText(Out("pts.csv"), csv);
  const CliResult r = Frdp("check --truth " + acc.dir + " --learned " + Out("pts.csv") +
                           " --report " + Out("r.json"));
  ASSERT_EQ(r.code, 0) << r.output;
  const nlohmann::json rep = ReadJson(Out("r.json"));
  EXPECT_EQ(rep["counts"]["unit"], "points");
  EXPECT_TRUE(rep["metrics"]["hausdorff"].is_null());
  ExpectMetrics(rep, e);
}

// The FrozenLake learners' tables: shape (rows, cols), or flat by state = row·cols + col.
TEST_F(Check, FrozenLakeTableChecksAgainstTheExactFWithAReport) {
  const TruthRun lake = Lake();
  ASSERT_EQ(lake.shape, (std::vector<std::int64_t>{11, 11}));
  std::vector<double> table = lake.F;
  int missed = 0, unsafe = 0;
  for (size_t s = 0; s < table.size(); ++s) {
    if (lake.F[s] > lake.b && missed < 2)
      table[s] = -0.5, ++missed;
    else if (lake.F[s] < -lake.b && s % 10 == 0)
      table[s] = 0.3, ++unsafe;
  }
  ASSERT_GT(unsafe, 0);
  const Expected e = Count(lake, table);
  for (const auto& shape : {lake.shape, std::vector<std::int64_t>{121}}) {
    const std::string file = Npy("table.npy", shape, table);
    const CliResult r = Frdp("check --truth " + lake.dir + " --learned " + file + " --report " +
                             Out("r.json") + " --figure " + Out("f.svg"));
    ASSERT_EQ(r.code, 0) << r.output;
    const nlohmann::json rep = ReadJson(Out("r.json"));
    ExpectMetrics(rep, e);
    EXPECT_EQ(rep["volumes"]["cell_volume"], 1.0);
    EXPECT_EQ(rep["truth"]["model"], "frozen-lake");
  }
  // The sure-semantics F of the same run (bound 0) is a truth too.
  const CliResult sure = Frdp("check --truth " + lake.dir + " --learned " + lake.dir +
                              "/F_sure.npy --truth-array F_sure --min-iou 1 -q");
  EXPECT_EQ(sure.code, 0) << sure.output;
}

TEST_F(Check, SlicesFixTheOtherAxesAtNodesDefaultingToTheNodeNearestZero) {
  const frdp::Grid g({{"x", "m", -1, 1, 21}, {"z", "m", -1, 1, 11}, {"th", "rad", 0, 1, 5}});
  const auto def = frdp::ParseSlices(g, {});
  ASSERT_EQ(def.size(), 1u);
  EXPECT_EQ(def[0].ax, 0);
  EXPECT_EQ(def[0].ay, 1);
  EXPECT_EQ(def[0].fixed[2], 0);  // th = 0 is the node nearest 0 (not the middle node, 2)
  const auto two = frdp::ParseSlices(g, {"th=0.8", "x=0.04"});
  ASSERT_EQ(two.size(), 2u);
  EXPECT_EQ(two[0].fixed[2], 3);  // nearest node to 0.8 is 0.75
  EXPECT_EQ(two[1].ax, 1);
  EXPECT_EQ(two[1].ay, 2);
  EXPECT_EQ(two[1].fixed[0], 10);  // x = 0 is nearest to 0.04
  EXPECT_EQ(two[1].Describe(g), "z x th at x=0");
  EXPECT_THROW(frdp::ParseSlices(g, {"th=2"}), frdp::UserError);
  EXPECT_THROW(frdp::ParseSlices(g, {"y=0"}), frdp::UserError);
  EXPECT_THROW(frdp::ParseSlices(g, {"x=0,z=0"}), frdp::UserError);
}

TEST_F(Check, HiddenAxesDefaultToTheNodeNearestZeroClampedIntoTheBox) {
  const double pi = std::acos(-1.0);
  EXPECT_EQ(frdp::DefaultSliceNode({"a", "", 0.5, 1.5, 5}), 0);       // 0 below the box
  EXPECT_EQ(frdp::DefaultSliceNode({"a", "", -2, -1, 5}), 4);         // 0 above the box
  EXPECT_EQ(frdp::DefaultSliceNode({"a", "", -1, 3, 5}), 1);          // 0 inside, off-centre
  EXPECT_EQ(frdp::DefaultSliceNode({"a", "", -pi, pi, 8, true}), 4);  // periodic: 0 itself
  EXPECT_EQ(frdp::DefaultSliceNode({"a", "", 1, 1 + 2 * pi, 8, true}),
            7);  // 0 ≡ 2π, nearest node 7
}

TEST_F(Check, SliceSpecsNameTheAxisTheyGetWrong) {
  const double pi = std::acos(-1.0);
  const frdp::Grid g(
      {{"x", "m", -1, 1, 21}, {"z", "m", -1, 1, 11}, {"th", "rad", -pi, pi, 8, true}});
  EXPECT_EQ(frdp::ParseSlice(g, "th=" + std::to_string(2 * pi + pi / 4)).fixed[2], 5);  // wraps
  const frdp::Slice drawn = frdp::ParseSlice(g, "x=0.5", 2, 1);
  EXPECT_EQ(drawn.ax, 2);
  EXPECT_EQ(drawn.ay, 1);
  EXPECT_EQ(drawn.fixed[0], 15);
  EXPECT_EQ(frdp::ParseSliceAxes(g, "th,x"), std::make_pair(2, 0));
  auto message = [&](const std::string& spec, int ax = -1, int ay = -1) {
    try {
      frdp::ParseSlice(g, spec, ax, ay);
    } catch (const frdp::UserError& e) {
      return std::string(e.what());
    }
    return std::string("no error");
  };
  EXPECT_NE(message("yaw=0").find("unknown axis 'yaw' (axes: x, z, th)"), std::string::npos);
  EXPECT_NE(message("z=high").find("z = 'high' is not a number"), std::string::npos);
  EXPECT_NE(message("x=1.5").find("x = 1.5 is outside [-1, 1]"), std::string::npos);
  EXPECT_NE(message("x=0", 0, 1).find("x is a drawn axis"), std::string::npos);
  EXPECT_NE(message("x=0,z=0").find("a 2-D slice needs two axes left free"), std::string::npos);
  EXPECT_THROW(frdp::ParseSliceAxes(g, "x,yaw"), frdp::UserError);
  EXPECT_THROW(frdp::ParseSliceAxes(g, "x,x"), frdp::UserError);
}

// On a graded axis a node stands for its own volume (half of each neighbouring interval, the
// whole adjacent one at a box end): the metrics are ratios of volumes, computed here from the
// axis' nodes as result.json records them, and they differ from the node-count ratios.
TEST_F(Check, OnAGradedAxisTheMetricsAreRatiosOfNodeVolumes) {
  WriteText(Out("graded.toml"), R"(model = "acc"
[[axis]]
name = "ds"
lo = -10.0
hi = 10.0
n = 41
[[axis]]
name = "dv"
lo = -5.0
hi = 5.0
n = 21
grade = {at = 0.0, ratio = 4.0}
)");
  const TruthRun t = Solve("graded", "acc --grid " + Out("graded.toml"));
  const nlohmann::json grid = ReadJson(t.dir + "/result.json")["grid"]["axes"];
  std::vector<std::vector<double>> nodes(2);
  for (int d = 0; d < 2; ++d) {
    if (grid[d].contains("nodes")) {
      nodes[d] = grid[d]["nodes"].get<std::vector<double>>();
    } else {
      const double lo = grid[d]["lo"], hi = grid[d]["hi"];
      const int n = grid[d]["n"];
      for (int i = 0; i < n; ++i) nodes[d].push_back(lo + (hi - lo) * i / (n - 1));
    }
  }
  ASSERT_EQ(nodes[1].size(), 21u);
  auto width = [](const std::vector<double>& x, size_t i) {
    if (i == 0) return x[1] - x[0];
    if (i + 1 == x.size()) return x[i] - x[i - 1];
    return (x[i + 1] - x[i - 1]) / 2;
  };
  // Learned: the truth region widened by every node with |dv| <= 1 (fine cells) and by the
  // outermost dv rows (coarse cells): the two errors weigh alike in nodes, not in volume.
  std::vector<double> L(t.F.size());
  double T = 0, Lv = 0, LT = 0, U = 0, LI = 0;
  std::int64_t Tn = 0, LTn = 0, Un = 0;
  const size_t n1 = nodes[1].size();
  for (size_t i = 0; i < t.F.size(); ++i) {
    const size_t a = i / n1, b = i % n1;
    const double dv = nodes[1][b];
    const bool truth_in = t.F[i] > t.b, infeasible = t.F[i] < -t.b;
    const bool learned_in = truth_in || std::abs(dv) <= 1.0 || b == 0 || b + 1 == n1;
    L[i] = learned_in ? 1.0 : -1.0;
    const double w = width(nodes[0], a) * width(nodes[1], b);
    T += truth_in * w, Lv += learned_in * w, LT += (truth_in && learned_in) * w;
    U += (truth_in || learned_in) * w, LI += (learned_in && infeasible) * w;
    Tn += truth_in, LTn += truth_in && learned_in, Un += truth_in || learned_in;
  }
  ASSERT_GT(LI, 0);
  const CliResult r = Frdp("check --truth " + t.dir + " --learned " +
                           Npy("learned.npy", t.shape, L) + " --report " + Out("r.json"));
  ASSERT_EQ(r.code, 0) << r.output;
  const nlohmann::json rep = ReadJson(Out("r.json"));
  EXPECT_NEAR(rep["metrics"]["iou"].get<double>(), LT / U, 1e-12);
  EXPECT_NEAR(rep["metrics"]["unsafe_inclusion"].get<double>(), LI / Lv, 1e-12);
  EXPECT_NEAR(rep["metrics"]["missed_fraction"].get<double>(), 0.0, 1e-12);
  EXPECT_NEAR(rep["volumes"]["truth_region"].get<double>(), T, 1e-9 * T);
  EXPECT_NEAR(rep["volumes"]["learned_region"].get<double>(), Lv, 1e-9 * Lv);
  EXPECT_EQ(rep["volumes"]["weighted_by_node_volume"], true);
  // The node counts are still reported, and their ratio is not the metric.
  EXPECT_EQ(rep["counts"]["truth_region"], Tn);
  EXPECT_GT(std::abs(double(LTn) / double(Un) - LT / U), 1e-3);
}

TEST_F(Check, EmptyRegionsFollowTheDocumentedConventions) {
  frdp::check::Counts c;
  EXPECT_EQ(c.Iou(), 1.0);
  EXPECT_EQ(c.UnsafeInclusion(), 0.0);
  EXPECT_EQ(c.MissedFraction(), 0.0);
}

// ---- bad input: exit 2, a message naming the file and the problem, nothing written ----

TEST_F(Check, NanInTheLearnedArrayIsRefused) {
  const TruthRun acc = Acc();
  std::vector<double> L = acc.F;
  L[5 * 101 + 7] = std::numeric_limits<double>::quiet_NaN();
  const std::string f = Npy("nan.npy", acc.shape, L);
  ExpectRefused("--truth " + acc.dir + " --learned " + f, f, "at index [5, 7] is not finite");
}

TEST_F(Check, InfiniteLearnedValueIsRefused) {
  const TruthRun acc = Acc();
  std::vector<double> L = acc.F;
  L.back() = -std::numeric_limits<double>::infinity();
  const std::string f = Npy("inf.npy", acc.shape, L);
  ExpectRefused("--truth " + acc.dir + " --learned " + f, f, "is not finite");
}

TEST_F(Check, WrongShapeIsRefused) {
  const TruthRun acc = Acc();
  const std::string f = Npy("shape.npy", {101, 201}, acc.F);
  ExpectRefused("--truth " + acc.dir + " --learned " + f, f,
                "shape (101, 201) (2 dimensions) does not match the truth grid's nodes (201, 101)");
}

TEST_F(Check, WrongNumberOfDimensionsIsRefused) {
  const TruthRun lake = Lake();
  const std::string f = Npy("dims.npy", {11, 11, 1}, lake.F);
  ExpectRefused("--truth " + lake.dir + " --learned " + f, f, "(3 dimensions) does not match");
}

TEST_F(Check, TruthNodesOutsideTheLearnedGridAreRefused) {
  const TruthRun acc = Acc();
  const std::string f = Npy("small.npy", {2, 2}, {0, 0, 0, 0});
  WriteText(Out("small.json"), R"({"axes": [{"name": "ds", "lo": -5, "hi": 5, "n": 2},
                                            {"name": "dv", "lo": -5, "hi": 5, "n": 2}]})");
  ExpectRefused("--truth " + acc.dir + " --learned " + f + " --learned-grid " + Out("small.json"),
                f, "is outside the learned grid's box (ds in [-5, 5])");
}

// Malformed learned files, one truth run: each refused with exit 2, naming the file (and the
// line, for CSV) and the problem.
TEST_F(Check, MalformedLearnedFilesAreRefusedNamingTheFileAndTheProblem) {
  const TruthRun acc = Acc();
  struct Bad {
    const char* file;
    const char* content;
    const char* line;  // ":N" where the message names the line
    const char* problem;
  };
  const Bad bad[] = {
      {"out.csv", "ds,dv,value\n0,0,1\n10.5,0,1\n", ":3",
       "is outside the truth's box (ds in [-10, 10])"},
      {"cols.csv", "ds,dV,value\n0,0,1\n", ":1", "missing column 'dv'"},
      {"noval.csv", "ds,dv\n0,0\n", "", "missing the value column"},
      {"empty.csv", "", "", "empty file"},
      {"header.csv", "ds,dv,value\n", "", "no data rows"},
      {"text.csv", "ds,dv,value\n0,0,1\n1,abc,1\n", ":3",
       "column 'dv' value 'abc' is not a number"},
      {"nan.csv", "ds,dv,value\n0,0,nan\n", ":2", "column 'value' value 'nan' is not finite"},
      {"empty.npy", "", "", "not a .npy file"},
      {"text.npy", "these are not numbers\n", "", "not a .npy file"}};
  for (const Bad& b : bad) {
    SCOPED_TRACE(b.file);
    WriteText(Out(b.file), b.content);
    ExpectRefused("--truth " + acc.dir + " --learned " + Out(b.file), Out(b.file) + b.line,
                  b.problem);
  }
}

TEST_F(Check, TruthDirectoryThatIsNotARunIsRefused) {
  fs::create_directories(Out("notarun"));
  const std::string f = Npy("x.npy", {2, 2}, {0, 0, 0, 0});
  ExpectRefused("--truth " + Out("notarun") + " --learned " + f, Out("notarun"),
                "has no result.json: not a frdp run directory");
  ExpectRefused("--truth " + Out("missing") + " --learned " + f, Out("missing"),
                "is not a directory");
}

TEST_F(Check, HausdorffThresholdOnScatteredPointsIsRefused) {
  const TruthRun acc = Acc();
  WriteText(Out("p.csv"), "ds,dv,value\n0,0,1\n");
  ExpectRefused("--truth " + acc.dir + " --learned " + Out("p.csv") + " --max-hausdorff 1",
                Out("p.csv"), "--max-hausdorff needs a gridded learned input");
}

}  // namespace
