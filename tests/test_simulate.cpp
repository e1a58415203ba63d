// frdp simulate: closed-loop trajectories of a run's controller, checked against ACC's
// closed-form flow under the actions the controller chose, and the command's contract.
#include <gtest/gtest.h>
#include <unistd.h>

#include <cmath>
#include <filesystem>
#include <fstream>
#include <nlohmann/json.hpp>

#include "cli_util.h"
#include "io/npy.h"

namespace fs = std::filesystem;
using frdp::test_util::Frdp;

namespace frdp {
namespace {

class SimulateCommand : public ::testing::Test {
 protected:
  static void SetUpTestSuite() {
    dir_ =
        (fs::temp_directory_path() / ("frdp-test-simulate-" + std::to_string(::getpid()))).string();
    fs::remove_all(dir_);
    const auto r = Frdp("solve acc --grid acc-coarse -q --no-figures -o " + dir_ + "/run");
    ASSERT_EQ(r.code, 0) << r.output;
  }
  static void TearDownTestSuite() { fs::remove_all(dir_); }
  static std::string dir_;
};
std::string SimulateCommand::dir_;

nlohmann::json ReadJson(const std::string& path) {
  std::ifstream in(path);
  return nlohmann::json::parse(in);
}

TEST_F(SimulateCommand, TrajectoriesFollowTheClosedFormFlowUnderTheChosenActions) {
  // From Δv = 0 the controller brakes or holds; whatever it plays, ACC's flow over one
  // step is Δs' = Δs + Δv dt - u dt²/2, Δv' = Δv - u dt (u held), exactly.
  const std::string out = dir_ + "/sim";
  for (const char* controller : {"lookahead", "table"}) {
    const auto r =
        Frdp("simulate " + dir_ + "/run --from -6,0 --from 2,0 --from '7.5 0' " +
             "--samples 5 --seed 3 --steps 400 --controller " + controller + " -o " + out);
    ASSERT_EQ(r.code, 0) << r.output;
    const NpyArray x = ReadNpy(out + "/states.npy"), a = ReadNpy(out + "/actions.npy"),
                   len = ReadNpy(out + "/length.npy"), oc = ReadNpy(out + "/outcome.npy"),
                   F = ReadNpy(out + "/F.npy");
    ASSERT_EQ(x.shape, (std::vector<std::int64_t>{8, 401, 2}));
    ASSERT_EQ(a.shape, (std::vector<std::int64_t>{8, 400}));
    ASSERT_EQ(F.shape, (std::vector<std::int64_t>{8, 401}));
    const auto j = ReadJson(out + "/simulate.json");
    EXPECT_EQ(j["controller"], controller);
    const auto actions = j["actions"];
    const double dt = 0.1;
    int reached = 0;
    for (int t = 0; t < 8; ++t) {
      const int n = static_cast<int>(len.data[t]);
      EXPECT_EQ(j["trajectories"][t]["steps"], n);
      double ds = x.data[(t * 401) * 2], dv = x.data[(t * 401) * 2 + 1];
      if (t < 3) {
        EXPECT_EQ(dv, 0.0);
      }
      for (int k = 0; k < n; ++k) {
        const int act = static_cast<int>(a.data[t * 400 + k]);
        ASSERT_GE(act, 0);
        const double u = actions[act][0];
        ds += dv * dt - u * dt * dt / 2;
        dv -= u * dt;
        ASSERT_NEAR(x.data[(t * 401 + k + 1) * 2], ds, 1e-8) << controller << " " << t << " " << k;
        ASSERT_NEAR(x.data[(t * 401 + k + 1) * 2 + 1], dv, 1e-8);
      }
      if (n < 400) {
        EXPECT_TRUE(std::isnan(x.data[(t * 401 + n + 1) * 2]));
      }
      if (n < 400) {
        EXPECT_EQ(a.data[t * 400 + n], -1);
      }
      const std::vector<std::string> names = {"goal", "violation", "left_box", "timeout"};
      EXPECT_EQ(j["trajectories"][t]["outcome"], names[static_cast<int>(oc.data[t])]);
      if (oc.data[t] == 0) {
        ++reached;
        EXPECT_EQ(F.data[t * 401 + n], 1.0) << "the goal's value";
        EXPECT_LE(std::abs(x.data[(t * 401 + n) * 2]), 0.1) << "the goal |ds| <= 0.1";
        EXPECT_LE(std::abs(x.data[(t * 401 + n) * 2 + 1]), 0.1) << "the goal |dv| <= 0.1";
      }
    }
    // The sampled starts are claimed FR; the lookahead brings all of them home.
    if (std::string(controller) == "lookahead") {
      EXPECT_EQ(reached, 8);
    }
    EXPECT_TRUE(fs::is_regular_file(out + "/trajectories.csv"));
    EXPECT_TRUE(fs::is_regular_file(out + "/trajectories.svg"));
  }
}

TEST_F(SimulateCommand, BadStartsAndTabularRunsAreRefusedWithExitTwo) {
  auto r = Frdp("simulate " + dir_ + "/run --from 1,2,3");
  EXPECT_EQ(r.code, 2) << r.output;
  EXPECT_NE(r.output.find("--from has 3 values"), std::string::npos) << r.output;
  r = Frdp("simulate " + dir_ + "/run --from 1,x");
  EXPECT_EQ(r.code, 2) << r.output;
  EXPECT_NE(r.output.find("'x' is not a number"), std::string::npos) << r.output;
  r = Frdp("simulate " + dir_ + "/run --from 50,0");
  EXPECT_EQ(r.code, 2) << r.output;
  EXPECT_NE(r.output.find("--from (50, 0) lies outside the grid's box: ds = 50 not in [-10, 10]"),
            std::string::npos)
      << r.output;
  r = Frdp("simulate " + dir_ + "/run --from nan,0");
  EXPECT_EQ(r.code, 2) << r.output;
  EXPECT_NE(r.output.find("--from (nan, 0) is not finite on axis 'ds'"), std::string::npos)
      << r.output;
  r = Frdp("simulate " + dir_ + "/run");
  EXPECT_EQ(r.code, 2) << r.output;
  EXPECT_NE(r.output.find("give --from or --samples"), std::string::npos) << r.output;
  r = Frdp("simulate " + dir_ + "/run --from 1,0 --controller best");
  EXPECT_EQ(r.code, 2) << r.output;
  const auto s = Frdp("solve frozen-lake -q --no-figures -o " + dir_ + "/fl");
  ASSERT_EQ(s.code, 0) << s.output;
  r = Frdp("simulate " + dir_ + "/fl --samples 3");
  EXPECT_EQ(r.code, 2) << r.output;
  EXPECT_NE(r.output.find("tabular"), std::string::npos) << r.output;
}

TEST_F(SimulateCommand, TheOutputIsReplacedWholeAndNothingElseIsOverwritten) {
  const std::string run = dir_ + "/run", out = dir_ + "/sim-contract";
  const auto before = ReadNpy(run + "/F.npy");
  // Into the run directory itself: refused before integrating, the run's F.npy untouched.
  auto r = Frdp("simulate " + run + " --from 2,0 -o " + run);
  EXPECT_EQ(r.code, 2) << r.output;
  EXPECT_NE(r.output.find("is not a frdp output directory (no simulate.json in it)"),
            std::string::npos)
      << r.output;
  EXPECT_EQ(ReadNpy(run + "/F.npy").data, before.data);
  EXPECT_FALSE(fs::exists(run + "/states.npy"));
  // Into a directory of the user's: refused, its file kept, nothing added.
  fs::create_directories(dir_ + "/mine");
  std::ofstream(dir_ + "/mine/notes.txt") << "keep";
  r = Frdp("simulate " + run + " --from 2,0 -o " + dir_ + "/mine");
  EXPECT_EQ(r.code, 2) << r.output;
  EXPECT_EQ(std::distance(fs::directory_iterator(dir_ + "/mine"), fs::directory_iterator()), 1);
  // A simulation's own output is replaced whole: three starts, then one.
  ASSERT_EQ(Frdp("simulate " + run + " --from 2,0 --from 1,0 --from 3,0 -o " + out).code, 0);
  ASSERT_EQ(ReadNpy(out + "/length.npy").shape, (std::vector<std::int64_t>{3}));
  r = Frdp("simulate " + run + " --from 2,0 --no-figure -o " + out);
  ASSERT_EQ(r.code, 0) << r.output;
  EXPECT_EQ(ReadNpy(out + "/length.npy").shape, (std::vector<std::int64_t>{1}));
  EXPECT_FALSE(fs::exists(out + "/trajectories.svg"));  // the old figure went with the old run
  for (const auto& e : fs::directory_iterator(dir_))  // no temporaries left beside it
    EXPECT_EQ(e.path().filename().string().find(".tmp-"), std::string::npos) << e.path();
}

}  // namespace
}  // namespace frdp
