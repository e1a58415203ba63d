#include "analysis/plot_run.h"

#include <algorithm>
#include <cmath>
#include <filesystem>
#include <fstream>

#include "analysis/contours.h"
#include "analysis/figures.h"
#include "analysis/run_json.h"
#include "analysis/run_record.h"
#include "baselines/constraint_decay.h"
#include "common/error.h"
#include "io/csv.h"
#include "io/npy.h"
#include "io/run_dir.h"

namespace frdp::analysis {
namespace {

// One CSV cell as a finite number; throws UserError naming the file, line and column.
double CsvNumber(const std::string& cell, const std::string& path, int line,
                 const std::string& column) {
  const std::optional<double> v = ParseCsvNumber(cell);
  FRDP_THROW_UNLESS(
      v && std::isfinite(*v),
      Str(path, ":", line, ": column '", column, "' is not a finite number: '", cell, "'"));
  return *v;
}

// The rows of a run's CSV file as cells; the header row comes first.
std::vector<std::vector<std::string>> ReadCsv(const std::string& path) {
  std::vector<std::vector<std::string>> rows = ReadCsvFile(path);
  FRDP_THROW_UNLESS(!rows.empty() && !rows.front().empty(), Str(path, ": empty (no header row)"));
  return rows;
}

// The column `name` of a CSV's rows (header first) as numbers.
std::vector<double> CsvColumn(const std::vector<std::vector<std::string>>& rows,
                              const std::string& name, const std::string& path) {
  const auto& head = rows.front();
  const auto it = std::find(head.begin(), head.end(), name);
  FRDP_THROW_UNLESS(it != head.end(), Str(path, ": no column '", name, "'"));
  const size_t col = static_cast<size_t>(it - head.begin());
  std::vector<double> v;
  for (size_t r = 1; r < rows.size(); ++r) {
    if (rows[r].empty()) continue;  // a blank line
    FRDP_THROW_UNLESS(col < rows[r].size(),
                      Str(path, ":", r + 1, ": no value in column '", name, "'"));
    v.push_back(CsvNumber(rows[r][col], path, static_cast<int>(r + 1), name));
  }
  return v;
}

// convergence.csv: the change after each sweep (its second column); none for a run
// without one (frdp frpi).
std::vector<double> ReadHistory(const std::string& path) {
  if (!std::filesystem::exists(path)) return {};
  const auto rows = ReadCsv(path);
  FRDP_THROW_UNLESS(rows.front().size() >= 2, Str(path, ": expected two columns"));
  return CsvColumn(rows, rows.front()[1], path);
}

// trace.csv of an `frdp frpi` run: (cumulative sweeps, FR count) per iteration.
plots::SizeCurve ReadTrace(const std::string& path) {
  plots::SizeCurve c;
  c.label = "FRPI: FR region {F^pi > 0}";
  const auto rows = ReadCsv(path);
  c.count = CsvColumn(rows, "fr", path);
  c.sweeps = CsvColumn(rows, "cumulative_sweeps", path);
  return c;
}

// The figures' directory: absent (then created) or a directory.
void RequireOutputDirectory(const std::string& dir) {
  FRDP_THROW_UNLESS(!std::filesystem::exists(dir) || std::filesystem::is_directory(dir),
                    Str("--out '", dir, "' exists and is not a directory"));
}

// Up to `k` indices out of [0, n), evenly spread, first and last included.
std::vector<size_t> Spread(size_t n, size_t k) {
  std::vector<size_t> out;
  if (n == 0) return out;
  k = std::min(k, n);
  for (size_t i = 0; i < k; ++i) {
    const size_t v = k == 1 ? n - 1 : i * (n - 1) / (k - 1);
    if (out.empty() || out.back() != v) out.push_back(v);
  }
  return out;
}

// FRPI iterations against FPI sweeps, exact (the paper's Figs. 7-8), and region sizes.
std::vector<std::string> WriteFrpiFigures(const std::string& dir, const std::string& run,
                                          const Problem& p, const nlohmann::json& j,
                                          const Slice& slice, bool project_max) {
  const NpyArray hist = ReadNpy(run + "/fr_history.npy");
  const std::int64_t n = p.grid.size();
  FRDP_THROW_UNLESS(hist.shape.size() >= 2 && hist.size() % n == 0,
                    Str(run, "/fr_history.npy does not hold snapshots of the grid"));
  const NpyArray Fstar = ReadNpy(run + "/F_star.npy");
  FRDP_THROW_UNLESS(Fstar.size() == n, Str(run, "/F_star.npy has the wrong size"));
  const double star_bound =
      JsonField(j, run + "/result.json").at("risky_bellman").at("solver").at("bound").number();
  std::vector<double> reference(n);
  for (std::int64_t i = 0; i < n; ++i) reference[i] = Fstar.data[i] > star_bound ? 1.0 : 0.0;
  std::int64_t star_count = 0;
  for (double v : reference) star_count += v > 0.5;

  const plots::SizeCurve frpi_sizes = ReadTrace(run + "/trace.csv");
  std::vector<plots::RegionSnapshot> frpi_row;
  const size_t iters = static_cast<size_t>(hist.size() / n);
  for (size_t k : Spread(iters, 5)) {
    plots::RegionSnapshot s;
    s.region.resize(n);
    std::int64_t count = 0;
    for (std::int64_t i = 0; i < n; ++i) {
      s.region[i] = hist.data[k * n + i] > 0.5 ? 1.0 : 0.0;
      count += s.region[i] > 0.5;
    }
    s.title = Str("FRPI iteration ", k, ": ", count, " FR");
    frpi_row.push_back(std::move(s));
  }

  // FPI's feasible-region estimate {G <= rho} after each sweep of its value iteration.
  Progress quiet(false);
  SuccessorOptions opts = p.successors;
  opts.rewards = false;  // FPI's G needs no rewards
  const SuccessorTable t = p.tabular() ? BuildSuccessors(*p.tabular(), opts)
                                       : BuildSuccessors(*p.continuous(), p.grid, opts, quiet);
  std::vector<std::vector<double>> g_regions;
  plots::SizeCurve fpi_sizes;
  fpi_sizes.label = "FPI: feasible estimate {G <= " + Short(kFpiRho) + "}";
  SweepObserver observer = [&](const std::vector<double>& G) {
    std::vector<double> r(n);
    std::int64_t count = 0;
    for (std::int64_t i = 0; i < n; ++i) {
      r[i] = G[i] <= kFpiRho ? 1.0 : 0.0;
      count += r[i] > 0.5;
    }
    fpi_sizes.sweeps.push_back(static_cast<double>(fpi_sizes.sweeps.size() + 1));
    fpi_sizes.count.push_back(static_cast<double>(count));
    g_regions.push_back(std::move(r));
  };
  SolveConstraintDecay(t, p.model->gamma(), p.solver, observer);
  std::vector<plots::RegionSnapshot> fpi_row;
  for (size_t k : Spread(g_regions.size(), 5)) {
    plots::RegionSnapshot s;
    s.region = g_regions[k];
    s.title =
        Str("FPI sweep ", k + 1, ": ", static_cast<std::int64_t>(fpi_sizes.count[k]), " feasible");
    fpi_row.push_back(std::move(s));
  }

  std::filesystem::create_directories(dir);
  std::vector<std::string> written;
  const std::string snap = dir + "/frpi_vs_fpi.svg";
  WriteFileAtomic(snap,
                  plots::SnapshotsSvg(p.grid, slice, project_max, {frpi_row, fpi_row}, reference,
                                      Str("maximum FR region {F* > 0} (", star_count, " nodes)"),
                                      Str(p.model->name(), " on ", p.grid.name(),
                                          ": FRPI iterations (top) against FPI sweeps (bottom)")));
  written.push_back(snap);
  const std::string sizes = dir + "/region_sizes.svg";
  WriteFileAtomic(
      sizes,
      plots::RegionSizeSvg(
          {frpi_sizes, fpi_sizes}, static_cast<double>(star_count), "maximum FR region {F* > 0}",
          Str(p.model->name(), " on ", p.grid.name(), ": region size against sweeps"),
          j.at("frpi").value("evaluation", "")));
  written.push_back(sizes);
  return written;
}

}  // namespace

PlotReport RunPlot(const PlotRunOptions& a) {
  nlohmann::json j;
  Problem p = LoadRunProblem(a.run, &j);
  const NpyArray F = ReadNodeArray(a.run, "F.npy", p.grid);
  std::vector<std::int32_t> policy;
  if (p.tabular()) {
    const NpyArray P = ReadNodeArray(a.run, "policy.npy", p.grid);
    const int actions = p.model->num_actions();
    for (double v : P.data)
      FRDP_THROW_UNLESS(
          v == std::floor(v) && v >= -1 && v < actions,
          Str(a.run, "/policy.npy holds ", v, ", not an action index in [-1, ", actions - 1, "]"));
    policy.assign(P.data.begin(), P.data.end());
  }
  const Slice slice = FigureSlice(p.grid, a.slice, a.axes);
  FigureData d;
  d.F = &F.data;
  d.policy = &policy;
  // F of an `frdp frpi` run is F^pi, certified by frpi.f_bound; of a solve run, F*.
  const JsonField rj(j, a.run + "/result.json");
  d.bound = rj.contains("frpi") ? rj.at("frpi").at("f_bound").number()
                                : rj.at("solver").at("bound").number();
  d.history = ReadHistory(a.run + "/convergence.csv");
  const std::string dir = a.out.value_or(a.run + "/figures");
  RequireOutputDirectory(dir);
  if (!a.levels.empty()) {
    for (double L : a.levels)
      FRDP_THROW_UNLESS(L > 0 && L <= 1, Str("--levels must be in (0, 1], got ", L));
    d.levels = a.levels;
  }
  PlotReport r{WriteFigures(dir, p, d, slice, a.project_max)};
  if (HasContours(p))
    for (const auto& f : WriteContours(dir, p, F.data, d.bound, slice, a.project_max, a.levels))
      r.files.push_back(f);
  if (std::filesystem::exists(a.run + "/fr_history.npy") && p.grid.dim() >= 2) {
    for (const auto& f : WriteFrpiFigures(dir, a.run, p, j, slice, a.project_max))
      r.files.push_back(f);
  }
  return r;
}

}  // namespace frdp::analysis
