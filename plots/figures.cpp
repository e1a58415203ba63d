// The figure kinds: heatmap, small multiples, line chart, FrozenLake map.
#include <algorithm>
#include <cmath>
#include <limits>
#include <map>
#include <stdexcept>

#include "plots/contour.h"
#include "plots/figure_parts.h"
#include "plots/svg.h"

namespace frdp::plots {
namespace {

using namespace internal;

std::string AxisLabel(const std::string& name, const std::string& unit, const char* fallback) {
  const std::string n = name.empty() ? fallback : name;
  return unit.empty() ? n : n + " [" + unit + "]";
}

// Node block [k*b, min(n, (k+1)*b)) spans index coordinates [k*b - 0.5, (k+1)*b - 0.5] clamped
// to [0, n - 1] (cells are centred on nodes; the first and last are half cells).
double BlockLo(int k, int b) { return std::max(0.0, k * b - 0.5); }
double BlockHi(int k, int b, int n) { return std::min(n - 1.0, (k + 1) * b - 0.5); }

// Shapes per fill colour, merged along runs of equal colour in y; coordinates in node-index
// units (the enclosing group maps them to pixels).
class CellPaths {
 public:
  void Add(const std::string& color, double x0, double x1, double y0, double y1) {
    std::string& d = paths_[color];
    d += "M" + Num(x0) + " " + Num(y0) + "h" + Num(x1 - x0) + "v" + Num(y1 - y0) + "h" +
         Num(x0 - x1) + "z";
  }
  void Draw(Svg& svg) const {
    for (const auto& [color, d] : paths_) svg.Empty("path", {{"d", d}, {"fill", color}});
  }

 private:
  std::map<std::string, std::string> paths_;
};

// Opens a group mapping node-index units of f onto the frame.
void OpenIndexGroup(Svg& svg, const Frame& fr, const Field2D& f, const Attrs& extra) {
  Attrs a = {
      {"transform", "translate(" + Num(fr.px, 3) + " " + Num(fr.py + fr.ph, 3) + ") scale(" +
                        Num(fr.pw / (f.nx - 1), 6) + " " + Num(-fr.ph / (f.ny - 1), 6) + ")"},
      {"shape-rendering", "crispEdges"}};
  a.insert(a.end(), extra.begin(), extra.end());
  svg.Open("g", a);
}

template <class ColorOf>
void DrawBlocks(Svg& svg, const Frame& fr, const Field2D& f, int max_cells, ColorOf&& color_of,
                const Attrs& extra) {
  const int bx = (f.nx + max_cells - 1) / max_cells, by = (f.ny + max_cells - 1) / max_cells;
  const int kx = (f.nx + bx - 1) / bx, ky = (f.ny + by - 1) / by;
  CellPaths paths;
  for (int i = 0; i < kx; ++i) {
    std::string run_color;
    int run_start = 0;
    auto flush = [&](int end) {
      if (!run_color.empty())
        paths.Add(run_color, f.EvenX(BlockLo(i, bx)), f.EvenX(BlockHi(i, bx, f.nx)),
                  f.EvenY(BlockLo(run_start, by)), f.EvenY(BlockHi(end - 1, by, f.ny)));
    };
    for (int j = 0; j < ky; ++j) {
      const std::string c =
          color_of(i * bx, std::min(f.nx, (i + 1) * bx), j * by, std::min(f.ny, (j + 1) * by));
      if (c != run_color) {
        flush(j);
        run_color = c;
        run_start = j;
      }
    }
    flush(ky);
  }
  OpenIndexGroup(svg, fr, f, extra);
  paths.Draw(svg);
  svg.Close();
}

void DrawHeatCells(Svg& svg, const Frame& fr, const Field2D& f, const HeatmapOptions& o) {
  const int max_cells = std::max(1, o.max_cells);
  DrawBlocks(
      svg, fr, f, max_cells,
      [&](int i0, int i1, int j0, int j1) {
        double acc = o.downsample == Downsample::kMean  ? 0.0
                     : o.downsample == Downsample::kMax ? -std::numeric_limits<double>::infinity()
                                                        : std::numeric_limits<double>::infinity();
        int n = 0;
        for (int i = i0; i < i1; ++i)
          for (int j = j0; j < j1; ++j) {
            const double v = f.at(i, j);
            if (!std::isfinite(v)) continue;
            ++n;
            if (o.downsample == Downsample::kMean)
              acc += v;
            else if (o.downsample == Downsample::kMax)
              acc = std::max(acc, v);
            else
              acc = std::min(acc, v);
          }
        if (n == 0) return DivergingColor(std::numeric_limits<double>::quiet_NaN());
        return DivergingColor(o.downsample == Downsample::kMean ? acc / n : acc, o.vmin, o.vmax);
      },
      {{"class", "heatmap"}});
}

void DrawCategoryCells(Svg& svg, const Frame& fr, const Field2D& f, const CategoryLayer& c,
                       int max_cells) {
  if (c.cls.size() != f.v.size())
    throw std::invalid_argument("CategoryLayer: cls.size() != nx * ny");
  DrawBlocks(svg, fr, f, std::max(1, max_cells),
             [&](int i0, int i1, int j0, int j1) -> std::string {
               std::map<int, int> count;
               for (int i = i0; i < i1; ++i)
                 for (int j = j0; j < j1; ++j) ++count[c.cls[static_cast<size_t>(i) * f.ny + j]];
               int best = -1, best_n = 0;
               for (const auto& [k, n] : count)
                 if (n > best_n) best = k, best_n = n;
               if (best < 0 || best >= static_cast<int>(c.colors.size())) return "";
               return c.colors[best];
             },
             {{"class", "categories"}, {"opacity", Num(c.opacity, 3)}});
}

void DrawLevelFill(Svg& svg, const Frame& fr, const Field2D& f, const LevelSpec& s) {
  if (s.fill_opacity <= 0) return;
  const auto rings = RegionBoundaries(SuperlevelRegions(f, s.level, s.strict));
  if (rings.empty()) return;
  svg.Empty("path", {{"d", PolylinePath(fr, rings, true)},
                     {"fill", s.color},
                     {"fill-opacity", Num(s.fill_opacity, 3)},
                     {"fill-rule", "evenodd"},
                     {"stroke", "none"}});
}

void DrawLevelLine(Svg& svg, const Frame& fr, const Field2D& f, const LevelSpec& s) {
  const auto curves = LevelCurves(f, s.level);
  if (curves.empty()) return;
  Attrs a = StrokeAttrs(s.color, s.width, s.dashed);
  a.insert(a.begin(), {"d", PolylinePath(fr, curves, false)});
  svg.Empty("path", a);
}

void DrawOverlayFill(Svg& svg, const Frame& fr, const Overlay& o) {
  if (o.fill_opacity <= 0 || !o.closed || o.lines.empty()) return;
  svg.Empty("path", {{"d", PolylinePath(fr, o.lines, true)},
                     {"fill", o.color},
                     {"fill-opacity", Num(o.fill_opacity, 3)},
                     {"fill-rule", "evenodd"},
                     {"stroke", "none"}});
}

void DrawOverlayLine(Svg& svg, const Frame& fr, const Overlay& o) {
  if (o.lines.empty()) return;
  Attrs a = StrokeAttrs(o.color, o.width, o.dashed);
  a.insert(a.begin(), {"d", PolylinePath(fr, o.lines, o.closed)});
  svg.Empty("path", a);
}

LegendEntry LevelEntry(const LevelSpec& s) {
  LegendEntry e;
  e.kind = LegendEntry::kLine;
  e.label = s.label, e.color = s.color, e.dashed = s.dashed, e.width = s.width;
  if (s.fill_opacity > 0)
    e.kind = LegendEntry::kPatch, e.opacity = s.fill_opacity, e.stroke = s.color;
  return e;
}

LegendEntry OverlayEntry(const Overlay& o) {
  LegendEntry e;
  e.label = o.label, e.color = o.color, e.dashed = o.dashed, e.width = o.width;
  if (o.fill_opacity > 0 && o.closed) {
    e.kind = LegendEntry::kPatch, e.opacity = o.fill_opacity, e.stroke = o.color;
  }
  return e;
}

void ClipRect(Svg& svg, const std::string& id, const Frame& fr) {
  svg.Open("defs").Open("clipPath", {{"id", id}});
  svg.Empty("rect",
            {{"x", Num(fr.px)}, {"y", Num(fr.py)}, {"width", Num(fr.pw)}, {"height", Num(fr.ph)}});
  svg.Close().Close();
}

}  // namespace

std::string HeatmapFigure(const Field2D& f, const HeatmapOptions& o) {
  f.Validate();
  if (!(o.vmin < o.vmax)) throw std::invalid_argument("HeatmapFigure: vmin >= vmax");
  AxisStyle style;
  style.x_label = o.x_label.empty() ? AxisLabel(f.x_name, f.x_unit, "x") : o.x_label;
  style.y_label = o.y_label.empty() ? AxisLabel(f.y_name, f.y_unit, "y") : o.y_label;

  std::vector<LegendEntry> legend;
  for (const auto& s : o.contours) AddLegend(legend, LevelEntry(s));
  for (const auto& ov : o.overlays) AddLegend(legend, OverlayEntry(ov));
  if (o.categories)
    for (size_t k = 0; k < o.categories->labels.size() && k < o.categories->colors.size(); ++k) {
      LegendEntry e;
      e.kind = LegendEntry::kPatch, e.label = o.categories->labels[k];
      e.color = o.categories->colors[k], e.opacity = o.categories->opacity;
      AddLegend(legend, e);
    }

  Frame fr{0,
           TitleHeight(o.title, o.subtitle) + 6,
           o.plot_width,
           o.plot_height,
           f.x_lo,
           f.x_hi,
           f.y_lo,
           f.y_hi};
  fr.px = LeftMargin(fr, style);
  const double cb_x = fr.px + fr.pw + 18;
  const double cb_w = ColorBarTotalWidth(o.vmin, o.vmax, o.value_label);
  const double legend_x = cb_x + cb_w + 14;
  const Size ls = LegendSize(legend);
  const double width = (legend.empty() ? cb_x + cb_w : legend_x + ls.w) + 12;
  const double height = std::max(fr.py + fr.ph + kBottomMargin, fr.py + ls.h + 12);

  Svg svg(width, height);
  DrawTitle(svg, width, o.title, o.subtitle);
  ClipRect(svg, "plot-clip", fr);
  svg.Open("g", {{"clip-path", "url(#plot-clip)"}});
  DrawHeatCells(svg, fr, f, o);
  if (o.categories) DrawCategoryCells(svg, fr, f, *o.categories, o.max_cells);
  for (const auto& s : o.contours) DrawLevelFill(svg, fr, f, s);
  for (const auto& ov : o.overlays) DrawOverlayFill(svg, fr, ov);
  for (const auto& s : o.contours) DrawLevelLine(svg, fr, f, s);
  for (const auto& ov : o.overlays) DrawOverlayLine(svg, fr, ov);
  svg.Close();
  DrawAxes(svg, fr, style);
  DrawColorBar(svg, cb_x, fr.py, fr.ph, o.vmin, o.vmax, o.value_label, "colorbar");
  DrawLegend(svg, legend_x, fr.py, legend);
  return svg.Finish();
}

std::string SmallMultiples(const std::vector<Panel>& panels, const SmallMultiplesOptions& o) {
  if (panels.empty()) throw std::invalid_argument("SmallMultiples: no panels");
  double x_lo = o.x_lo, x_hi = o.x_hi, y_lo = o.y_lo, y_hi = o.y_hi;
  const Field2D* first = nullptr;
  if (!(x_lo < x_hi) || !(y_lo < y_hi)) {
    x_lo = y_lo = std::numeric_limits<double>::infinity();
    x_hi = y_hi = -x_lo;
    for (const auto& p : panels)
      for (const auto& l : p.layers) {
        x_lo = std::min(x_lo, l.field.x_lo), x_hi = std::max(x_hi, l.field.x_hi);
        y_lo = std::min(y_lo, l.field.y_lo), y_hi = std::max(y_hi, l.field.y_hi);
      }
    if (!(x_lo < x_hi) || !(y_lo < y_hi)) throw std::invalid_argument("SmallMultiples: no extent");
  }
  for (const auto& p : panels)
    for (const auto& l : p.layers) {
      l.field.Validate();
      if (!first) first = &l.field;
    }
  AxisStyle style;
  style.x_label = !o.x_label.empty() ? o.x_label
                  : first            ? AxisLabel(first->x_name, first->x_unit, "x")
                                     : "x";
  style.y_label = !o.y_label.empty() ? o.y_label
                  : first            ? AxisLabel(first->y_name, first->y_unit, "y")
                                     : "y";
  style.x_target = 4, style.y_target = 4;

  std::vector<LegendEntry> legend;
  for (const auto& p : panels) {
    for (const auto& l : p.layers)
      for (const auto& s : l.levels) AddLegend(legend, LevelEntry(s));
    for (const auto& ov : p.overlays) AddLegend(legend, OverlayEntry(ov));
  }

  const int n = static_cast<int>(panels.size());
  const int cols = std::clamp(o.columns, 1, n), rows = (n + cols - 1) / cols;
  constexpr double kPanelTitle = 20, kTickRow = 22, kGap = 30;  // room for end tick labels
  const double top = TitleHeight(o.title, o.subtitle);
  Frame proto{0, 0, o.panel_width, o.panel_height, x_lo, x_hi, y_lo, y_hi};
  const double left = LeftMargin(proto, style);
  const double pitch_x = o.panel_width + kGap;
  const double pitch_y = kPanelTitle + o.panel_height + kTickRow;
  const double grid_w = cols * o.panel_width + (cols - 1) * kGap;
  const double grid_h = rows * pitch_y;
  const Size ls = LegendSize(legend);
  const double legend_x = left + grid_w + 20;
  const double width = (legend.empty() ? left + grid_w : legend_x + ls.w) + 12;
  const double height = std::max(top + grid_h + 26, top + kPanelTitle + ls.h + 12);

  Svg svg(width, height);
  DrawTitle(svg, width, o.title, o.subtitle);
  for (int k = 0; k < n; ++k) {
    const int r = k / cols, c = k % cols;
    Frame fr = proto;
    fr.px = left + c * pitch_x;
    fr.py = top + r * pitch_y + kPanelTitle;
    const std::string clip = "panel-clip-" + std::to_string(k);
    ClipRect(svg, clip, fr);
    svg.Text(
        fr.px + fr.pw / 2, fr.py - 6, panels[k].title,
        {{"text-anchor", "middle"}, {"font-size", Num(kLabelSize - 1)}, {"font-weight", "bold"}});
    svg.Open("g", {{"clip-path", "url(#" + clip + ")"}});
    for (const auto& l : panels[k].layers)
      for (const auto& s : l.levels) DrawLevelFill(svg, fr, l.field, s);
    for (const auto& ov : panels[k].overlays) DrawOverlayFill(svg, fr, ov);
    for (const auto& l : panels[k].layers)
      for (const auto& s : l.levels) DrawLevelLine(svg, fr, l.field, s);
    for (const auto& ov : panels[k].overlays) DrawOverlayLine(svg, fr, ov);
    svg.Close();
    AxisStyle ps = style;
    ps.x_label.clear(), ps.y_label.clear();
    ps.y_tick_labels = c == 0;
    ps.x_tick_labels = k + cols >= n;  // no panel below
    DrawAxes(svg, fr, ps);
  }
  // Shared axis labels: x centred under the grid, y centred left of it.
  svg.Text(left + grid_w / 2, top + grid_h + 14, style.x_label,
           {{"text-anchor", "middle"}, {"font-size", Num(kLabelSize)}});
  const double yx = 6 + kLabelSize, yy = top + grid_h / 2;
  svg.Text(yx, yy, style.y_label,
           {{"text-anchor", "middle"},
            {"font-size", Num(kLabelSize)},
            {"transform", "rotate(-90 " + Num(yx) + " " + Num(yy) + ")"}});
  DrawLegend(svg, legend_x, top + kPanelTitle, legend);
  return svg.Finish();
}

std::string LineChart(const std::vector<Series>& series, const LineChartOptions& o) {
  double x_lo = std::numeric_limits<double>::infinity(), x_hi = -x_lo, y_lo = x_lo, y_hi = -x_lo;
  auto usable = [&](double x, double y) {
    return std::isfinite(x) && std::isfinite(y) && (!o.log_y || y > 0);
  };
  for (const auto& s : series) {
    if (s.x.size() != s.y.size()) throw std::invalid_argument("LineChart: x/y size mismatch");
    for (size_t i = 0; i < s.x.size(); ++i)
      if (usable(s.x[i], s.y[i])) {
        x_lo = std::min(x_lo, s.x[i]), x_hi = std::max(x_hi, s.x[i]);
        y_lo = std::min(y_lo, s.y[i]), y_hi = std::max(y_hi, s.y[i]);
      }
  }
  if (!(x_lo <= x_hi)) x_lo = 0, x_hi = 1, y_lo = o.log_y ? 1 : 0, y_hi = o.log_y ? 10 : 1;
  if (x_lo == x_hi) x_lo -= 1, x_hi += 1;
  if (o.log_y) {
    y_lo = std::floor(std::log10(y_lo) + 1e-9), y_hi = std::ceil(std::log10(y_hi) - 1e-9);
    if (y_lo == y_hi) y_lo -= 1, y_hi += 1;
  } else {
    if (y_lo == y_hi) y_lo -= 1, y_hi += 1;
    const double pad = 0.05 * (y_hi - y_lo);
    y_lo = (y_lo >= 0 && y_lo - pad < 0) ? 0 : y_lo - pad;
    y_hi += pad;
  }
  AxisStyle style;
  style.x_label = o.x_label, style.y_label = o.y_label, style.grid = true;

  std::vector<LegendEntry> legend;
  std::vector<std::string> colors;
  for (size_t k = 0; k < series.size(); ++k) {
    colors.push_back(series[k].color.empty() ? PaletteColor(static_cast<int>(k)) : series[k].color);
    LegendEntry e;
    e.label = series[k].label, e.color = colors.back(), e.dashed = series[k].dashed, e.width = 2;
    AddLegend(legend, e);
  }
  Frame fr{0,
           TitleHeight(o.title, o.subtitle) + 6,
           o.plot_width,
           o.plot_height,
           x_lo,
           x_hi,
           y_lo,
           y_hi,
           o.log_y};
  fr.px = LeftMargin(fr, style);
  const Size ls = LegendSize(legend);
  const double legend_x = fr.px + fr.pw + 16;
  const double width = (legend.empty() ? fr.px + fr.pw : legend_x + ls.w) + 14;
  const double height = std::max(fr.py + fr.ph + kBottomMargin, fr.py + ls.h + 12);

  Svg svg(width, height);
  DrawTitle(svg, width, o.title, o.subtitle);
  ClipRect(svg, "plot-clip", fr);
  // The grid goes under the curves: draw axes first, curves on top.
  DrawAxes(svg, fr, style);
  svg.Open("g", {{"clip-path", "url(#plot-clip)"}});
  for (size_t k = 0; k < series.size(); ++k) {
    const Series& s = series[k];
    std::vector<std::vector<Point2>> runs(1);
    for (size_t i = 0; i < s.x.size(); ++i) {
      if (usable(s.x[i], s.y[i]))
        runs.back().push_back({s.x[i], s.y[i]});
      else if (!runs.back().empty())
        runs.emplace_back();
    }
    Attrs a = StrokeAttrs(colors[k], 2, s.dashed);
    a.insert(a.begin(), {"d", PolylinePath(fr, runs, false, 0.0)});
    svg.Empty("path", a);
    if (s.markers) {
      std::string d;
      for (const auto& run : runs)
        for (const Point2& p : run) {  // appended piecewise (GCC 12 -Wrestrict false positive)
          d += 'M';
          d += Num(fr.X(p.x) - 2.5);
          d += ' ';
          d += Num(fr.Y(p.y));
          d += "a2.5 2.5 0 1 0 5 0a2.5 2.5 0 1 0 -5 0";
        }
      svg.Empty("path", {{"d", d}, {"fill", colors[k]}});
    }
  }
  svg.Close();
  DrawLegend(svg, legend_x, fr.py, legend);
  return svg.Finish();
}

std::string FrozenLakeFigure(const std::vector<std::string>& map, const std::vector<double>& value,
                             const std::vector<int>& action, const FrozenLakeOptions& o) {
  const int rows = static_cast<int>(map.size());
  const int cols = rows ? static_cast<int>(map[0].size()) : 0;
  if (rows == 0 || cols == 0) throw std::invalid_argument("FrozenLakeFigure: empty map");
  for (const auto& r : map)
    if (static_cast<int>(r.size()) != cols)
      throw std::invalid_argument("FrozenLakeFigure: ragged map");
  const size_t n = static_cast<size_t>(rows) * cols;
  if (value.size() != n) throw std::invalid_argument("FrozenLakeFigure: value size");
  if (!action.empty() && action.size() != n)
    throw std::invalid_argument("FrozenLakeFigure: action size");
  if (!(o.vmin < o.vmax)) throw std::invalid_argument("FrozenLakeFigure: vmin >= vmax");

  const double c = o.cell > 0 ? o.cell : std::clamp(520.0 / std::max(rows, cols), 30.0, 72.0);
  const double top = TitleHeight(o.title, o.subtitle) + 4, left = 16;
  const double gw = cols * c, gh = rows * c;
  const std::string kHole = "#263238", kGoal = "#1b9e77";
  std::vector<LegendEntry> legend;
  {
    LegendEntry e;
    e.kind = LegendEntry::kPatch, e.label = "start (S)", e.color = "#ffffff", e.stroke = "#555555";
    legend.push_back(e);
    e.label = "hole (H)", e.color = kHole, e.stroke = "";
    legend.push_back(e);
    e.label = "goal (G)", e.color = "#ffffff", e.stroke = kGoal;
    legend.push_back(e);
    if (!action.empty()) {
      e = LegendEntry{};
      e.kind = LegendEntry::kArrow, e.label = "greedy action", e.color = "#222222";
      legend.push_back(e);
    }
  }
  const double cb_x = left + gw + 18;
  const double cb_w = ColorBarTotalWidth(o.vmin, o.vmax, o.value_label);
  const double legend_x = cb_x + cb_w + 14;
  const Size ls = LegendSize(legend);
  const double width = legend_x + ls.w + 12;
  const double height = std::max(top + gh + 16, top + ls.h + 12);

  Svg svg(width, height);
  DrawTitle(svg, width, o.title, o.subtitle);
  const double letter = std::round(0.2 * c), number = std::round(0.22 * c);
  svg.Open("g", {{"class", "lake"}});
  for (int r = 0; r < rows; ++r)
    for (int k = 0; k < cols; ++k) {
      const size_t s = static_cast<size_t>(r) * cols + k;
      const double x = left + k * c, y = top + r * c;
      const char tile = map[r][k];
      const std::string bg = DivergingColor(value[s], o.vmin, o.vmax);
      const std::string ink = Luminance(bg) < 0.5 ? "#ffffff" : "#111111";
      svg.Empty("rect", {{"x", Num(x)},
                         {"y", Num(y)},
                         {"width", Num(c)},
                         {"height", Num(c)},
                         {"fill", bg},
                         {"stroke", "#777777"},
                         {"stroke-width", "0.75"}});
      const double cx = x + c / 2, cy = y + 0.42 * c;
      if (tile == 'G')
        svg.Empty("rect", {{"x", Num(x + 2.5)},
                           {"y", Num(y + 2.5)},
                           {"width", Num(c - 5)},
                           {"height", Num(c - 5)},
                           {"fill", "none"},
                           {"stroke", kGoal},
                           {"stroke-width", "3"}});
      if (tile == 'H') {
        svg.Empty("circle", {{"cx", Num(cx)},
                             {"cy", Num(cy)},
                             {"r", Num(0.2 * c)},
                             {"fill", kHole},
                             {"stroke", "#ffffff"},
                             {"stroke-width", "1.5"}});
      } else if (!action.empty() && action[s] >= 0 && action[s] <= 3) {
        static const double kAngle[4] = {180, 90, 0, -90};  // Left, Down, Right, Up (y down)
        const double L = 0.25 * c, w = 0.035 * c, hw = 0.11 * c, hl = 0.16 * c;
        const std::string d = "M" + Num(-L) + " " + Num(-w) + "H" + Num(L - hl) + "V" + Num(-hw) +
                              "L" + Num(L) + " 0L" + Num(L - hl) + " " + Num(hw) + "V" + Num(w) +
                              "H" + Num(-L) + "z";
        svg.Empty("path", {{"d", d},
                           {"fill", ink},
                           {"transform", "translate(" + Num(cx) + " " + Num(cy) + ") rotate(" +
                                             Num(kAngle[action[s]]) + ")"}});
      }
      if (tile == 'S' || tile == 'G' || tile == 'H')
        svg.Text(x + 4, y + 3 + letter, std::string(1, tile),
                 {{"font-size", Num(letter)}, {"font-weight", "bold"}, {"fill", ink}});
      svg.Text(cx, y + c - 0.12 * c, Num(value[s], o.decimals),
               {{"text-anchor", "middle"}, {"font-size", Num(number)}, {"fill", ink}});
    }
  svg.Close();
  DrawColorBar(svg, cb_x, top, gh, o.vmin, o.vmax, o.value_label, "colorbar");
  DrawLegend(svg, legend_x, top, legend);
  return svg.Finish();
}

}  // namespace frdp::plots
