// Internal to plots/: the layout pieces shared by every figure kind (not installed API).
#pragma once

#include <string>
#include <vector>

#include "plots/field.h"
#include "plots/svg.h"

namespace frdp::plots::internal {

inline constexpr double kTitleSize = 16, kSubtitleSize = 12, kLabelSize = 13, kTickSize = 11,
                        kLegendSize = 12;
inline constexpr const char* kFont = "DejaVu Sans, Liberation Sans, Arial, sans-serif";

// Conservative width estimate of a text run (DejaVu Sans averages ~0.55 em per glyph).
double TextWidth(const std::string& text, double font_size);

// "Nice" ticks (steps 1, 2, 2.5, 5 x 10^k) inside [lo, hi], about `target` of them.
std::vector<double> NiceTicks(double lo, double hi, int target);
// Decimals needed to print ticks spaced by `step`.
int TickDecimals(const std::vector<double>& ticks);
// Decade ticks for a log axis over [lo, hi] (lo > 0), at most ~8 labels.
std::vector<double> LogTicks(double lo, double hi);
std::string LogTickLabel(double v);

// A plot area in pixels and the data window it shows.
struct Frame {
  double px, py, pw, ph;          // top-left corner and size, pixels
  double x_lo, x_hi, y_lo, y_hi;  // data window (log10 of y when log_y)
  bool log_y = false;
  double X(double x) const { return px + (x - x_lo) / (x_hi - x_lo) * pw; }
  double Y(double y) const;  // y in data units (not log10)
};

struct AxisStyle {
  std::string x_label, y_label;
  bool x_tick_labels = true, y_tick_labels = true;
  bool grid = false;
  int x_target = 7, y_target = 6;
};

// Width needed left of the plot area for y tick labels and the y label.
double LeftMargin(const Frame& f, const AxisStyle& s);
inline constexpr double kBottomMargin = 48;  // x tick labels + x label
// Frame rectangle, ticks, tick labels and axis labels.
void DrawAxes(Svg& svg, const Frame& f, const AxisStyle& s);

// Title and subtitle centred at the top; returns the height used.
double TitleHeight(const std::string& title, const std::string& subtitle);
void DrawTitle(Svg& svg, double width, const std::string& title, const std::string& subtitle);

struct LegendEntry {
  enum Kind { kLine, kPatch, kArrow } kind = kLine;
  std::string label, color;
  bool dashed = false;
  double width = 1.6;
  double opacity = 1.0;  // patch fill opacity
  std::string stroke;    // patch outline colour (empty = none)
};
struct Size {
  double w = 0, h = 0;
};
Size LegendSize(const std::vector<LegendEntry>& entries);
void DrawLegend(Svg& svg, double x, double y, const std::vector<LegendEntry>& entries);
// Adds e unless an entry with the same kind, label and colour exists; skips empty labels.
void AddLegend(std::vector<LegendEntry>& entries, const LegendEntry& e);

// Vertical colour bar (diverging map) with ticks; returns the total width used.
inline constexpr double kColorBarWidth = 16;
double ColorBarTotalWidth(double vmin, double vmax, const std::string& label);
void DrawColorBar(Svg& svg, double x, double y, double h, double vmin, double vmax,
                  const std::string& label, const std::string& id);

// Path data for polylines in data coordinates, dropping vertices closer than min_px to the
// previously kept one.
std::string PolylinePath(const Frame& f, const std::vector<std::vector<Point2>>& lines, bool closed,
                         double min_px = 0.3);

// stroke attributes for a line style
Attrs StrokeAttrs(const std::string& color, double width, bool dashed);

// Relative luminance in [0, 1] of "#rrggbb" (for picking black or white text on a fill).
double Luminance(const std::string& color);

}  // namespace frdp::plots::internal
