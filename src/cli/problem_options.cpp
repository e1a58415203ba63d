#include "cli/problem_options.h"

#include "common/error.h"
#include "dynamics/integrator.h"
#include "dynamics/successors.h"
#include "solve/solver.h"

namespace frdp::cli {

void AddProblemOptions(CLI::App* cmd, analysis::ProblemArgs* a) {
  const SolverOptions solver;
  const IntegratorOptions integrator;
  const auto dflt = [](const auto& v) { return Str(" (default ", v, ")"); };
  cmd->add_option("model", a->model_or_config,
                  "model name (see `frdp models`) or a config file CONFIG.toml")
      ->required();
  cmd->add_option("--grid,-g", a->grid,
                  "named grid (see `frdp grids`) or a grid .toml file; default: the model's");
  cmd->add_option("--set,-s", a->sets, "override a model parameter: --set name=value (repeatable)")
      ->take_all();
  cmd->add_option("--layout", a->layout,
                  "a task layout .toml (frdp layout): sets the model's goal_x, goal_y, "
                  "goal_radius, hazard_radius, hazard_k_x, hazard_k_y; --set wins");
  cmd->add_option("--out,-o", a->out, "output run directory (default runs/<model>-<grid>)");
  cmd->add_option("--method", a->method,
                  "fixed-point sweep: gauss-seidel or jacobi" + dflt(ToString(solver.method)));
  cmd->add_option("--kernel", a->kernel,
                  "risky-Bellman sweep: auto (the vectorised column sweep on "
                  "translation-invariant tables), columns, scalar" +
                      dflt(ToString(solver.kernel)));
  cmd->add_option("--precision", a->precision,
                  "value arrays of the column solve: float64, or float32 (float32 Gauss-Seidel "
                  "sweeps, float64 certification of the F written; 12 instead of 16 bytes per "
                  "node; stalls near residual 1e-7: pair with --tol 1e-6 or so, else it ends "
                  "precision_limit with the bound reached)" +
                      dflt(ToString(solver.precision)));
  cmd->add_option(
      "--tol", a->tol,
      "stop when the residual ||F - D F||_inf <= tol, in (0, inf)" + dflt(Short(solver.tol)));
  cmd->add_option("--max-sweeps", a->max_sweeps,
                  "sweep limit, in [1, 2^63)" + dflt(solver.max_sweeps));
  cmd->add_option("--blocks", a->blocks,
                  "Gauss-Seidel blocks (Gauss-Seidel within, Jacobi between), in [0, 2^31); "
                  "0: 16 on large tables, else 1; the block order of `mpirun frdp-mpi` "
                  "(default 0)");
  cmd->add_option("--semantics", a->semantics,
                  "expected or sure: E[F(x')] replaced by the worst successor; frdp solve also takes "
                  "sound (the certified bracket of a continuous model)" +
                      dflt(ToString(solver.semantics)));
  cmd->add_option("--rtol", a->rtol,
                  "ODE relative tolerance, in (0, inf)" + dflt(Short(integrator.rtol)));
  cmd->add_option("--atol", a->atol,
                  "ODE absolute tolerance, in (0, inf)" + dflt(Short(integrator.atol)));
  cmd->add_option("--max-memory", a->max_memory,
                  "refuse runs whose memory estimate exceeds this: whole bytes, or with a k/M/G "
                  "suffix, in [1, 2^50] bytes; default: MemAvailable");
  cmd->add_option("--threads", a->threads, ThreadsHelp());
  cmd->add_option("--table", a->table,
                  "successor storage (with --semantics sound also the bracket's predecessors): "
                  "auto (translation-invariant where the model's drift-free axes allow it), "
                  "explicit, invariant" +
                      dflt(ToString(SuccessorOptions{}.storage)));
  cmd->add_option("--goal-nodes", a->goal_nodes,
                  "terminal (F = 1 at nodes in the goal) or continue (continuous models: such "
                  "nodes hold the value of continuing, gamma max_a E[F(x')]; arrival is decided "
                  "at the exact successors either way, and a goal smaller than a cell is not "
                  "widened by interpolation); default terminal, or the config's [solver] "
                  "goal_nodes")
      ->check(CLI::IsMember({"terminal", "continue"}));
  cmd->add_option("--interpolation", a->interpolation,
                  "off-node values: multilinear (2^n corners) or simplex (Kuhn, n+1 corners); "
                  "default: the grid's (a grid file's `interpolation`, else multilinear)");
  cmd->add_option("--between-samples", a->between_samples,
                  "true: a step whose trajectory meets a constraint at any time in (0, dt] is a "
                  "violation (SUNDIALS root finding on h); false: constraints at the sample "
                  "times only; default: the model file's between_samples, on for model files "
                  "with obstacles, off for built-in models");
  cmd->add_option("--between-substeps", a->between_substeps,
                  Str("internal steps of at most dt / N while checking between samples, N in "
                      "[1, 1000000]") +
                      dflt(integrator.between.substeps))
      ->check(CLI::Range(1, 1000000));
  cmd->add_option("--hold", a->hold,
                  "held actions (continuous models): each step holds its action over K of the "
                  "model's steps, so dt and gamma become K dt and gamma^K, and the goal, the "
                  "constraints and the box are checked at each of the K samples (the first "
                  "terminal one decides); a policy held over K steps is one of the model's, so "
                  "its FR region is one of the model's with K times fewer interpolations per "
                  "trajectory; default 1, or the config's [integrator] hold")
      ->check(CLI::Range(1, 1000));
  cmd->add_flag("--quiet,-q", a->quiet, "no progress on stderr");
}

std::string ThreadsHelp() {
  return Str("OpenMP threads, in [1, ", analysis::MaxThreads(), "] (default: all cores)");
}

}  // namespace frdp::cli
