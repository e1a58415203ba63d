// frdp verify RUN: certified bounds and independent checks of a run directory (SPEC §6).
// Writes RUN/verify.json atomically (nothing else in the run is touched) and a summary on
// stdout. Exit 0 all checks pass, 1 some check fails its tolerance, 2 bad input.
#include <omp.h>

#include <chrono>
#include <cmath>
#include <cstdio>
#include <filesystem>
#include <fstream>
#include <memory>

#include "cli/commands.h"
#include "cli/problem.h"
#include "common/error.h"
#include "io/npy.h"
#include "io/run_dir.h"
#include "verify/run_verify.h"

namespace fs = std::filesystem;

namespace frdp::cli {
namespace {

struct VerifyArgs {
  std::string run;
  verify::VerifyOptions opt;
  std::string sim_policy = "lookahead";
  bool no_simulate = false;
  int threads = 0;
  bool quiet = false;
};

// A node array of the run: must exist, parse, and have the grid's shape.
NpyArray ReadNodeArray(const fs::path& dir, const std::string& file, const Grid& grid) {
  const fs::path path = dir / file;
  FRDP_THROW_UNLESS(fs::is_regular_file(path), Str("run '", dir.string(), "' has no ", file));
  NpyArray a = ReadNpy(path.string());
  const auto shape = NodeShape(grid);
  std::string want, got;
  for (auto s : shape) want += Str(want.empty() ? "" : ", ", s);
  for (auto s : a.shape) got += Str(got.empty() ? "" : ", ", s);
  FRDP_THROW_UNLESS(a.shape == shape, Str(path.string(), " has shape (", got,
                                          "), but the run's grid has shape (", want, ")"));
  for (double v : a.data)
    FRDP_THROW_UNLESS(std::isfinite(v), Str(path.string(), " contains a non-finite value"));
  return a;
}

std::vector<std::int32_t> ToPolicy(const NpyArray& a, const std::string& what) {
  std::vector<std::int32_t> p(a.data.size());
  for (size_t i = 0; i < p.size(); ++i) {
    FRDP_THROW_UNLESS(a.data[i] == std::floor(a.data[i]),
                      Str(what, " entry ", i, " is ", a.data[i], ", not an action index"));
    p[i] = static_cast<std::int32_t>(a.data[i]);
  }
  return p;
}

int RunVerify(VerifyArgs& a) {
  const auto start = std::chrono::steady_clock::now();
  if (a.threads > 0) omp_set_num_threads(a.threads);
  FRDP_THROW_UNLESS(a.opt.min_certified >= 0 && a.opt.min_certified <= 1,
                    Str("--min-certified must be in [0, 1], got ", a.opt.min_certified));
  FRDP_THROW_UNLESS(a.opt.min_success >= 0 && a.opt.min_success <= 1,
                    Str("--min-success must be in [0, 1], got ", a.opt.min_success));
  a.opt.simulation.policy = ParseEnum<verify::SimPolicy>(a.sim_policy);
  a.opt.simulate = !a.no_simulate;
  a.opt.progress = !a.quiet;

  nlohmann::json result;
  Problem p = LoadRunProblem(a.run, &result);
  FRDP_THROW_UNLESS(result.contains("solver") && result["solver"].contains("semantics"),
                    Str("run '", a.run, "' has no solver section in result.json"));
  const fs::path dir(a.run);
  verify::VerifyInputs in;
  in.model = p.model.get();
  in.grid = &p.grid;
  in.result = result;
  in.F = ReadNodeArray(dir, "F.npy", p.grid).data;
  in.policy = ToPolicy(ReadNodeArray(dir, "policy.npy", p.grid), "policy.npy");
  if (fs::is_regular_file(dir / "region.npy"))
    in.region = ReadNodeArray(dir, "region.npy", p.grid).data;
  if (p.tabular()) {
    const bool sure = p.solver.semantics == Semantics::kSure;
    const std::string suffix = sure ? "_expected" : "_sure";
    if (fs::is_regular_file(dir / ("F" + suffix + ".npy"))) {
      in.F_secondary = ReadNodeArray(dir, "F" + suffix + ".npy", p.grid).data;
      in.policy_secondary =
          ToPolicy(ReadNodeArray(dir, "policy" + suffix + ".npy", p.grid), "policy" + suffix);
    }
  }
  if (fs::is_regular_file(dir / "trace.json")) {
    try {
      std::ifstream tin(dir / "trace.json");
      in.trace = nlohmann::json::parse(tin);
    } catch (const nlohmann::json::exception& e) {
      throw UserError(Str((dir / "trace.json").string(), ": malformed JSON: ", e.what()));
    }
  }
  a.opt.simulation.integrator = p.successors.integrator;

  Progress progress(!a.quiet);
  p.successors.rewards = false;  // the checks need no rewards
  const SuccessorTable table = BuildTable(p, progress);  // rebuilt from the model
  in.table = &table;
  nlohmann::json summary;
  const verify::Report rep = verify::VerifySolution(in, a.opt, &summary);
  const double seconds = SecondsSince(start);

  nlohmann::json j;
  j["run"] = a.run;
  j["model"] = p.model->name();
  j["grid"] = p.grid.name();
  j["passed"] = !rep.Failed();
  j["failed_checks"] = rep.FailedNames();
  j["checks"] = rep.ToJson();
  j["summary"] = summary;
  j["options"] = {{"seed", a.opt.seed},
                  {"samples", a.opt.simulation.samples},
                  {"sim_policy", a.sim_policy},
                  {"horizon_factor", a.opt.simulation.horizon_factor},
                  {"max_steps", a.opt.simulation.max_steps},
                  {"min_certified", a.opt.min_certified},
                  {"min_success", a.opt.min_success},
                  {"band_cells", a.opt.band_cells},
                  {"interval_sweeps", a.opt.intervals.max_sweeps},
                  {"contraction_pairs", a.opt.contraction_pairs},
                  {"simulate", a.opt.simulate}};
  j["timings"] = {{"successors_s", table.stats().seconds}, {"total_s", seconds}};
  WriteFileAtomic((dir / "verify.json").string(), j.dump(2) + "\n");

  std::printf("verify %s (%s on %s): %s in %.1f s\n", a.run.c_str(), p.model->name().c_str(),
              p.grid.name().c_str(), rep.Failed() ? "FAILED" : "passed", seconds);
  for (const verify::Check& c : rep.checks)
    std::printf("  %-14s %-28s %s\n",
                c.status == "pass"   ? "ok"
                : c.status == "fail" ? "FAIL"
                                     : c.status.c_str(),
                c.name.c_str(), c.message.c_str());
  if (rep.Failed()) {
    std::string names;
    for (const auto& n : rep.FailedNames()) names += (names.empty() ? "" : ", ") + n;
    std::printf("  failed checks: %s\n", names.c_str());
  }
  std::printf("  wrote %s\n", (dir / "verify.json").string().c_str());
  return rep.Failed() ? 1 : 0;
}

}  // namespace

void AddVerifyCommand(CLI::App& app, int* exit_code) {
  auto a = std::make_shared<VerifyArgs>();
  CLI::App* cmd = app.add_subcommand(
      "verify",
      "certified bounds and independent checks of a run directory; writes RUN/verify.json");
  cmd->add_option("run", a->run, "run directory written by frdp solve (or frpi)")->required();
  cmd->add_option("--seed", a->opt.seed, "seed of every random draw (default 1)");
  cmd->add_option("--samples", a->opt.simulation.samples,
                  "closed-loop simulations from claimed-FR states (default 1000; half as many "
                  "claimed-infeasible and boundary-band states)");
  cmd->add_option("--sim-policy", a->sim_policy,
                  "action at off-node states: lookahead (default; argmax_a of the interpolated F "
                  "at the exact successor) or nearest (the nearest node's policy)");
  cmd->add_option("--horizon-factor", a->opt.simulation.horizon_factor,
                  "simulate horizon-factor * ln(F_min)/ln(gamma) steps (default 3)");
  cmd->add_option("--max-steps", a->opt.simulation.max_steps,
                  "cap on the simulation horizon in steps (default 5000)");
  cmd->add_flag("--no-simulate", a->no_simulate, "skip the closed-loop simulation");
  cmd->add_option("--min-certified", a->opt.min_certified,
                  "fraction of nodes that must get a certified sign (default 0.99)");
  cmd->add_option("--min-success", a->opt.min_success,
                  "fraction of claimed-FR samples that must reach the goal (default 0.99)");
  cmd->add_option("--band-cells", a->opt.band_cells,
                  "ACC: braking-condition disagreements allowed within this many cells of the "
                  "exact boundary (default 3)");
  cmd->add_option("--interval-sweeps", a->opt.intervals.max_sweeps,
                  "interval-iteration tightening sweeps (default 50)");
  cmd->add_option("--contraction-pairs", a->opt.contraction_pairs,
                  "random pairs for the contraction check (default 8)");
  cmd->add_option("--threads", a->threads, "OpenMP threads (default: all cores)");
  cmd->add_flag("--quiet,-q", a->quiet, "no progress on stderr");
  cmd->footer(
      "Exit codes: 0 every check passed, 1 some check failed its tolerance (named in the "
      "summary and verify.json), 2 bad input (not a run, missing or corrupt arrays).");
  cmd->callback([a, exit_code]() { *exit_code = RunVerify(*a); });
}

}  // namespace frdp::cli
