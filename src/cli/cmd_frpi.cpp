// frdp frpi: Feasible Reachable Policy Iteration (paper Alg. 2) beside F* (eq. 9), V* (eq. 8)
// and the baselines' certificates, or the evaluation of a user's policy (--evaluate). The
// pipeline is analysis/frpi_run.h; this file parses the flags and prints.
#include <cmath>
#include <cstdio>
#include <memory>
#include <optional>

#include "analysis/frpi_run.h"
#include "cli/commands.h"
#include "cli/problem_options.h"
#include "common/error.h"

namespace frdp::cli {
namespace {

struct FrpiArgs {
  analysis::ProblemArgs problem;
  std::string evaluate;  // a policy.npy to evaluate instead of running FRPI
  std::optional<std::string> evaluation;
  std::optional<long long> direct_max_free_nodes;
  std::optional<int> max_iterations, evaluation_sweeps, initial_action;
  std::optional<double> goal_value, penalty;
  bool sweeps_to_region = false;
};

// The request of the flags; bad values throw UserError naming the flag.
analysis::FrpiRequest Request(const FrpiArgs& a, const analysis::Problem& p) {
  FRDP_THROW_UNLESS(p.solver.semantics == Semantics::kExpected,
                    "frdp frpi uses expected semantics only (V^pi and F^pi are linear "
                    "systems); drop --semantics sure");
  analysis::FrpiRequest req;
  FrpiOptions& o = req.frpi;
  o.direct_max_free_nodes = a.direct_max_free_nodes.value_or(o.direct_max_free_nodes);
  FRDP_THROW_UNLESS(o.direct_max_free_nodes >= 0,
                    Str("--direct-max-nodes must be >= 0, got ", o.direct_max_free_nodes));
  o.max_iterations = a.max_iterations.value_or(o.max_iterations);
  FRDP_THROW_UNLESS(o.max_iterations >= 1,
                    Str("--max-iterations must be >= 1, got ", o.max_iterations));
  const int A = p.model->num_actions();
  FRDP_THROW_UNLESS(
      !a.initial_action || (*a.initial_action >= 0 && *a.initial_action < A),
      Str("--initial-action must be in [0, ", A, "), got ", a.initial_action.value_or(-1)));
  FRDP_THROW_UNLESS(!a.penalty || (*a.penalty >= 0 && std::isfinite(*a.penalty)),
                    Str("--penalty must be > 0, got ", a.penalty.value_or(0)));
  FRDP_THROW_UNLESS(!a.goal_value || std::isfinite(*a.goal_value),
                    Str("--goal-value must be finite, got ", a.goal_value.value_or(0)));
  if (a.sweeps_to_region) {
    o.evaluation = Evaluation::kIterative;
  } else if (a.evaluation) {
    o.evaluation = ParseEnum<Evaluation>(*a.evaluation);
  }
  o.evaluation_sweeps = a.evaluation_sweeps.value_or(o.evaluation_sweeps);
  FRDP_THROW_UNLESS(
      o.evaluation_sweeps >= 0,
      Str("--evaluation-sweeps must be >= 0 (0 = to the tolerance), got ", o.evaluation_sweeps));
  FRDP_THROW_UNLESS(o.evaluation_sweeps == 0 || o.evaluation != Evaluation::kDirect,
                    "--evaluation-sweeps needs iterative evaluation, not --evaluation direct");
  req.goal_value = a.goal_value;
  req.initial_action = a.initial_action;
  req.penalty = a.penalty;
  req.evaluate = a.evaluate;
  req.sweeps_to_region = a.sweeps_to_region;
  return req;
}

void Print(const analysis::Problem& p, const analysis::FrpiReport& r, const std::string& dir) {
  auto ll = [](std::int64_t v) { return static_cast<long long>(v); };
  if (r.evaluated) {
    const analysis::EvaluatedPolicy& e = *r.evaluated;
    std::printf("evaluated %s on %s: FR %lld (maximum FR region %lld), bound %.3g\n",
                e.path.c_str(), p.grid.name().c_str(), ll(e.fr_vs_maximum_fr.count),
                ll(e.fr_vs_maximum_fr.reference_count), e.evaluation.f_eval.bound);
  } else {
    std::printf(
        "FRPI on %s/%s: %s after %zu iterations (%lld sweeps), FR %lld, F* FR %lld, "
        "label mismatches %lld\n",
        p.model->name().c_str(), p.grid.name().c_str(),
        r.converged() ? "policy stable" : "iteration limit", r.frpi.trace.size(),
        ll(r.frpi.total_sweeps), ll(r.frpi.trace.back().fr),
        ll(r.frpi_vs_maximum_fr.reference_count), ll(r.label_mismatches));
    std::printf("  max|V - V*| on FR %.3g, region shrank in %lld iterations\n", r.max_abs_dV_on_fr,
                ll(r.region_shrinks));
    std::printf("  eq. 8's optimal policy: FR %lld of F*'s, differs from FRPI's at %lld nodes\n",
                ll(r.pi8_vs_maximum_fr.count), ll(r.pi8_policy_differences));
    if (r.sweeps_to_region) std::printf("%s\n", r.sweeps_to_region->table_row.c_str());
  }
  std::printf("  wrote %s\n", dir.c_str());
}

int RunFrpiCommand(const FrpiArgs& a) {
  const analysis::Problem p = analysis::ResolveProblem(a.problem);
  const analysis::FrpiRequest req = Request(a, p);
  Progress progress(!a.problem.quiet);
  const analysis::FrpiReport r = analysis::RunFrpiAnalysis(p, req, progress);
  Print(p, r, analysis::WriteFrpiRun(p, r));
  return r.evaluated || r.converged() ? 0 : 3;
}

}  // namespace

void AddFrpiCommand(CLI::App& app, int* exit_code) {
  auto args = std::make_shared<FrpiArgs>();
  const FrpiOptions defaults;
  CLI::App* cmd = app.add_subcommand(
      "frpi",
      "Feasible Reachable Policy Iteration (Alg. 2) beside F*, V* (eq. 8) and the baselines' "
      "certificates (FPI's G, discounted HJ V_h, penalty value); writes policy.npy, F.npy, "
      "V.npy, V_star.npy, F_star.npy, G.npy, Vh.npy, Vp.npy, region.npy, fr_history.npy, "
      "trace.json, trace.csv, result.json");
  AddProblemOptions(cmd, &args->problem);
  cmd->add_option("--evaluate", args->evaluate,
                  "evaluate this policy (.npy of action indices on the run's grid) instead of "
                  "running FRPI: writes its F^pi and V^pi");
  cmd->add_option("--evaluation", args->evaluation,
                  Str("how F^pi and V^pi are solved: auto (direct if the free nodes are at most "
                      "--direct-max-nodes), iterative, or direct (UMFPACK) (default ",
                      ToString(defaults.evaluation), ")"));
  cmd->add_option("--direct-max-nodes", args->direct_max_free_nodes,
                  Str("auto's limit on free nodes for the direct solve, >= 0 (default ",
                      defaults.direct_max_free_nodes, ")"));
  cmd->add_option("--max-iterations", args->max_iterations,
                  Str("FRPI iteration limit, >= 1 (default ", defaults.max_iterations, ")"));
  cmd->add_option(
      "--evaluation-sweeps", args->evaluation_sweeps,
      Str("truncated evaluation (modified policy iteration): at most K sweeps of "
          "V^pi and of F^pi per iteration (K >= 0), warm-started; FRPI stops when the policy "
          "is stable and both evaluations have converged (default ",
          defaults.evaluation_sweeps, ": evaluate fully)"));
  cmd->add_option(
      "--initial-action", args->initial_action,
      "initial policy: this action everywhere, in [0, A) (default: the middle index A/2)");
  cmd->add_option(
      "--goal-value", args->goal_value,
      "V at the goal nodes and goal sink (terminal value, finite); default: goal_reward/(1-gamma) "
      "for continuous models (absorbing goal paying r = goal_reward per step), 0 for "
      "tabular ones (FrozenLake pays +1 on the transition into G)");
  cmd->add_option("--penalty", args->penalty,
                  "violation penalty of the penalty-reward baseline, finite >= 0 (default "
                  "max|r|/(1-gamma))");
  cmd->add_flag("--sweeps-to-region", args->sweeps_to_region,
                "also count sweeps until FRPI's and FPI's region estimates stay within 1% of "
                "their final regions (forces iterative evaluation; prints a table row)");
  cmd->footer("Exit codes: 0 policy stable, 2 bad input (nothing written), 3 iteration limit.");
  cmd->callback([args, exit_code]() { *exit_code = RunFrpiCommand(*args); });
}

}  // namespace frdp::cli
