// The overlay figure of frdp check: one panel per slice with the truth's and the learned
// boundary, disagreeing nodes shaded (one cell per node, centred on it), unsafe inclusion in
// its own colour, and a legend.
//
// plots/svg.h (HeatmapFigure with an Overlay list and a CategoryLayer) is not merged into this
// branch yet; this file writes the same picture with a minimal SVG writer of its own. Once it
// is merged, OverlayFigure should become a HeatmapFigure call (classes → CategoryLayer,
// curves → Overlay) so every frdp figure shares one style.
#include <cmath>
#include <cstdio>
#include <string>
#include <vector>

#include "check/check.h"
#include "common/error.h"

namespace frdp::check {
namespace {

constexpr double kPlotW = 520, kPlotH = 380, kLeft = 70, kTop = 56, kBottom = 52, kLegendW = 230,
                 kPanelH = kTop + kPlotH + kBottom;
constexpr const char* kFont = "DejaVu Sans, Liberation Sans, Arial, sans-serif";
// Okabe–Ito colours (colour-blind friendly).
constexpr const char* kTruthColor = "#000000";
constexpr const char* kLearnedColor = "#0072B2";
constexpr const char* kMissedColor = "#56B4E9";
constexpr const char* kUnsafeColor = "#D55E00";
constexpr const char* kOverclaimColor = "#CC79A7";

std::string Num(double v) {
  char buf[32];
  std::snprintf(buf, sizeof buf, "%.2f", std::isfinite(v) ? v : 0.0);
  std::string s = buf;
  while (!s.empty() && s.back() == '0') s.pop_back();
  if (!s.empty() && s.back() == '.') s.pop_back();
  return s == "-0" ? "0" : s;
}

std::string Escape(const std::string& t) {
  std::string out;
  for (char c : t) {
    switch (c) {
      case '&':
        out += "&amp;";
        break;
      case '<':
        out += "&lt;";
        break;
      case '>':
        out += "&gt;";
        break;
      case '"':
        out += "&quot;";
        break;
      default:
        if (static_cast<unsigned char>(c) >= 0x20 || c == '\t' || c == '\n') out += c;
    }
  }
  return out;
}

// About `target` "nice" ticks (steps 1, 2, 5 × 10^k) in [lo, hi].
std::vector<double> Ticks(double lo, double hi, int target) {
  const double raw = (hi - lo) / target, p = std::pow(10.0, std::floor(std::log10(raw)));
  double step = p;
  for (double m : {1.0, 2.0, 5.0, 10.0})
    if (m * p >= raw) {
      step = m * p;
      break;
    }
  std::vector<double> t;
  for (double v = std::ceil(lo / step - 1e-9) * step; v <= hi + 1e-9 * step; v += step)
    t.push_back(std::abs(v) < 1e-12 * step ? 0.0 : v);
  return t;
}

std::string TickLabel(double v) {
  char buf[32];
  std::snprintf(buf, sizeof buf, "%g", v);
  return buf;
}

struct Frame {
  double px, py, x_lo, x_hi, y_lo, y_hi;
  double X(double x) const { return px + (x - x_lo) / (x_hi - x_lo) * kPlotW; }
  double Y(double y) const { return py + kPlotH - (y - y_lo) / (y_hi - y_lo) * kPlotH; }
};

void Panel(std::string& s, const Grid& g, const SliceResult& r, double top) {
  const plots::Field2D& f = r.truth_field;
  const Frame fr{kLeft, top + kTop, f.x_lo, f.x_hi, f.y_lo, f.y_hi};
  s += Str("<text x=\"", Num(kLeft + kPlotW / 2), "\" y=\"", Num(top + kTop - 12),
           "\" text-anchor=\"middle\" font-size=\"13\">",
           Escape(Str(r.slice.Describe(g), ": Hausdorff ",
                      std::isfinite(r.hausdorff) ? TickLabel(r.hausdorff) : std::string("inf"))),
           "</text>\n");
  s +=
      Str("<defs><clipPath id=\"clip", Num(top), "\"><rect x=\"", Num(fr.px), "\" y=\"", Num(fr.py),
          "\" width=\"", Num(kPlotW), "\" height=\"", Num(kPlotH), "\"/></clipPath></defs>\n");
  s += Str("<g clip-path=\"url(#clip", Num(top), ")\">\n");
  // Disagreeing nodes: a cell of hx × hy centred on the node.
  const double hx = f.hx(), hy = f.hy();
  const double cw = hx / (f.x_hi - f.x_lo) * kPlotW, ch = hy / (f.y_hi - f.y_lo) * kPlotH;
  for (auto [cls, color] : {std::pair{Agreement::kMissed, kMissedColor},
                            std::pair{Agreement::kOverclaim, kOverclaimColor},
                            std::pair{Agreement::kUnsafe, kUnsafeColor}}) {
    std::string d;
    for (int ix = 0; ix < f.nx; ++ix)
      for (int iy = 0; iy < f.ny; ++iy)
        if (r.classes[static_cast<size_t>(ix) * f.ny + iy] == cls)
          d += Str("M", Num(fr.X(f.x(ix)) - cw / 2), " ", Num(fr.Y(f.y(iy)) - ch / 2), "h", Num(cw),
                   "v", Num(ch), "h", Num(-cw), "z");
    if (!d.empty()) s += Str("<path fill=\"", color, "\" fill-opacity=\"0.55\" d=\"", d, "\"/>\n");
  }
  auto curves = [&](const std::vector<std::vector<plots::Point2>>& lines, const char* color,
                    bool dashed) {
    std::string d;
    for (const auto& l : lines)
      for (size_t k = 0; k < l.size(); ++k)
        d += Str((k ? "L" : "M"), Num(fr.X(l[k].x)), " ", Num(fr.Y(l[k].y)));
    if (!d.empty())
      s += Str("<path fill=\"none\" stroke=\"", color, "\" stroke-width=\"1.8\"",
               (dashed ? " stroke-dasharray=\"6 3\"" : ""), " d=\"", d, "\"/>\n");
  };
  curves(r.truth_curves, kTruthColor, false);
  curves(r.learned_curves, kLearnedColor, true);
  s += "</g>\n";
  // Frame, ticks and labels.
  s += Str("<rect x=\"", Num(fr.px), "\" y=\"", Num(fr.py), "\" width=\"", Num(kPlotW),
           "\" height=\"", Num(kPlotH), "\" fill=\"none\" stroke=\"#000000\"/>\n");
  for (double t : Ticks(f.x_lo, f.x_hi, 7)) {
    const double x = fr.X(t), y = fr.py + kPlotH;
    s += Str("<line x1=\"", Num(x), "\" y1=\"", Num(y), "\" x2=\"", Num(x), "\" y2=\"", Num(y + 5),
             "\" stroke=\"#000000\"/>\n<text x=\"", Num(x), "\" y=\"", Num(y + 18),
             "\" text-anchor=\"middle\" font-size=\"11\">", TickLabel(t), "</text>\n");
  }
  for (double t : Ticks(f.y_lo, f.y_hi, 6)) {
    const double y = fr.Y(t);
    s += Str("<line x1=\"", Num(fr.px - 5), "\" y1=\"", Num(y), "\" x2=\"", Num(fr.px), "\" y2=\"",
             Num(y), "\" stroke=\"#000000\"/>\n<text x=\"", Num(fr.px - 8), "\" y=\"", Num(y + 4),
             "\" text-anchor=\"end\" font-size=\"11\">", TickLabel(t), "</text>\n");
  }
  s += Str("<text x=\"", Num(fr.px + kPlotW / 2), "\" y=\"", Num(fr.py + kPlotH + 40),
           "\" text-anchor=\"middle\" font-size=\"13\">",
           Escape(Str(f.x_name, " [", f.x_unit, "]")), "</text>\n");
  const double ly = fr.py + kPlotH / 2;
  s += Str("<text x=\"18\" y=\"", Num(ly), "\" text-anchor=\"middle\" font-size=\"13\" ",
           "transform=\"rotate(-90 18 ", Num(ly), ")\">",
           Escape(Str(f.y_name, " [", f.y_unit, "]")), "</text>\n");
  // Legend.
  const double lx = kLeft + kPlotW + 20;
  double y = fr.py + 8;
  auto entry = [&](const char* color, bool line, bool dashed, const std::string& label) {
    if (line)
      s += Str("<line x1=\"", Num(lx), "\" y1=\"", Num(y), "\" x2=\"", Num(lx + 24), "\" y2=\"",
               Num(y), "\" stroke=\"", color, "\" stroke-width=\"1.8\"",
               (dashed ? " stroke-dasharray=\"6 3\"" : ""), "/>\n");
    else
      s += Str("<rect x=\"", Num(lx + 4), "\" y=\"", Num(y - 7), "\" width=\"16\" height=\"14\" ",
               "fill=\"", color, "\" fill-opacity=\"0.55\"/>\n");
    s += Str("<text x=\"", Num(lx + 32), "\" y=\"", Num(y + 4), "\" font-size=\"12\">",
             Escape(label), "</text>\n");
    y += 22;
  };
  entry(kTruthColor, true, false, "truth boundary");
  entry(kLearnedColor, true, true, "learned boundary");
  entry(kMissedColor, false, false, "missed (truth only)");
  entry(kUnsafeColor, false, false, "unsafe inclusion");
  entry(kOverclaimColor, false, false, "over-claimed, not infeasible");
}

}  // namespace

std::string OverlayFigure(const Grid& g, const std::vector<SliceResult>& slices,
                          const std::string& title) {
  const double width = kLeft + kPlotW + kLegendW, height = 30 + kPanelH * slices.size();
  std::string s = "<?xml version=\"1.0\" encoding=\"UTF-8\"?>\n";
  s += Str("<svg xmlns=\"http://www.w3.org/2000/svg\" version=\"1.1\" width=\"", Num(width),
           "\" height=\"", Num(height), "\" viewBox=\"0 0 ", Num(width), " ", Num(height),
           "\" font-family=\"", kFont, "\">\n");
  s += "<rect width=\"100%\" height=\"100%\" fill=\"#ffffff\"/>\n";
  s += Str("<text x=\"", Num(width / 2), "\" y=\"22\" text-anchor=\"middle\" font-size=\"16\">",
           Escape(title), "</text>\n");
  for (size_t k = 0; k < slices.size(); ++k) Panel(s, g, slices[k], 30 + kPanelH * k);
  s += "</svg>\n";
  return s;
}

}  // namespace frdp::check
