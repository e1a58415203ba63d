#include "plots/run_figures.h"

#include <algorithm>
#include <cmath>
#include <limits>
#include <sstream>

#include "common/error.h"
#include "plots/contour.h"
#include "plots/svg.h"

namespace frdp::plots {

Field2D SliceField(const Grid& g, const std::vector<double>& values, const Slice& s,
                   bool project_max, std::string* description) {
  const Axis& ax = g.axis(s.ax);
  const Axis& ay = g.axis(s.ay);
  Field2D f;
  f.x_name = ax.name;
  f.x_unit = ax.unit;
  f.y_name = ay.name;
  f.y_unit = ay.unit;
  f.x_lo = ax.lo;
  f.x_hi = ax.node(ax.n - 1);
  f.y_lo = ay.lo;
  f.y_hi = ay.node(ay.n - 1);
  f.nx = ax.n;
  f.ny = ay.n;
  f.xs = ax.nodes;  // empty on a uniform axis
  f.ys = ay.nodes;
  f.v.assign(static_cast<size_t>(ax.n) * ay.n, -std::numeric_limits<double>::infinity());
  std::string desc;
  if (!project_max) {
    std::vector<int> node = s.fixed;
    for (int d = 0; d < g.dim(); ++d) {
      if (d == s.ax || d == s.ay) continue;
      desc += (desc.empty() ? "" : ", ") + g.axis(d).name + " = " + Short(g.axis(d).node(node[d]), 4);
    }
    for (int i = 0; i < ax.n; ++i)
      for (int j = 0; j < ay.n; ++j) {
        node[s.ax] = i;
        node[s.ay] = j;
        f.v[static_cast<size_t>(i) * ay.n + j] = values[g.Index(node.data())];
      }
  } else {
    std::vector<int> multi(g.dim());
    for (std::int64_t k = 0; k < g.size(); ++k) {
      g.Multi(k, multi.data());
      double& cell = f.v[static_cast<size_t>(multi[s.ax]) * ay.n + multi[s.ay]];
      cell = std::max(cell, values[k]);
    }
    for (int d = 0; d < g.dim(); ++d)
      if (d != s.ax && d != s.ay) desc += (desc.empty() ? "" : ", ") + g.axis(d).name;
    desc = "max over " + desc;
  }
  if (description) *description = desc;
  return f;
}

std::string FHeatmapSvg(const FHeatmapInput& in) {
  std::string slice_desc;
  const Field2D f = SliceField(in.grid, in.F, in.slice, in.project_max, &slice_desc);
  HeatmapOptions opt;
  opt.title = in.title;
  opt.subtitle = slice_desc.empty() ? Str("grid ", in.grid.name(), ", ", in.grid.size(), " nodes")
                                    : Str("slice: ", slice_desc);
  opt.value_label = "F";
  const double tol = in.bound;
  opt.contours.push_back({tol, "FR boundary {F > 0}", "#111111", false, 2.2, 0.0, true});
  opt.contours.push_back({-tol, "feasible boundary {F >= 0}", "#7a0177", true, 1.6, 0.0, false});
  const double gamma = in.model.gamma();
  const char* colors[] = {"#1b7837", "#e08214", "#2166ac", "#b2182b"};
  for (size_t k = 0; k < in.levels.size(); ++k) {
    const double L = in.levels[k];
    const double N = std::log(L) / std::log(gamma);
    opt.contours.push_back({L,
                            Str("F = ", Short(L, 4), " (", static_cast<int>(std::floor(N)), "-step FR)"),
                            colors[k % 4], true, 1.2, 0.0, false});
  }
  if (const auto* c = dynamic_cast<const ContinuousModel*>(&in.model)) {
    // Constraint lines and goal outline on a fine raster of the slice (exact functions, not
    // node values), other coordinates fixed as in the slice.
    const int R = 400;
    std::vector<double> x(in.grid.dim());
    for (int d = 0; d < in.grid.dim(); ++d) x[d] = in.grid.axis(d).node(in.slice.fixed[d]);
    const std::vector<std::string> names = c->constraint_names();
    std::vector<double> h(c->num_constraints());
    std::vector<Field2D> hf(c->num_constraints());
    Field2D gf;
    auto setup = [&](Field2D& r) {
      r = f;
      r.nx = R;  // a uniform raster of the slice's extent
      r.ny = R;
      r.xs.clear();
      r.ys.clear();
      r.v.assign(static_cast<size_t>(R) * R, 0.0);
    };
    for (auto& r : hf) setup(r);
    setup(gf);
    const std::unique_ptr<ModelWorkspace> ws = c->NewWorkspace();
    for (int i = 0; i < R; ++i)
      for (int j = 0; j < R; ++j) {
        x[in.slice.ax] = f.x_lo + (f.x_hi - f.x_lo) * i / (R - 1);
        x[in.slice.ay] = f.y_lo + (f.y_hi - f.y_lo) * j / (R - 1);
        c->Constraints(x.data(), h.data(), ws.get());
        for (int k = 0; k < c->num_constraints(); ++k) hf[k].v[size_t(i) * R + j] = -h[k];
        gf.v[size_t(i) * R + j] = c->InGoal(x.data(), ws.get()) ? 1.0 : -1.0;
      }
    for (int k = 0; k < c->num_constraints(); ++k) {
      auto lines = LevelCurves(hf[k], 0.0);
      if (lines.empty()) continue;
      opt.overlays.push_back({"constraint " + names[k], lines, "#000000", true, false, 0.0, 1.4});
    }
    auto goal = RegionBoundaries(SuperlevelRegions(gf, 0.0, false));
    if (!goal.empty()) opt.overlays.push_back({"goal", goal, "#00a651", false, true, 0.35, 1.6});
  }
  opt.overlays.insert(opt.overlays.end(), in.overlays.begin(), in.overlays.end());
  return HeatmapFigure(f, opt);
}

std::string ConvergenceSvg(const std::vector<double>& change, const std::string& title) {
  Series s;
  s.label = "||F_{k+1} - F_k||_inf";
  for (size_t k = 0; k < change.size(); ++k) {
    s.x.push_back(static_cast<double>(k + 1));
    s.y.push_back(change[k]);
  }
  LineChartOptions opt;
  opt.title = title;
  opt.x_label = "sweep";
  opt.y_label = "sup-norm change";
  opt.log_y = true;
  return LineChart({s}, opt);
}

std::string MapSvg(const TabularModel& model, const std::vector<double>& F,
                   const std::vector<std::int32_t>& policy, const std::string& title) {
  const auto map = model.map_rows();
  FRDP_THROW_UNLESS(!map.empty(), Str("model '", model.name(), "' has no map to draw"));
  std::vector<double> v(F.begin(), F.begin() + model.num_states());
  std::vector<int> a(policy.begin(), policy.begin() + model.num_states());
  FrozenLakeOptions opt;
  opt.title = title;
  opt.subtitle = "F per cell; arrows: greedy action";
  return FrozenLakeFigure(map, v, a, opt);
}

std::string SnapshotsSvg(const Grid& grid, const Slice& slice, bool project_max,
                         const std::vector<std::vector<RegionSnapshot>>& rows,
                         const std::vector<double>& reference, const std::string& reference_label,
                         const std::string& title) {
  std::string desc;
  const Field2D ref = SliceField(grid, reference, slice, project_max, &desc);
  std::vector<Panel> panels;
  int columns = 1;
  for (const auto& row : rows) columns = std::max(columns, static_cast<int>(row.size()));
  for (const auto& row : rows) {
    for (int k = 0; k < columns; ++k) {
      Panel p;
      if (k < static_cast<int>(row.size())) {
        p.title = row[k].title;
        PanelLayer region{SliceField(grid, row[k].region, slice, project_max, nullptr), {}};
        region.levels.push_back(
            {0.5, k == 0 ? "region of the snapshot" : "", "#b2182b", false, 1.4, 0.45, true});
        p.layers.push_back(region);
        PanelLayer r{ref, {}};
        r.levels.push_back({0.5, k == 0 ? reference_label : "", "#111111", true, 1.4, 0.0, true});
        p.layers.push_back(r);
      }
      panels.push_back(p);
    }
  }
  SmallMultiplesOptions opt;
  opt.title = title;
  opt.subtitle = desc.empty() ? "" : "slice: " + desc;
  opt.columns = columns;
  return SmallMultiples(panels, opt);
}

std::string BracketSvg(const Grid& grid, const Slice& slice, const std::vector<double>& inner,
                       const std::vector<double>& outer, const std::vector<double>& interpolated_fr,
                       const std::string& title) {
  std::string desc;
  const Field2D in = SliceField(grid, inner, slice, false, &desc);
  const Field2D out = SliceField(grid, outer, slice, false, nullptr);
  const Field2D fr = SliceField(grid, interpolated_fr, slice, false, nullptr);
  Panel bracket{"certified bracket", {}, {}};
  bracket.layers.push_back(
      {out, {{0.5, "outer region (undecided band shaded)", "#4393c3", false, 1.4, 0.25, true}}});
  bracket.layers.push_back({in, {{0.5, "inner region", "#1b7837", false, 1.4, 0.6, true}}});
  Panel interp{"interpolated F* > 0 of the same grid", {}, {}};
  interp.layers.push_back(
      {fr, {{0.5, "interpolated FR region", "#b2182b", false, 1.0, 0.35, true}}});
  interp.layers.push_back({out, {{0.5, "", "#4393c3", true, 1.2, 0.0, true}}});
  interp.layers.push_back({in, {{0.5, "", "#1b7837", true, 1.2, 0.0, true}}});
  SmallMultiplesOptions opt;
  opt.title = title;
  opt.subtitle = desc.empty() ? "" : "slice: " + desc;
  opt.columns = 2;
  return SmallMultiples({bracket, interp}, opt);
}

std::string RegionSizeSvg(const std::vector<SizeCurve>& curves, double reference_count,
                          const std::string& reference_label, const std::string& title,
                          const std::string& frpi_evaluation) {
  std::vector<Series> series;
  double x_max = 1;
  for (const auto& c : curves) {
    Series s;
    s.label = c.label;
    s.x = c.sweeps;
    s.y = c.count;
    s.markers = true;
    for (double x : c.sweeps) x_max = std::max(x_max, x);
    series.push_back(s);
  }
  Series ref;
  ref.label = reference_label;
  ref.x = {0, x_max};
  ref.y = {reference_count, reference_count};
  ref.dashed = true;
  ref.color = "#111111";
  series.push_back(ref);
  LineChartOptions opt;
  opt.title = title;
  if (frpi_evaluation.find("direct") != std::string::npos)
    opt.subtitle = "FRPI evaluates each policy by a direct solve, counted as one sweep";
  opt.x_label = "sweeps (operator applications)";
  opt.y_label = "nodes in the region";
  return LineChart(series, opt);
}

}  // namespace frdp::plots
