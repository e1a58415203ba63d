// frdp solve: F* by risky-Bellman iteration on a model's grid, written as a run directory.
#include <chrono>
#include <filesystem>
#include <cstdio>
#include <memory>

#include "cli/commands.h"
#include "cli/figures.h"
#include "cli/problem.h"
#include "common/error.h"
#include "io/npy.h"
#include "solve/memory_estimate.h"

namespace frdp::cli {
namespace {

struct SolveArgs {
  ProblemArgs problem;
  bool no_figures = false;
  std::vector<std::string> slice;
};

// Writes F, policy and region labels of one solution under `suffix` ("" or "_sure").
nlohmann::json WriteArrays(const RunDir& dir, const Grid& grid, const FrSolution& s,
                           const RegionReport& r, const std::string& suffix) {
  const auto shape = NodeShape(grid);
  const std::int64_t n = grid.size();
  WriteNpy(dir.Path("F" + suffix + ".npy"), shape, s.F.data());
  WriteNpy(dir.Path("policy" + suffix + ".npy"), shape, s.policy.data());
  std::vector<std::int8_t> labels(n);
  for (std::int64_t i = 0; i < n; ++i)
    labels[i] = static_cast<std::int8_t>(Classify(s.F[i], r.zero_tol));
  WriteNpy(dir.Path("region" + suffix + ".npy"), shape, labels.data());
  return {{"F" + suffix, {{"file", "F" + suffix + ".npy"}, {"dtype", "float64"}, {"shape", shape}}},
          {"policy" + suffix,
           {{"file", "policy" + suffix + ".npy"},
            {"dtype", "int32"},
            {"shape", shape},
            {"note", "greedy action index into 'actions'; -1 on goal and violating nodes"}}},
          {"region" + suffix,
           {{"file", "region" + suffix + ".npy"},
            {"dtype", "int8"},
            {"shape", shape},
            {"note", "1 FR (F > zero_tol), 0 feasible-unreachable, -1 infeasible"}}}};
}

void WriteConvergence(const RunDir& dir, const SolveSummary& s, const std::string& name) {
  std::string csv = "sweep,change\n";
  for (size_t k = 0; k < s.history.size(); ++k) csv += Str(k + 1, ",", s.history[k], "\n");
  WriteFileAtomic(dir.Path(name), csv);
}

int RunSolve(const SolveArgs& a) {
  const auto start = std::chrono::steady_clock::now();
  Problem p = ResolveProblem(a.problem);
  RunDir::ValidateTarget(p.out);
  Progress progress(!a.problem.quiet);
  p.successors.rewards = false;  // F* needs no rewards
  const SuccessorTable table = BuildTable(p, progress);
  const double gamma = p.model->gamma();
  const double cell = p.tabular() ? 1.0 : p.grid.cell_volume();
  const std::vector<double> levels = p.model->default_levels();

  const FrSolution sol = SolveRiskyBellman(table, gamma, p.solver, progress);
  const RegionReport regions =
      CountRegions(sol.F, table.num_nodes(), sol.summary.bound, cell, levels);

  nlohmann::json j = DescribeRun(p, table);
  j["command"] = "solve";
  j["method"] = "risky-bellman";
  j["solver"] = DescribeSolve(p.solver, sol.summary);
  j["sets"] = regions.ToJson();
  if (const ContinuousModel* c = p.continuous())
    j["memory_estimate_bytes"] = EstimateSolveBytes(*c, p.grid, p.successors);

  const plots::SliceSpec slice = plots::ParseSlice(p.grid, a.slice, "", false);
  RunDir dir(p.out);
  j["arrays"] = WriteArrays(dir, p.grid, sol, regions, "");
  std::vector<std::string> figures;
  auto figure = [&](const FrSolution& s, const std::string& suffix) {
    if (a.no_figures) return;
    FigureData d{&s.F, &s.policy, s.summary.bound, s.summary.history, suffix, std::nullopt};
    for (const auto& f : WriteFigures(dir.Path("figures"), p, d, slice))
      figures.push_back("figures/" + std::filesystem::path(f).filename().string());
  };
  figure(sol, "");
  WriteConvergence(dir, sol.summary, "convergence.csv");
  if (p.tabular()) {
    // Tabular models report both semantics (SPEC §3): the other one goes beside it.
    SolverOptions other = p.solver;
    const bool sure = p.solver.semantics == Semantics::kSure;
    other.semantics = sure ? Semantics::kExpected : Semantics::kSure;
    const std::string suffix = sure ? "_expected" : "_sure";
    const FrSolution s2 = SolveRiskyBellman(table, gamma, other, progress);
    const RegionReport r2 = CountRegions(s2.F, table.num_nodes(), s2.summary.bound, cell, levels);
    j["semantics" + suffix] = {{"solver", DescribeSolve(other, s2.summary)}, {"sets", r2.ToJson()}};
    j["arrays"].update(WriteArrays(dir, p.grid, s2, r2, suffix));
    figure(s2, suffix);
  }
  j["figures"] = figures;
  j["timings"] = {{"successors_s", table.stats().seconds},
                  {"solve_s", sol.summary.seconds},
                  {"total_s", SecondsSince(start)}};
  WriteResultJson(dir, j);
  dir.Commit();

  const auto& s = sol.summary;
  std::printf("%s on %s: %s after %lld sweeps, residual %.3g, bound %.3g\n",
              p.model->name().c_str(), p.grid.name().c_str(), ToString(s.termination).c_str(),
              static_cast<long long>(s.sweeps), s.residual, s.bound);
  std::printf(
      "  FR %lld  feasible %lld  infeasible %lld  unreachable %lld  (of %lld nodes)\n",
      static_cast<long long>(regions.fr.count), static_cast<long long>(regions.feasible.count),
      static_cast<long long>(regions.infeasible.count),
      static_cast<long long>(regions.unreachable.count), static_cast<long long>(table.num_nodes()));
  std::printf("  wrote %s\n", dir.final_path().c_str());
  return s.termination == Termination::kConverged ? 0 : 3;
}

}  // namespace

void AddSolveCommand(CLI::App& app, int* exit_code) {
  auto args = std::make_shared<SolveArgs>();
  CLI::App* cmd = app.add_subcommand(
      "solve",
      "compute F* (risky Bellman iteration) on a grid; writes result.json, F.npy, policy.npy, "
      "region.npy and convergence.csv into the run directory");
  AddProblemOptions(cmd, &args->problem);
  cmd->add_flag("--no-figures", args->no_figures, "do not write figures/*.svg");
  cmd->add_option("--slice", args->slice,
                  "for >2-D models, the slice the figure shows: --slice theta=0 (repeatable)")
      ->take_all();
  cmd->footer(
      "Exit codes: 0 converged, 2 bad input (nothing written), 3 sweep limit reached "
      "(results written, not converged).");
  cmd->callback([args, exit_code]() { *exit_code = RunSolve(*args); });
}

}  // namespace frdp::cli
