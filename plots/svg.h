// A small SVG 1.1 writer and the figure kinds of frdp.  Every figure function returns the SVG
// document as text; the caller writes the file.  Plain C++ header (no CGAL).
#pragma once

#include <optional>
#include <string>
#include <string_view>
#include <utility>
#include <vector>

#include "plots/field.h"

namespace frdp::plots {

// ---------------------------------------------------------------------------------------------
// Writer.

// Escapes & < > " ' and drops characters XML 1.0 forbids (control characters other than
// tab/newline/carriage return).  UTF-8 passes through unchanged.
std::string XmlEscape(std::string_view text);

// Fixed-point with at most `decimals` digits after the point, trailing zeros and a "-0" sign
// removed ("1.5", "-2", "0").  Non-finite values print as "0" (SVG has no NaN).
std::string Num(double v, int decimals = 2);

using Attrs = std::vector<std::pair<std::string, std::string>>;

class Svg {
 public:
  Svg(double width, double height);
  Svg& Open(std::string_view tag, const Attrs& attrs = {});  // <tag ...>
  Svg& Close();                                              // closes the innermost open tag
  Svg& Empty(std::string_view tag, const Attrs& attrs);      // <tag .../>
  Svg& Text(double x, double y, std::string_view text, const Attrs& attrs = {});
  Svg& Comment(std::string_view text);
  // Closes every open element and returns the document (the writer is left empty).
  std::string Finish();
  double width() const { return width_; }
  double height() const { return height_; }

 private:
  void Tag(std::string_view tag, const Attrs& attrs);
  std::string out_;
  std::vector<std::string> open_;
  double width_, height_;
};

// ---------------------------------------------------------------------------------------------
// Colours ("#rrggbb" strings throughout).

// Diverging blue-white-red map centred on 0: v <= vmin is dark blue, 0 is white, v >= vmax dark
// red; the negative and positive halves are scaled separately (so an asymmetric range still puts
// white at 0).  Any v != 0 gets at least the first tint of its side.  NaN is grey.
std::string DivergingColor(double v, double vmin = -1.0, double vmax = 1.0);
// A qualitative palette (colour-blind friendly), cycled.
std::string PaletteColor(int i);

// ---------------------------------------------------------------------------------------------
// Figure building blocks.

// A contour level of a field: the line {v = level} (interior crossings), optionally with the
// region {v >= level} ({v > level} if strict) filled.
struct LevelSpec {
  double level = 0.0;
  std::string label;  // legend text; empty = not in the legend
  std::string color = "#000000";
  bool dashed = false;
  double width = 1.6;
  double fill_opacity = 0.0;  // > 0: fill the superlevel region with `color`
  bool strict = false;
};

// Polylines in state coordinates: constraint lines, goal outline, trajectories.
struct Overlay {
  std::string label;  // legend text; empty = not in the legend
  std::vector<std::vector<Point2>> lines;
  std::string color = "#000000";
  bool dashed = false;
  bool closed = false;        // close every polyline
  double fill_opacity = 0.0;  // > 0 (with closed): fill with `color`
  double width = 1.6;
};

// Per-node class ids drawn as translucent cells, e.g. disagreement classes of a check.
struct CategoryLayer {
  std::vector<int> cls;             // size nx * ny, Field2D order; < 0 = not drawn
  std::vector<std::string> colors;  // per class id
  std::vector<std::string> labels;  // per class id (legend; empty = not listed)
  double opacity = 0.45;
};

// How a large grid is reduced to at most max_cells x max_cells drawn cells: each drawn cell
// shows the mean (default), max or min of the finite node values in its block; a category
// layer shows the most frequent class of the block.  Contours always use the full grid.
enum class Downsample { kMean, kMax, kMin };

struct HeatmapOptions {
  std::string title, subtitle;
  std::string value_label = "F";  // colour bar label
  double vmin = -1.0, vmax = 1.0;
  std::vector<LevelSpec> contours;
  std::vector<Overlay> overlays;
  std::optional<CategoryLayer> categories;
  int max_cells = 400;
  Downsample downsample = Downsample::kMean;
  double plot_width = 560, plot_height = 400;  // pixels of the plot area
  std::string x_label, y_label;                // default "name [unit]" from the field
};

// Heatmap of `f` with colour bar, contour lines, overlays, optional category layer, axes in
// state units and a legend naming every labelled curve, overlay and class.
std::string HeatmapFigure(const Field2D& f, const HeatmapOptions& opt);

// One field and the levels to draw from it in a panel.
struct PanelLayer {
  Field2D field;
  std::vector<LevelSpec> levels;
};

struct Panel {
  std::string title;
  std::vector<PanelLayer> layers;
  std::vector<Overlay> overlays;
};

struct SmallMultiplesOptions {
  std::string title, subtitle;
  int columns = 3;
  double panel_width = 240, panel_height = 180;
  std::string x_label, y_label;  // default from the first field
  // Shared axes extent; default (lo >= hi) = union of the fields' extents.
  double x_lo = 0, x_hi = 0, y_lo = 0, y_hi = 0;
};

// A grid of panels sharing axes, with one legend (entries deduplicated by label and colour).
std::string SmallMultiples(const std::vector<Panel>& panels, const SmallMultiplesOptions& opt);

struct Series {
  std::string label;
  std::vector<double> x, y;
  std::string color;  // empty = palette
  bool dashed = false;
  bool markers = false;
};

struct LineChartOptions {
  std::string title, subtitle, x_label, y_label;
  bool log_y = false;  // non-positive y values are skipped (the line breaks there)
  double plot_width = 560, plot_height = 360;
};

// Convergence curves: several named series, linear or log y axis, legend.
std::string LineChart(const std::vector<Series>& series, const LineChartOptions& opt);

struct FrozenLakeOptions {
  std::string title, subtitle;
  std::string value_label = "F";
  double vmin = -1.0, vmax = 1.0;
  int decimals = 2;
  double cell = 0;  // cell size in pixels; 0 = automatic
};

// A FrozenLake map (rows of 'S' 'F' 'H' 'G', row 0 at the top), a value per cell (row-major,
// state = row * ncols + col) drawn as a diverging colour with the number printed, and the greedy
// action per cell as an arrow (0 Left, 1 Down, 2 Right, 3 Up, -1 none); holes and the goal are
// marked.  `action` may be empty (no arrows).  Throws std::invalid_argument on size mismatch.
std::string FrozenLakeFigure(const std::vector<std::string>& map, const std::vector<double>& value,
                             const std::vector<int>& action, const FrozenLakeOptions& opt);

}  // namespace frdp::plots
