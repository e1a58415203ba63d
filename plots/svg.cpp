// SVG writer, colour maps and the layout pieces shared by the figure kinds.
#include "plots/svg.h"

#include <algorithm>
#include <array>
#include <cmath>
#include <cstdio>

#include "plots/figure_parts.h"

namespace frdp::plots {

std::string XmlEscape(std::string_view text) {
  std::string out;
  out.reserve(text.size());
  for (char c : text) {
    const auto u = static_cast<unsigned char>(c);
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
      case '\'':
        out += "&apos;";
        break;
      default:
        if (u >= 0x20 || c == '\t' || c == '\n' || c == '\r') out += c;
    }
  }
  return out;
}

std::string Num(double v, int decimals) {
  if (!std::isfinite(v)) return "0";
  char buf[64];
  std::snprintf(buf, sizeof buf, "%.*f", std::clamp(decimals, 0, 12), v);
  std::string s = buf;
  if (s.find('.') != std::string::npos) {
    while (s.back() == '0') s.pop_back();
    if (s.back() == '.') s.pop_back();
  }
  if (s == "-0") s = "0";
  return s;
}

Svg::Svg(double width, double height) : width_(width), height_(height) {
  out_ = "<?xml version=\"1.0\" encoding=\"UTF-8\"?>\n";
  Open("svg", {{"xmlns", "http://www.w3.org/2000/svg"},
               {"version", "1.1"},
               {"width", Num(width, 0)},
               {"height", Num(height, 0)},
               {"viewBox", "0 0 " + Num(width, 0) + " " + Num(height, 0)},
               {"font-family", internal::kFont}});
  Empty("rect", {{"width", "100%"}, {"height", "100%"}, {"fill", "#ffffff"}});
}

void Svg::Tag(std::string_view tag, const Attrs& attrs) {
  out_ += '<';
  out_ += tag;
  for (const auto& [k, v] : attrs) {
    out_ += ' ';
    out_ += k;
    out_ += "=\"";
    out_ += XmlEscape(v);
    out_ += '"';
  }
}

Svg& Svg::Open(std::string_view tag, const Attrs& attrs) {
  Tag(tag, attrs);
  out_ += ">\n";
  open_.emplace_back(tag);
  return *this;
}

Svg& Svg::Close() {
  if (!open_.empty()) {
    out_ += "</" + open_.back() + ">\n";
    open_.pop_back();
  }
  return *this;
}

Svg& Svg::Empty(std::string_view tag, const Attrs& attrs) {
  Tag(tag, attrs);
  out_ += "/>\n";
  return *this;
}

Svg& Svg::Text(double x, double y, std::string_view text, const Attrs& attrs) {
  Attrs a = {{"x", Num(x)}, {"y", Num(y)}};
  a.insert(a.end(), attrs.begin(), attrs.end());
  Tag("text", a);
  out_ += '>';
  out_ += XmlEscape(text);
  out_ += "</text>\n";
  return *this;
}

Svg& Svg::Comment(std::string_view text) {
  std::string t(text);
  for (size_t p; (p = t.find("--")) != std::string::npos;) t.replace(p, 2, "- -");
  out_ += "<!-- " + XmlEscape(t) + " -->\n";
  return *this;
}

std::string Svg::Finish() {
  while (!open_.empty()) Close();
  return std::move(out_);
}

namespace {

using Rgb = std::array<double, 3>;

Rgb Hex(const char* s) {
  unsigned r = 0, g = 0, b = 0;
  std::sscanf(s + 1, "%2x%2x%2x", &r, &g, &b);
  return {double(r), double(g), double(b)};
}

std::string ToHex(const Rgb& c) {
  char buf[8];
  std::snprintf(buf, sizeof buf, "#%02x%02x%02x", int(std::lround(c[0])), int(std::lround(c[1])),
                int(std::lround(c[2])));
  return buf;
}

// ColorBrewer RdBu, split at the white centre.
constexpr const char* kRed[] = {"#ffffff", "#fddbc7", "#f4a582", "#d6604d", "#b2182b", "#67001f"};
constexpr const char* kBlue[] = {"#ffffff", "#d1e5f0", "#92c5de", "#4393c3", "#2166ac", "#053061"};

std::string Ramp(const char* const* stops, double t) {
  const double u = std::clamp(t, 0.0, 1.0) * 5.0;
  const int k = std::min(4, static_cast<int>(u));
  const Rgb a = Hex(stops[k]), b = Hex(stops[k + 1]);
  const double w = u - k;
  return ToHex({a[0] + w * (b[0] - a[0]), a[1] + w * (b[1] - a[1]), a[2] + w * (b[2] - a[2])});
}

}  // namespace

std::string DivergingColor(double v, double vmin, double vmax) {
  if (std::isnan(v)) return "#9e9e9e";
  constexpr double kLevels = 100;  // quantised, so equal colours can be merged into one shape
  if (v == 0) return "#ffffff";
  const double span = v > 0 ? std::max(vmax, 1e-300) : std::max(-vmin, 1e-300);
  const double t = std::ceil(std::min(std::abs(v) / span, 1.0) * kLevels) / kLevels;
  return Ramp(v > 0 ? kRed : kBlue, t);
}

std::string PaletteColor(int i) {
  // Okabe-Ito, without the yellow (poor contrast on white).
  static const char* kPalette[] = {"#0072b2", "#d55e00", "#009e73", "#cc79a7",
                                   "#e69f00", "#56b4e9", "#000000"};
  const int n = sizeof kPalette / sizeof kPalette[0];
  return kPalette[((i % n) + n) % n];
}

namespace internal {

double TextWidth(const std::string& text, double font_size) {
  size_t glyphs = 0;
  for (unsigned char c : text) glyphs += (c & 0xC0) != 0x80;  // count UTF-8 lead bytes
  return 0.62 * font_size * static_cast<double>(glyphs);
}

std::vector<double> NiceTicks(double lo, double hi, int target) {
  std::vector<double> ticks;
  if (!(hi > lo) || !std::isfinite(lo) || !std::isfinite(hi)) return {lo};
  const double raw = (hi - lo) / std::max(target, 1);
  const double mag = std::pow(10.0, std::floor(std::log10(raw)));
  double step = 10 * mag;
  for (double m : {1.0, 2.0, 2.5, 5.0, 10.0})
    if (m * mag >= raw * (1 - 1e-9)) {
      step = m * mag;
      break;
    }
  const double first = std::ceil(lo / step - 1e-9);
  for (double k = first; k * step <= hi + 1e-9 * step; k += 1) {
    const double t = k * step;
    ticks.push_back(std::abs(t) < 1e-12 * step ? 0.0 : t);
  }
  return ticks;
}

int TickDecimals(const std::vector<double>& ticks) {
  if (ticks.size() < 2) return 2;
  const double step = std::abs(ticks[1] - ticks[0]);
  for (int d = 0; d < 8; ++d) {
    const double s = step * std::pow(10.0, d);
    if (std::abs(s - std::round(s)) < 1e-6 * std::max(1.0, s)) return d;
  }
  return 8;
}

std::vector<double> LogTicks(double lo, double hi) {
  const int a = static_cast<int>(std::floor(std::log10(lo) + 1e-9));
  const int b = static_cast<int>(std::ceil(std::log10(hi) - 1e-9));
  const int every = std::max(1, (b - a + 7) / 8);
  std::vector<double> ticks;
  for (int e = a; e <= b; ++e)
    if ((e - a) % every == 0) ticks.push_back(std::pow(10.0, e));
  return ticks;
}

std::string LogTickLabel(double v) {
  const int e = static_cast<int>(std::lround(std::log10(v)));
  if (e >= -2 && e <= 3) return Num(v, 2);
  static const char* kSup[] = {"⁰", "¹", "²", "³", "⁴", "⁵", "⁶", "⁷", "⁸", "⁹"};
  std::string s = "10";
  if (e < 0) s += "⁻";
  for (char c : std::to_string(std::abs(e))) s += kSup[c - '0'];
  return s;
}

double Frame::Y(double y) const {
  const double u = log_y ? std::log10(y) : y;
  return py + ph - (u - y_lo) / (y_hi - y_lo) * ph;
}

namespace {
std::vector<std::pair<double, std::string>> YTicks(const Frame& f, const AxisStyle& s) {
  std::vector<std::pair<double, std::string>> out;
  if (f.log_y) {
    for (double t : LogTicks(std::pow(10.0, f.y_lo), std::pow(10.0, f.y_hi)))
      if (std::log10(t) >= f.y_lo - 1e-9 && std::log10(t) <= f.y_hi + 1e-9)
        out.emplace_back(t, LogTickLabel(t));
  } else {
    const auto ticks = NiceTicks(f.y_lo, f.y_hi, s.y_target);
    const int d = TickDecimals(ticks);
    for (double t : ticks) out.emplace_back(t, Num(t, d));
  }
  return out;
}
}  // namespace

double LeftMargin(const Frame& f, const AxisStyle& s) {
  double w = 0;
  if (s.y_tick_labels)
    for (const auto& [t, label] : YTicks(f, s)) w = std::max(w, TextWidth(label, kTickSize));
  return 5 + 4 + w + (s.y_label.empty() ? 0 : 22) + 6;
}

void DrawAxes(Svg& svg, const Frame& f, const AxisStyle& s) {
  svg.Open("g", {{"class", "axes"}, {"font-size", Num(kTickSize)}, {"fill", "#222222"}});
  const auto xt = NiceTicks(f.x_lo, f.x_hi, s.x_target);
  const int xd = TickDecimals(xt);
  std::string ticks;
  for (double t : xt) {
    const double x = f.X(t);
    ticks += "M" + Num(x) + " " + Num(f.py + f.ph) + "v5";
    if (s.x_tick_labels)
      svg.Text(x, f.py + f.ph + 7 + kTickSize, Num(t, xd), {{"text-anchor", "middle"}});
  }
  const auto yt = YTicks(f, s);
  for (const auto& [t, label] : yt) {
    const double y = f.Y(t);
    ticks += "M" + Num(f.px) + " " + Num(y) + "h-5";
    if (s.y_tick_labels) svg.Text(f.px - 8, y + 0.35 * kTickSize, label, {{"text-anchor", "end"}});
  }
  if (s.grid) {
    std::string grid;
    for (double t : xt) grid += "M" + Num(f.X(t)) + " " + Num(f.py) + "v" + Num(f.ph);
    for (const auto& [t, label] : yt) grid += "M" + Num(f.px) + " " + Num(f.Y(t)) + "h" + Num(f.pw);
    svg.Empty("path",
              {{"d", grid}, {"stroke", "#e0e0e0"}, {"stroke-width", "1"}, {"fill", "none"}});
  }
  svg.Empty("path", {{"d", ticks}, {"stroke", "#333333"}, {"stroke-width", "1"}, {"fill", "none"}});
  svg.Empty("rect", {{"x", Num(f.px)},
                     {"y", Num(f.py)},
                     {"width", Num(f.pw)},
                     {"height", Num(f.ph)},
                     {"fill", "none"},
                     {"stroke", "#333333"},
                     {"stroke-width", "1"}});
  if (!s.x_label.empty())
    svg.Text(f.px + f.pw / 2, f.py + f.ph + 7 + kTickSize + 8 + kLabelSize, s.x_label,
             {{"text-anchor", "middle"}, {"font-size", Num(kLabelSize)}});
  if (!s.y_label.empty()) {
    const double x = f.px - LeftMargin(f, s) + 6 + kLabelSize;
    const double y = f.py + f.ph / 2;
    svg.Text(x, y, s.y_label,
             {{"text-anchor", "middle"},
              {"font-size", Num(kLabelSize)},
              {"transform", "rotate(-90 " + Num(x) + " " + Num(y) + ")"}});
  }
  svg.Close();
}

double TitleHeight(const std::string& title, const std::string& subtitle) {
  double h = 8;
  if (!title.empty()) h += kTitleSize + 6;
  if (!subtitle.empty()) h += kSubtitleSize + 6;
  return h + 6;
}

void DrawTitle(Svg& svg, double width, const std::string& title, const std::string& subtitle) {
  double y = 8;
  if (!title.empty()) {
    y += kTitleSize;
    svg.Text(width / 2, y, title,
             {{"text-anchor", "middle"}, {"font-size", Num(kTitleSize)}, {"font-weight", "bold"}});
    y += 6;
  }
  if (!subtitle.empty()) {
    y += kSubtitleSize;
    svg.Text(width / 2, y, subtitle,
             {{"text-anchor", "middle"}, {"font-size", Num(kSubtitleSize)}, {"fill", "#444444"}});
  }
}

namespace {
constexpr double kLegendRow = 19, kLegendPad = 8, kSwatch = 26;
}

Size LegendSize(const std::vector<LegendEntry>& entries) {
  if (entries.empty()) return {};
  double w = 0;
  for (const auto& e : entries) w = std::max(w, TextWidth(e.label, kLegendSize));
  return {2 * kLegendPad + kSwatch + 8 + w, 2 * kLegendPad + kLegendRow * entries.size()};
}

void DrawLegend(Svg& svg, double x, double y, const std::vector<LegendEntry>& entries) {
  if (entries.empty()) return;
  const Size size = LegendSize(entries);
  svg.Open("g", {{"class", "legend"}, {"font-size", Num(kLegendSize)}});
  svg.Empty("rect", {{"x", Num(x)},
                     {"y", Num(y)},
                     {"width", Num(size.w)},
                     {"height", Num(size.h)},
                     {"fill", "#ffffff"},
                     {"stroke", "#bbbbbb"},
                     {"rx", "3"}});
  for (size_t i = 0; i < entries.size(); ++i) {
    const LegendEntry& e = entries[i];
    const double cy = y + kLegendPad + kLegendRow * (i + 0.5);
    const double sx = x + kLegendPad;
    switch (e.kind) {
      case LegendEntry::kLine: {
        Attrs a = StrokeAttrs(e.color, e.width, e.dashed);
        a.insert(a.begin(), {"d", "M" + Num(sx) + " " + Num(cy) + "h" + Num(kSwatch)});
        svg.Empty("path", a);
        break;
      }
      case LegendEntry::kPatch: {
        Attrs a = {{"x", Num(sx + 3)}, {"y", Num(cy - 6)}, {"width", Num(kSwatch - 6)},
                   {"height", "12"},   {"fill", e.color},  {"fill-opacity", Num(e.opacity, 3)}};
        if (!e.stroke.empty()) a.insert(a.end(), {{"stroke", e.stroke}, {"stroke-width", "1.5"}});
        svg.Empty("rect", a);
        break;
      }
      case LegendEntry::kArrow: {
        const double x0 = sx + 2, x1 = sx + kSwatch - 2;
        svg.Empty("path", {{"d", "M" + Num(x0) + " " + Num(cy) + "H" + Num(x1 - 6)},
                           {"stroke", e.color},
                           {"stroke-width", "2"}});
        svg.Empty("path",
                  {{"d", "M" + Num(x1) + " " + Num(cy) + "l-7 -4.5v9z"}, {"fill", e.color}});
        break;
      }
    }
    svg.Text(sx + kSwatch + 8, cy + 0.35 * kLegendSize, e.label);
  }
  svg.Close();
}

void AddLegend(std::vector<LegendEntry>& entries, const LegendEntry& e) {
  if (e.label.empty()) return;
  for (const auto& o : entries)
    if (o.kind == e.kind && o.label == e.label && o.color == e.color) return;
  entries.push_back(e);
}

namespace {
std::vector<double> BarTicks(double vmin, double vmax) {
  auto t = NiceTicks(vmin, vmax, 6);
  if (vmin < 0 && vmax > 0 && std::find(t.begin(), t.end(), 0.0) == t.end()) {
    t.push_back(0.0);
    std::sort(t.begin(), t.end());
  }
  return t;
}
}  // namespace

double ColorBarTotalWidth(double vmin, double vmax, const std::string& label) {
  const auto t = BarTicks(vmin, vmax);
  const int d = TickDecimals(t);
  double w = 0;
  for (double v : t) w = std::max(w, TextWidth(Num(v, d), kTickSize));
  return kColorBarWidth + 5 + 4 + w + (label.empty() ? 0 : 8 + kLabelSize) + 4;
}

void DrawColorBar(Svg& svg, double x, double y, double h, double vmin, double vmax,
                  const std::string& label, const std::string& id) {
  svg.Open("defs");
  svg.Open("linearGradient", {{"id", id}, {"x1", "0"}, {"y1", "1"}, {"x2", "0"}, {"y2", "0"}});
  constexpr int kStops = 40;
  for (int k = 0; k <= kStops; ++k) {
    const double v = vmin + (vmax - vmin) * k / kStops;
    svg.Empty("stop", {{"offset", Num(double(k) / kStops, 4)},
                       {"stop-color", DivergingColor(v, vmin, vmax)}});
  }
  if (vmin < 0 && vmax > 0)  // exact white at 0
    svg.Empty("stop", {{"offset", Num(-vmin / (vmax - vmin), 4)}, {"stop-color", "#ffffff"}});
  svg.Close().Close();
  svg.Open("g", {{"class", "colorbar"}, {"font-size", Num(kTickSize)}, {"fill", "#222222"}});
  svg.Empty("rect", {{"x", Num(x)},
                     {"y", Num(y)},
                     {"width", Num(kColorBarWidth)},
                     {"height", Num(h)},
                     {"fill", "url(#" + id + ")"},
                     {"stroke", "#333333"},
                     {"stroke-width", "1"}});
  const auto t = BarTicks(vmin, vmax);
  const int d = TickDecimals(t);
  std::string ticks;
  double wmax = 0;
  for (double v : t) {
    const double ty = y + h - (v - vmin) / (vmax - vmin) * h;
    ticks += "M" + Num(x + kColorBarWidth) + " " + Num(ty) + "h5";
    svg.Text(x + kColorBarWidth + 8, ty + 0.35 * kTickSize, Num(v, d));
    wmax = std::max(wmax, TextWidth(Num(v, d), kTickSize));
  }
  svg.Empty("path", {{"d", ticks}, {"stroke", "#333333"}, {"stroke-width", "1"}});
  if (!label.empty()) {
    const double lx = x + kColorBarWidth + 9 + wmax + 8 + kLabelSize * 0.8, ly = y + h / 2;
    svg.Text(lx, ly, label,
             {{"text-anchor", "middle"},
              {"font-size", Num(kLabelSize)},
              {"transform", "rotate(-90 " + Num(lx) + " " + Num(ly) + ")"}});
  }
  svg.Close();
}

std::string PolylinePath(const Frame& f, const std::vector<std::vector<Point2>>& lines, bool closed,
                         double min_px) {
  std::string d;
  for (const auto& line : lines) {
    if (line.empty()) continue;
    double lx = f.X(line[0].x), ly = f.Y(line[0].y);
    // Appended piecewise: GCC 12 -Wrestrict misfires on `"literal" + std::string` here.
    d += 'M';
    d += Num(lx);
    d += ' ';
    d += Num(ly);
    size_t kept = 1;
    for (size_t i = 1; i < line.size(); ++i) {
      const double x = f.X(line[i].x), y = f.Y(line[i].y);
      if (i + 1 < line.size() && std::hypot(x - lx, y - ly) < min_px) continue;
      d += kept == 1 ? 'L' : ' ';
      d += Num(x);
      d += ' ';
      d += Num(y);
      lx = x, ly = y, ++kept;
    }
    if (closed) d += "Z";
  }
  return d;
}

Attrs StrokeAttrs(const std::string& color, double width, bool dashed) {
  Attrs a = {{"fill", "none"},
             {"stroke", color},
             {"stroke-width", Num(width)},
             {"stroke-linejoin", "round"},
             {"stroke-linecap", "round"}};
  if (dashed) a.push_back({"stroke-dasharray", Num(3.5 * width) + " " + Num(2.5 * width)});
  return a;
}

double Luminance(const std::string& color) {
  if (color.size() != 7 || color[0] != '#') return 1.0;
  const Rgb c = Hex(color.c_str());
  return (0.2126 * c[0] + 0.7152 * c[1] + 0.0722 * c[2]) / 255.0;
}

}  // namespace internal
}  // namespace frdp::plots
