// frdp verify RUN: certified bounds and independent checks of a run directory (SPEC §6).
// Writes RUN/verify.json atomically (nothing else in the run is touched) and a summary on
// stdout. Exit 0 all checks pass, 1 some check fails its tolerance, 2 bad input.
#include <cstdio>
#include <filesystem>
#include <memory>

#include "analysis/verify_run.h"
#include "cli/commands.h"
#include "cli/option_range.h"
#include "cli/problem_options.h"
#include "common/error.h"
#include "io/run_dir.h"

namespace frdp::cli {
namespace {

struct VerifyArgs {
  analysis::VerifyRunOptions run;
  std::string sim_policy = ToString(verify::SimulationOptions{}.policy);
  bool no_simulate = false;
  bool no_witness = false;
  bool interval_tighten = false;
};

int RunVerify(VerifyArgs& a) {
  a.run.checks.simulation.policy = ParseEnum<control::ControllerKind>(a.sim_policy);
  a.run.checks.simulate = !a.no_simulate;
  a.run.checks.witness = !a.no_witness;
  a.run.checks.intervals.until_decided = !a.interval_tighten;
  const analysis::VerifyReport r = analysis::RunVerify(a.run);
  const std::string file = (std::filesystem::path(a.run.run) / "verify.json").string();
  WriteFileAtomic(file, r.json.dump(2) + "\n");

  const bool failed = r.checks.Failed();
  std::printf("verify %s (%s on %s): %s in %.1f s\n", a.run.run.c_str(), r.model.c_str(),
              r.grid.c_str(), failed ? "FAILED" : "passed", r.seconds);
  for (const verify::Check& c : r.checks.checks)
    std::printf("  %-14s %-28s %s\n",
                c.status == "pass"   ? "ok"
                : c.status == "fail" ? "FAIL"
                                     : c.status.c_str(),
                c.name.c_str(), c.message.c_str());
  if (failed) {
    std::string names;
    for (const auto& n : r.checks.FailedNames()) names += (names.empty() ? "" : ", ") + n;
    std::printf("  failed checks: %s\n", names.c_str());
  }
  std::printf("  wrote %s\n", file.c_str());
  return failed ? 1 : 0;
}

}  // namespace

void AddVerifyCommand(CLI::App& app, int* exit_code) {
  auto a = std::make_shared<VerifyArgs>();
  verify::VerifyOptions& opt = a->run.checks;
  CLI::App* cmd = app.add_subcommand(
      "verify",
      "certified bounds and independent checks of a run directory; writes RUN/verify.json");
  cmd->add_option("run", a->run.run, "run directory written by frdp solve (or frpi)")->required();
  cmd->add_option("--seed", opt.seed, "seed of every random draw")->capture_default_str();
  cmd->add_option("--samples", opt.simulation.samples,
                  "closed-loop simulations from claimed-FR states (half as many claimed-infeasible "
                  "and boundary-band states)")
      ->capture_default_str()
      ->check(AtLeast(1));
  cmd->add_option(
         "--sim-policy", a->sim_policy,
         "action at off-node states: lookahead (argmax_a of the interpolated F at the exact "
         "successor) or table (policy.npy at the nearest node; alias nearest)")
      ->capture_default_str();
  cmd->add_option("--horizon-factor", opt.simulation.horizon_factor,
                  "simulate horizon-factor * ln(F_min)/ln(gamma) steps")
      ->capture_default_str()
      ->check(Positive());
  cmd->add_option("--max-steps", opt.simulation.max_steps, "cap on the simulation horizon in steps")
      ->capture_default_str()
      ->check(AtLeast(1));
  cmd->add_flag("--no-simulate", a->no_simulate, "skip the closed-loop simulation");
  cmd->add_flag("--no-witness", a->no_witness,
                "skip the witness search from the claimed-infeasible samples and from the "
                "claimed-FR samples the simulation did not take to the goal (no "
                "witness_infeasible or witness_fr check; simulation_fr then decides the FR "
                "claim)");
  cmd->add_option("--witness-budget", opt.witness_search.budget,
                  "integrations the witness search may spend per searched sample")
      ->capture_default_str()
      ->check(AtLeast(1));
  cmd->add_option("--witness-beam", opt.witness_search.beam,
                  "states the witness search keeps per step (the best by F, one per cell, a "
                  "quarter drawn at random from the rest)")
      ->capture_default_str()
      ->check(InRange(1, 1 << 20));
  cmd->add_flag("--witness-revisit", opt.witness_search.revisit,
                "let the witness search's successors re-enter cells an earlier beam held "
                "(default: closed, so a beam circling where it cannot survive dies)");
  cmd->add_option("--between-samples", a->run.between_samples,
                  "true: the simulation (and witness search) count a step whose trajectory "
                  "meets a constraint at any time in (0, dt] as a violation; default: as the "
                  "run was solved (its result.json)");
  cmd->add_option("--min-certified", opt.min_certified,
                  "fraction of nodes that must get a certified sign")
      ->capture_default_str()
      ->check(InRange(0.0, 1.0));
  cmd->add_option("--min-success", opt.min_success,
                  "fraction of claimed-FR samples that must reach the goal (with a witness: "
                  "witness_fr; without: simulation_fr)")
      ->capture_default_str()
      ->check(InRange(0.0, 1.0));
  cmd->add_option("--band-cells", opt.band_cells,
                  "ACC: braking-condition disagreements allowed within this many cells of the "
                  "exact boundary")
      ->capture_default_str()
      ->check(AtLeast(0.0));
  cmd->add_option("--max-memory", a->run.max_memory,
                  "refuse to verify when the estimate (the rebuilt table and the checks' "
                  "arrays) exceeds this: whole bytes, or with a k/M/G suffix; default: "
                  "MemAvailable");
  cmd->add_option("--interval-sweeps", opt.intervals.max_sweeps,
                  "interval-iteration tightening sweeps at most")
      ->capture_default_str()
      ->check(AtLeast(0));
  cmd->add_flag("--interval-tighten", a->interval_tighten,
                "keep sweeping the interval bracket after a sweep decides no further node's "
                "sign (a tighter certified max |F - F*|; by default the sweeps stop there)");
  cmd->add_option("--contraction-pairs", opt.contraction_pairs,
                  "random pairs for the contraction check")
      ->capture_default_str()
      ->check(AtLeast(0));
  cmd->add_option("--threads", a->run.threads, ThreadsHelp());
  cmd->add_flag("--quiet,-q", a->run.quiet, "no progress on stderr");
  cmd->footer(
      "Exit codes: 0 every check passed, 1 some check failed its tolerance (named in the "
      "summary and verify.json), 2 bad input (not a run, missing or corrupt arrays).");
  cmd->callback([a, exit_code]() { *exit_code = RunVerify(*a); });
}

}  // namespace frdp::cli
