// frdp verify on a `--semantics sound` run (verify/sound_checks.cpp): the bracket's checks
// pass on true brackets (ACC, the unicycle model file) and fail on planted ones: cells that
// are FR marked outside the outer region (the witness search must find a witness there),
// outer step bounds raised (a shorter witness), and cells that are not FR marked inner (the
// closed loop must fail there), with the arrays' own invariants kept so that only the
// simulation, the search and the closed form can tell.
#include <gtest/gtest.h>
#include <sys/wait.h>
#include <unistd.h>

#include <cmath>
#include <cstdlib>
#include <filesystem>
#include <fstream>
#include <map>
#include <memory>
#include <nlohmann/json.hpp>
#include <sstream>

#include "common/progress.h"
#include "file_model_util.h"
#include "io/npy.h"
#include "model/grid_spec.h"
#include "model/registry.h"
#include "models/file_model.h"
#include "sound/bracket.h"
#include "sound/cell_image.h"
#include "sound_case.h"
#include "verify/acc_exact.h"
#include "verify/check_parts.h"

namespace fs = std::filesystem;

namespace frdp::verify {
namespace {

// The checks of run_verify.h's sound list on `b` (result.json's counts recounted from it,
// as a consistent corruption would leave them); without `search`, not the two witness checks
// (the slow part on ACC's 21 actions).
Report RunChecks(const SoundCase& s, const sound::Bracket& b, int samples, bool search = true) {
  VerifyInputs in;
  in.model = s.model.get();
  in.grid = &s.grid;
  in.inner = b.inner_steps;
  in.outer = b.outer_steps;
  in.inner_policy = b.inner_action;
  in.inner_hold = b.inner_hold;
  std::int64_t inner = 0, outer = 0;
  for (std::int64_t c = 0; c < s.grid.size(); ++c) {
    inner += b.inner_steps[c] >= 0;
    outer += b.outer_steps[c] >= 0;
  }
  in.result = {{"sound", {{"inner", {{"cells", inner}}}, {"outer", {{"cells", outer}}}}}};
  VerifyOptions opt;
  opt.simulation.samples = samples;
  opt.witness_search.budget = 30000;
  opt.witness_search.horizon = 300;
  opt.witness = search;
  Report rep;
  nlohmann::json summary;
  parts::VerifySound(in, opt, rep, summary);
  return rep;
}

const Check& Named(const Report& r, const std::string& name) {
  for (const Check& c : r.checks)
    if (c.name == name) return c;
  ADD_FAILURE() << "no check " << name;
  static const Check none;
  return none;
}

void ExpectAllPass(const Report& r, bool acc, bool search = true) {
  for (const char* name : {"sound_bracket", "sound_inner_simulation"})
    EXPECT_EQ(Named(r, name).status, "pass") << Named(r, name).message;
  for (const char* name : {"sound_outer_witness", "sound_outer_steps"})
    EXPECT_EQ(Named(r, name).status, search ? "pass" : "not_applicable") << Named(r, name).message;
  if (acc) {
    EXPECT_EQ(Named(r, "sound_acc_exact").status, "pass") << Named(r, "sound_acc_exact").message;
  }
  EXPECT_GT(Named(r, "sound_inner_simulation").details["samples"].get<int>(), 0);
  if (search) {
    EXPECT_GT(Named(r, "sound_outer_witness").details["samples"].get<int>(), 0);
  }
}

// Plants FR cells outside the outer region: the inner cells with lo <= N <= hi (a shell
// around the goal, so the witness leaves it towards cells the search is guided by) lose
// their inner and outer labels alike.
sound::Bracket PlantOuter(const sound::Bracket& b, int lo, int hi) {
  sound::Bracket p = b;
  std::int64_t planted = 0;
  for (std::size_t c = 0; c < p.inner_steps.size(); ++c) {
    if (p.inner_steps[c] < lo || p.inner_steps[c] > hi) continue;
    p.inner_steps[c] = p.outer_steps[c] = p.inner_action[c] = -1;
    p.inner_hold[c] = 0;
    ++planted;
  }
  EXPECT_GT(planted, 0);
  return p;
}

// Plants wrong cells in the inner region: safe cells (at their node) not in it, with outer
// M < 0 (no state of them is FR) or, with min_outer >= 0, M >= min_outer (F <= gamma^M: the
// goal is at least M steps away), get N = M = 3 and action 0 held once, up to `count` of them
// (at least a quarter of that). inner ⊆ outer and M <= N still hold.
sound::Bracket PlantInner(const SoundCase& s, const sound::Bracket& b, std::int64_t count,
                          int min_outer = -1) {
  sound::Bracket p = b;
  const auto& m = static_cast<const ContinuousModel&>(*s.model);
  const auto ws = m.NewWorkspace();
  std::vector<double> x(s.grid.dim());
  std::int64_t planted = 0;
  for (std::int64_t c = 0; c < s.grid.size() && planted < count; ++c) {
    s.grid.Point(c, x.data());
    const int M = p.outer_steps[c];
    if (p.inner_steps[c] >= 0 || (min_outer < 0 ? M >= 0 : M < min_outer)) continue;
    if (m.Violates(x.data(), ws.get())) continue;
    p.inner_steps[c] = p.outer_steps[c] = 3;
    p.inner_action[c] = 0;
    p.inner_hold[c] = 1;
    ++planted;
  }
  EXPECT_GT(planted, count / 4);
  return p;
}

// Plants step bounds too large: every outer cell with M >= 1 claims `more` steps more
// (F <= gamma^(M + more)), which FR states disprove by shorter witnesses (sound_bracket
// also flags the inner cells whose M now exceeds their N).
sound::Bracket PlantOuterSteps(const sound::Bracket& b, int more) {
  sound::Bracket p = b;
  for (int& M : p.outer_steps)
    if (M >= 1) M += more;
  return p;
}

std::int64_t InnerCells(const sound::Bracket& b) {
  std::int64_t n = 0;
  for (int N : b.inner_steps) n += N > 0;
  return n;
}

// ACC with a goal of 0.3 m and 0.3 m/s on acc-coarse (its inner region is then not a few
// cells), and acc-medium with the default goal.
TEST(VerifySound, AccCoarseBracketPassesAndPlantedErrorsAreFound) {
  const SoundCase s = SolveSoundCase("acc", nullptr, "acc-coarse", {"goal_ds=0.3", "goal_dv=0.3"});
  ExpectAllPass(RunChecks(s, s.bracket, 100), true);

  const Report outer = RunChecks(s, PlantOuter(s.bracket, 3, 10), 100);
  EXPECT_EQ(Named(outer, "sound_bracket").status, "pass") << Named(outer, "sound_bracket").message;
  const Check& w = Named(outer, "sound_outer_witness");
  EXPECT_EQ(w.status, "fail") << w.message;
  EXPECT_GT(w.details["witnesses_found"].get<int>(), 0) << w.message;
  EXPECT_EQ(Named(outer, "sound_acc_exact").status, "fail");
  EXPECT_GT(Named(outer, "sound_acc_exact").details["outside_feasible"].get<int>(), 0);

  const Report inner =
      RunChecks(s, PlantInner(s, s.bracket, InnerCells(s.bracket) / 4), 200, false);
  EXPECT_EQ(Named(inner, "sound_bracket").status, "pass") << Named(inner, "sound_bracket").message;
  const Check& sim = Named(inner, "sound_inner_simulation");
  EXPECT_EQ(sim.status, "fail") << sim.message;
  EXPECT_LT(sim.details["reached_goal"].get<int>(), 200);
  EXPECT_GT(Named(inner, "sound_acc_exact").details["inner_infeasible"].get<int>(), 0);
}

TEST(VerifySound, AccMediumBracketPassesTheSimulationAndTheClosedForm) {
  const SoundCase s = SolveSoundCase("acc", nullptr, "acc-medium");
  ExpectAllPass(RunChecks(s, s.bracket, 200, false), true, false);
}

// models/examples/unicycle.toml (three walls, bounds from its expressions) on a grid of
// 0.25 m and 2π/24: no closed form, so the simulation and the search are the only judges.
TEST(VerifySound, UnicycleModelFileBracketPassesAndPlantedErrorsAreFound) {
  const Grid g(
      {{"x", "m", 0, 10, 41}, {"y", "m", 0, 10, 41}, {"theta", "rad", -M_PI, M_PI, 24, true}});
  const SoundCase s = SolveSoundCase(Example("unicycle.toml"), &g, "");
  const Report ok = RunChecks(s, s.bracket, 200);
  EXPECT_EQ(Named(ok, "sound_bracket").status, "pass");
  EXPECT_EQ(Named(ok, "sound_inner_simulation").status, "pass")
      << Named(ok, "sound_inner_simulation").message;
  // The outer region is loose here: every cell outside it lies inside a wall, so the
  // search has nothing to disprove.
  EXPECT_EQ(Named(ok, "sound_outer_witness").status, "not_applicable")
      << Named(ok, "sound_outer_witness").message;
  EXPECT_EQ(Named(ok, "sound_outer_steps").status, "pass")
      << Named(ok, "sound_outer_steps").message;
  for (const Check& c : ok.checks) EXPECT_NE(c.name, "sound_acc_exact") << "a model file has none";
  const Report steps = RunChecks(s, PlantOuterSteps(s.bracket, 40), 200);
  const Check& st = Named(steps, "sound_outer_steps");
  EXPECT_EQ(st.status, "fail") << st.message;
  EXPECT_GT(st.details["witnesses_shorter_than_M"].get<int>(), 0) << st.message;

  const Report outer = RunChecks(s, PlantOuter(s.bracket, 2, 6), 200);
  const Check& w = Named(outer, "sound_outer_witness");
  EXPECT_EQ(w.status, "fail") << w.message;
  EXPECT_GT(w.details["witnesses_found"].get<int>(), 0);
  // Cells at least 10 steps from the goal claimed to reach it within 3.
  const Report inner =
      RunChecks(s, PlantInner(s, s.bracket, InnerCells(s.bracket) / 4, 10), 200, false);
  const Check& sim = Named(inner, "sound_inner_simulation");
  EXPECT_EQ(sim.status, "fail") << sim.message;
  EXPECT_LT(sim.details["reached_goal"].get<int>(), 200);
}

// The command: a sound run's verify.json carries the four checks, and a run missing one of
// the bracket's arrays is bad input (exit 2, naming it).
int RunFrdp(const std::string& args, std::string* out) {
  const std::string log = (fs::temp_directory_path() /
                           ("frdp-test-verify-sound-" + std::to_string(::getpid()) + ".txt"))
                              .string();
  const int status =
      std::system((std::string(FRDP_BINARY) + " " + args + " > " + log + " 2>&1").c_str());
  std::stringstream ss;
  ss << std::ifstream(log).rdbuf();
  *out = ss.str();
  fs::remove(log);
  return WIFEXITED(status) ? WEXITSTATUS(status) : -1;
}

TEST(VerifySoundCommand, ReportsTheBracketChecksAndRefusesARunWithoutInnerHold) {
  const fs::path dir =
      fs::temp_directory_path() / ("frdp-test-verify-sound-" + std::to_string(::getpid()));
  fs::remove_all(dir);
  std::string out;
  ASSERT_EQ(
      RunFrdp("solve acc --grid acc-coarse --semantics sound --no-figures -q -o " + dir.string(),
              &out),
      0)
      << out;
  // Without the simulations (the library tests above run them): the closed-form checks.
  ASSERT_EQ(RunFrdp("verify " + dir.string() + " -q --no-simulate", &out), 0) << out;
  const auto v = nlohmann::json::parse(std::ifstream(dir / "verify.json"));
  std::map<std::string, std::string> sound;
  for (const auto& c : v.at("checks")) {
    const std::string name = c.at("name");
    if (name.rfind("sound_", 0) == 0) sound[name] = c.at("status");
  }
  const std::map<std::string, std::string> want = {{"sound_bracket", "pass"},
                                                   {"sound_inner_simulation", "not_applicable"},
                                                   {"sound_outer_witness", "not_applicable"},
                                                   {"sound_outer_steps", "not_applicable"},
                                                   {"sound_acc_exact", "pass"}};
  EXPECT_EQ(sound, want);
  EXPECT_TRUE(v.at("summary").contains("sound_acc_exact"));
  // One cell's outer label dropped from an inner cell: the arrays contradict each other.
  NpyArray outer = ReadNpy((dir / "outer.npy").string());
  const NpyArray inner = ReadNpy((dir / "inner.npy").string());
  std::size_t c = 0;
  while (inner.data[c] < 0) ++c;
  outer.data[c] = -1;
  std::vector<std::int32_t> o(outer.data.begin(), outer.data.end());
  WriteNpy((dir / "outer.npy").string(), outer.shape, o.data());
  EXPECT_EQ(RunFrdp("verify " + dir.string() + " -q --no-simulate", &out), 1) << out;
  EXPECT_NE(out.find("sound_bracket"), std::string::npos) << out;
  fs::remove(dir / "inner_hold.npy");
  EXPECT_EQ(RunFrdp("verify " + dir.string() + " -q --no-simulate", &out), 2) << out;
  EXPECT_NE(out.find("inner_hold.npy"), std::string::npos) << out;
  fs::remove_all(dir);
}

}  // namespace
}  // namespace frdp::verify
