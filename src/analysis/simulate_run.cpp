#include "analysis/simulate_run.h"

#include <omp.h>

#include <cmath>
#include <exception>
#include <filesystem>
#include <limits>
#include <random>

#include "analysis/problem.h"
#include "analysis/run_record.h"
#include "common/error.h"
#include "grid/slice.h"
#include "io/npy.h"
#include "io/run_dir.h"
#include "plots/run_figures.h"

namespace fs = std::filesystem;

namespace frdp::analysis {
namespace {

using control::Outcome;

// Seeded uniform draws from the claimed FR region: non-terminal states with F(x) > bound.
std::vector<std::vector<double>> SampleClaimedFr(const ContinuousModel& model, const Grid& grid,
                                                 const double* F, double bound, int count,
                                                 std::uint64_t seed) {
  std::mt19937_64 rng(seed);
  std::vector<std::uniform_real_distribution<double>> coord;
  for (const Axis& a : grid.axes()) coord.emplace_back(a.lo, a.hi);
  const std::unique_ptr<ModelWorkspace> ws = model.NewWorkspace();
  std::vector<std::vector<double>> out;
  std::vector<double> x(grid.dim());
  for (std::int64_t draws = 0; static_cast<int>(out.size()) < count; ++draws) {
    FRDP_THROW_UNLESS(draws < 50000000, Str("no claimed-FR state found in 50000000 draws"));
    for (int d = 0; d < grid.dim(); ++d) x[d] = coord[d](rng);
    if (model.Violates(x.data(), ws.get()) || model.InGoal(x.data(), ws.get())) continue;
    if (grid.Interpolate(x.data(), F) > bound) out.push_back(x);
  }
  return out;
}

SimulatedTrajectory Run(control::Controller& c, const Grid& grid, const double* F,
                        std::vector<double> x, int steps) {
  SimulatedTrajectory t;
  t.states.push_back(x);
  t.values.push_back(grid.Interpolate(x.data(), F));
  std::vector<double> next(x.size());
  for (int k = 0; k < steps; ++k) {
    const control::ControlStep s = c.Act(x.data(), next.data());
    t.actions.push_back(s.action);
    t.states.push_back(next);
    t.values.push_back(s.value);
    x.swap(next);
    if (s.terminal != control::kNotTerminal) {
      t.outcome = s.terminal;
      break;
    }
  }
  return t;
}

// The F slice through the first start (hidden axes at its nearest nodes), every trajectory
// drawn in its free axes.
std::string Figure(const Problem& p, const double* F, double bound, const SimulateReport& r) {
  const Grid& g = p.grid;
  std::string spec;
  for (int d = 2; d < g.dim(); ++d)
    spec += Str(spec.empty() ? "" : ",", g.axis(d).name, "=", r.trajectories[0].states[0][d]);
  const Slice slice = ParseSlice(g, spec, 0, 1);
  const std::vector<double> values(F, F + g.size());
  plots::FHeatmapInput in{
      *p.model,
      g,
      values,
      bound,
      p.model->default_levels(),
      slice,
      false,
      Str(p.model->name(), ": closed-loop trajectories (", slice.Describe(g), ")")};
  const char* colors[] = {"#00a651", "#d62728", "#ff7f0e", "#7f7f7f", "#9467bd"};
  for (int o = 0; o < 5; ++o) {
    plots::Overlay ov;
    ov.label = ToString(static_cast<Outcome>(o));
    ov.color = colors[o];
    ov.width = 1.2;
    for (const SimulatedTrajectory& t : r.trajectories) {
      if (static_cast<int>(t.outcome) != o) continue;
      std::vector<plots::Point2> line;
      for (const auto& x : t.states) line.push_back({x[slice.ax], x[slice.ay]});
      ov.lines.push_back(std::move(line));
    }
    if (!ov.lines.empty()) in.overlays.push_back(std::move(ov));
  }
  return plots::FHeatmapSvg(in);
}

}  // namespace

void CheckState(const Grid& grid, const double* x, std::size_t values, const std::string& what) {
  FRDP_THROW_UNLESS(static_cast<int>(values) == grid.dim(),
                    Str(what, " has ", values, " values, the model ", grid.dim(), " states"));
  std::string text;
  for (int d = 0; d < grid.dim(); ++d) text += Str(d ? ", " : "", x[d]);
  for (int d = 0; d < grid.dim(); ++d)
    FRDP_THROW_UNLESS(std::isfinite(x[d]),
                      Str(what, " (", text, ") is not finite on axis '", grid.axis(d).name, "'"));
  const int face = grid.OutsideFace(x);
  if (face < 0) return;
  const Axis& a = grid.axis(face / 2);
  throw UserError(Str(what, " (", text, ") lies outside the grid's box: ", a.name, " = ",
                      x[face / 2], " not in [", a.lo, ", ", a.hi, "]"));
}

double RunBound(const nlohmann::json& result) {
  const auto s = result.find("solver");
  return s != result.end() && s->is_object() ? s->value("bound", 0.0) : 0.0;
}

SimulateReport Simulate(const SimulateInput& in, const SimulateRunOptions& o, Progress* progress) {
  SetThreads(o.threads);
  FRDP_THROW_UNLESS(o.steps >= 1, Str("--steps must be >= 1, got ", o.steps));
  FRDP_THROW_UNLESS(o.samples >= 0, Str("--samples must be >= 0, got ", o.samples));
  const Problem& p = in.problem;
  const ContinuousModel* model = p.continuous();
  FRDP_THROW_UNLESS(model, Str("run '", in.run, "' is of a tabular model: nothing to simulate"));
  const Grid& grid = p.grid;
  std::vector<std::vector<double>> starts = o.starts;
  for (size_t i = 0; i < starts.size(); ++i)
    CheckState(grid, starts[i].data(), starts[i].size(),
               starts.size() == 1 ? o.start_name : Str(o.start_name, " ", i));
  for (auto& x : SampleClaimedFr(*model, grid, in.F, in.bound, o.samples, o.seed))
    starts.push_back(x);
  FRDP_THROW_UNLESS(!starts.empty(), "nothing to simulate: give --from or --samples");
  for (auto& x : starts) grid.Wrap(x.data());

  SimulateReport r;
  const std::int64_t n = static_cast<std::int64_t>(starts.size());
  r.trajectories.resize(n);
  std::int64_t integrations = 0, done = 0;
  std::exception_ptr failure;  // an integration failure: rethrown after the region
  bool stop = false;
  if (progress) progress->Begin("simulating trajectories", n);
#pragma omp parallel reduction(+ : integrations)
  {
    control::Controller c(*model, grid, in.F, in.policy, o.controller, p.successors.integrator);
#pragma omp for schedule(dynamic, 1)
    for (std::int64_t i = 0; i < n; ++i) {
      bool stopped;
#pragma omp atomic read
      stopped = stop;
      if (stopped || (progress && progress->cancelled())) continue;
      try {
        r.trajectories[i] = Run(c, grid, in.F, starts[i], o.steps);
      } catch (...) {  // an exception must not leave an OpenMP region
#pragma omp critical(frdp_simulate_failure)
        if (!failure) failure = std::current_exception();
#pragma omp atomic write
        stop = true;
      }
      std::int64_t now;
#pragma omp atomic capture
      now = ++done;
      if (progress && omp_get_thread_num() == 0) progress->Update(now);
    }
    integrations += c.integrations();
  }
  if (failure) std::rethrow_exception(failure);
  if (progress) progress->End();  // throws Cancelled if the observer asked to stop
  r.integrations = integrations;

  nlohmann::json& j = r.json;
  j["run"] = in.run;
  j["model"] = model->name();
  j["controller"] = ToString(o.controller);
  j["steps"] = o.steps;
  j["seed"] = o.seed;
  j["integrations"] = integrations;
  const bool between = p.successors.integrator.between.on;
  if (between) j["between_samples_substeps"] = p.successors.integrator.between.substeps;
  j["actions"] = model->actions();
  nlohmann::json counts = nlohmann::json::object(), traj = nlohmann::json::array();
  for (int k = 0; k < (between ? 5 : 4); ++k) counts[ToString(static_cast<Outcome>(k))] = 0;
  for (const SimulatedTrajectory& t : r.trajectories) {
    counts[ToString(t.outcome)] = counts[ToString(t.outcome)].get<int>() + 1;
    traj.push_back({{"x0", t.states.front()},
                    {"F0", t.values.front()},
                    {"outcome", ToString(t.outcome)},
                    {"steps", t.actions.size()},
                    {"x_end", t.states.back()}});
  }
  j["outcomes"] = counts;
  j["trajectories"] = traj;
  return r;
}

SimulateArrays TrajectoryArrays(const SimulateReport& r, int dim, int steps) {
  SimulateArrays a;
  const std::int64_t n = r.trajectories.size(), S = steps;
  a.n = n, a.steps = S, a.dim = dim;
  const double nan = std::numeric_limits<double>::quiet_NaN();
  a.states.assign(n * (S + 1) * dim, nan);
  a.actions.assign(n * S, -1);
  a.values.assign(n * (S + 1), nan);
  a.outcome.resize(n);
  a.length.resize(n);
  for (std::int64_t i = 0; i < n; ++i) {
    const SimulatedTrajectory& t = r.trajectories[i];
    a.outcome[i] = static_cast<double>(t.outcome);
    a.length[i] = static_cast<double>(t.actions.size());
    for (size_t k = 0; k < t.states.size(); ++k) {
      for (int d = 0; d < dim; ++d) a.states[(i * (S + 1) + k) * dim + d] = t.states[k][d];
      a.values[i * (S + 1) + k] = t.values[k];
      if (k < t.actions.size()) a.actions[i * S + k] = t.actions[k];
    }
  }
  return a;
}

void WriteSimulation(const SimulateInput& in, const SimulateReport& r, const SimulateRunOptions& o,
                     const std::string& dir) {
  const Grid& grid = in.problem.grid;
  const int dim = grid.dim();
  const SimulateArrays a = TrajectoryArrays(r, dim, o.steps);
  std::string csv = "trajectory,step";
  for (const Axis& ax : grid.axes()) csv += "," + ax.name;
  csv += ",action,F\n";
  for (std::int64_t i = 0; i < a.n; ++i) {
    const SimulatedTrajectory& t = r.trajectories[i];
    for (size_t k = 0; k < t.states.size(); ++k) {
      csv += Str(i, ",", k);
      for (int d = 0; d < dim; ++d) csv += Str(",", t.states[k][d]);
      csv += k < t.actions.size() ? Str(",", t.actions[k]) : std::string(",");
      csv += Str(",", t.values[k], "\n");
    }
  }
  RunDir out(dir, kSimulateMarker);
  WriteNpy(out.Path("states.npy"), {a.n, a.steps + 1, a.dim}, a.states.data());
  WriteNpy(out.Path("actions.npy"), {a.n, a.steps}, a.actions.data());
  WriteNpy(out.Path("F.npy"), {a.n, a.steps + 1}, a.values.data());
  WriteNpy(out.Path("outcome.npy"), {a.n}, a.outcome.data());
  WriteNpy(out.Path("length.npy"), {a.n}, a.length.data());
  WriteFileAtomic(out.Path("trajectories.csv"), csv);
  if (o.figure && dim >= 2)
    WriteFileAtomic(out.Path("trajectories.svg"), Figure(in.problem, in.F, in.bound, r));
  WriteFileAtomic(out.Path(kSimulateMarker), r.json.dump(2) + "\n");
  out.Commit();
}

SimulateReport RunSimulate(const SimulateRunOptions& o) {
  nlohmann::json result;
  const Problem p = LoadRunProblem(o.run, &result);
  FRDP_THROW_UNLESS(p.continuous(),
                    Str("run '", o.run, "' is of a tabular model: nothing to simulate"));
  const std::vector<double> F = ReadNodeArray(o.run, "F.npy", p.grid).data;
  const std::vector<std::int32_t> policy = ReadPolicyArray(o.run, "policy.npy", p.grid);
  const SimulateInput in{p, F.data(), policy.data(), RunBound(result), o.run};
  const std::string dir = o.out.empty() ? (fs::path(o.run) / "simulate").string() : o.out;
  RunDir::ValidateTarget(dir, kSimulateMarker);  // refuse before the integrations
  SimulateReport r = Simulate(in, o);
  r.dir = dir;
  WriteSimulation(in, r, o, r.dir);
  return r;
}

}  // namespace frdp::analysis
