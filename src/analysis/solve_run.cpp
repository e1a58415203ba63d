#include "analysis/solve_run.h"

#include <chrono>
#include <filesystem>
#include <optional>

#include "analysis/contours.h"
#include "analysis/figures.h"
#include "analysis/run_record.h"
#include "analysis/warm_start.h"
#include "common/error.h"
#include "io/npy.h"
#include "io/run_dir.h"
#include "solve/memory_estimate.h"

namespace frdp::analysis {
namespace {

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

}  // namespace

SolveOutcome DescribeSolution(Problem p, const TableSummary& table, FrSolution sol,
                              double held_bytes) {
  SolveOutcome o;
  o.solution = std::move(sol);
  o.regions = ProblemRegions(p, o.solution.F, o.solution.summary.bound);
  nlohmann::json& j = o.result;
  j = DescribeRun(p, table);
  j["command"] = "solve";
  j["method"] = "risky-bellman";
  j["solver"] = DescribeSolve(p.solver, o.solution.summary);
  j["sets"] = o.regions.ToJson();
  if (const ContinuousModel* c = p.continuous()) {
    // The estimate printed before the build, revised by the row runs found beyond its budget.
    const double beyond = table.stats.runs_beyond_budget_bytes;
    j["memory_estimate_bytes"] =
        EstimateSolveBytes(*c, p.grid, p.successors, p.solver.kernel, p.solver.precision) +
        held_bytes + beyond;
    if (beyond > 0) j["memory_estimate_runs_beyond_budget_bytes"] = beyond;
  }
  o.nodes = p.grid.size();
  o.successors_s = table.stats.seconds;
  o.problem = std::move(p);
  return o;
}

SolveOutcome ComputeSolve(Problem p, Progress& progress,
                          const std::optional<std::string>& warm_start) {
  std::optional<WarmStart> warm;  // checked before the table is built
  if (warm_start) warm = LoadWarmStart(p, *warm_start);
  p.successors.rewards = false;  // F* needs no rewards
  const double warm_bytes = warm ? WarmStartBytes(*warm, p.grid) : 0.0;
  const SuccessorTable table = BuildTable(p, progress, warm_bytes);
  const double gamma = p.model->gamma();
  FrSolution sol = SolveRiskyBellman(table, gamma, p.solver, progress,
                                     warm ? warm->OnNodes(p.grid) : std::vector<double>{});
  SolveOutcome o =
      DescribeSolution(std::move(p), SummarizeTable(table), std::move(sol), warm_bytes);
  if (warm) o.result["warm_start"] = warm->record;
  const Problem& q = o.problem;
  if (q.tabular()) {
    SolverOptions other = q.solver;
    const bool sure = q.solver.semantics == Semantics::kSure;
    other.semantics = sure ? Semantics::kExpected : Semantics::kSure;
    o.other_suffix = sure ? "_expected" : "_sure";
    o.other = SolveRiskyBellman(table, gamma, other, progress);
    o.other_regions = ProblemRegions(q, o.other->F, o.other->summary.bound);
    o.result["semantics" + o.other_suffix] = {{"solver", DescribeSolve(other, o.other->summary)},
                                              {"sets", o.other_regions.ToJson()}};
  }
  return o;
}

SolveReport WriteSolveRun(const SolveOutcome& o, const SolveRunOptions& options,
                          const std::string& out, double total_s, const RunExtra& extra) {
  const Problem& p = o.problem;
  const FrSolution& sol = o.solution;
  nlohmann::json j = o.result;
  const Slice slice = FigureSlice(p.grid, options.slice, std::nullopt);
  RunDir::ValidateTarget(out);
  RunDir dir(out);
  j["arrays"] = WriteArrays(dir, p.grid, sol, o.regions, "");
  std::vector<std::string> figures;
  auto figure = [&](const FrSolution& s, const std::string& suffix) {
    if (!options.figures) return;
    FigureData d{&s.F, &s.policy, s.summary.bound, s.summary.history, suffix, std::nullopt};
    for (const auto& f : WriteFigures(dir.Path("figures"), p, d, slice, false))
      figures.push_back("figures/" + std::filesystem::path(f).filename().string());
  };
  figure(sol, "");
  if (HasContours(p)) WriteContours(dir.Path(""), p, sol.F, sol.summary.bound, slice, false);
  WriteConvergence(dir, sol.summary, "convergence.csv");
  if (o.other) {
    j["arrays"].update(WriteArrays(dir, p.grid, *o.other, o.other_regions, o.other_suffix));
    figure(*o.other, o.other_suffix);
  }
  if (extra) extra(p, sol, dir, j, figures);
  j["figures"] = figures;
  j["timings"] = {
      {"successors_s", o.successors_s}, {"solve_s", sol.summary.seconds}, {"total_s", total_s}};
  WriteModelArrays(dir, *p.model, j);
  WriteResultJson(dir, j);
  dir.Commit();
  return {p.model->name(), p.grid.name(), dir.final_path(), sol.summary, o.regions, o.nodes};
}

SolveReport SolveAndWrite(Problem& p, const SolveRunOptions& options, Progress& progress,
                          std::chrono::steady_clock::time_point start, const RunExtra& extra) {
  const std::string out = p.out;
  SolveOutcome o = ComputeSolve(std::move(p), progress, options.warm_start);
  const SolveReport r = WriteSolveRun(o, options, out, SecondsSince(start), extra);
  p = std::move(o.problem);
  return r;
}

SolveReport RunSolve(const ProblemArgs& args, const SolveRunOptions& options) {
  const auto start = std::chrono::steady_clock::now();
  Problem p = ResolveProblem(args);
  RunDir::ValidateTarget(p.out);
  Progress progress(!args.quiet);
  return SolveAndWrite(p, options, progress, start, {});
}

}  // namespace frdp::analysis
