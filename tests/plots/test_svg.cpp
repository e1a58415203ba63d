// Tests for plots/svg.h: writer details, colour map, and that every figure kind renders cleanly.
//
// The render tests write SVG (and PNG) files to $FRDP_PLOTS_OUT if set (handy for looking at
// them), else to a temporary directory; they skip when rsvg-convert is not on PATH.
#include <gtest/gtest.h>

#include <cmath>
#include <cstdlib>
#include <filesystem>
#include <fstream>
#include <numbers>
#include <sstream>

#include "plots/contour.h"
#include "plots/svg.h"

namespace frdp::plots {
namespace {

bool OnPath(const char* tool) {
  return std::system((std::string("command -v ") + tool + " >/dev/null 2>&1").c_str()) == 0;
}

std::filesystem::path OutDir() {
  const char* env = std::getenv("FRDP_PLOTS_OUT");
  std::filesystem::path dir = env && *env
                                  ? std::filesystem::path(env)
                                  : std::filesystem::path(testing::TempDir()) / "frdp_plots";
  std::filesystem::create_directories(dir);
  return dir;
}

std::string ReadFile(const std::filesystem::path& p) {
  std::ifstream in(p, std::ios::binary);
  std::stringstream ss;
  ss << in.rdbuf();
  return ss.str();
}

// Writes name.svg, checks it is well-formed XML (xmllint, if present) and renders it to name.png
// with rsvg-convert: exit status 0 and nothing at all on stderr.
void ExpectRendersCleanly(const std::string& name, const std::string& svg) {
  const auto dir = OutDir();
  const auto svg_path = dir / (name + ".svg"), png_path = dir / (name + ".png");
  const auto err_path = dir / (name + ".stderr");
  {
    std::ofstream out(svg_path, std::ios::binary);
    out << svg;
  }
  if (OnPath("xmllint")) {
    const std::string cmd =
        "xmllint --noout '" + svg_path.string() + "' 2>'" + err_path.string() + "'";
    EXPECT_EQ(std::system(cmd.c_str()), 0) << ReadFile(err_path);
    EXPECT_EQ(ReadFile(err_path), "");
  }
  if (!OnPath("rsvg-convert")) GTEST_SKIP() << "rsvg-convert not on PATH";
  std::filesystem::remove(png_path);
  const std::string cmd = "rsvg-convert -o '" + png_path.string() + "' '" + svg_path.string() +
                          "' 2>'" + err_path.string() + "'";
  EXPECT_EQ(std::system(cmd.c_str()), 0);
  EXPECT_EQ(ReadFile(err_path), "");
  ASSERT_TRUE(std::filesystem::exists(png_path));
  EXPECT_GT(std::filesystem::file_size(png_path), 1000u);
}

size_t Count(const std::string& s, const std::string& what) {
  size_t n = 0;
  for (size_t p = s.find(what); p != std::string::npos; p = s.find(what, p + what.size())) ++n;
  return n;
}

// ACC-like synthetic F on ds in [-10, 10] m, dv in [-5, 5] m/s: 0.99^t inside the safe set
// |x + y|y|/2| <= 10, an F = 0 (feasible, unreachable) band where t is large, negative outside.
Field2D AccLike(int nx, int ny) {
  Field2D f = SampleField(-10, 10, nx, -5, 5, ny, [](double x, double y) {
    const double s = std::abs(x + y * std::abs(y) / 2);
    if (s > 10 || std::abs(x) > 10) return -std::clamp((s - 10) / 5, 0.05, 1.0);
    const double t = 45 * (std::abs(x) / 10 + std::abs(y) / 5);
    return t < 60 ? std::pow(0.99, t) : 0.0;
  });
  f.x_name = "ds", f.x_unit = "m", f.y_name = "dv", f.y_unit = "m/s";
  return f;
}

std::vector<std::vector<Point2>> ConstraintLines() {
  std::vector<std::vector<Point2>> lines(2);
  for (int i = 0; i <= 200; ++i) {
    const double y = -5 + 10.0 * i / 200;
    lines[0].push_back({10 - y * std::abs(y) / 2, y});
    lines[1].push_back({-10 - y * std::abs(y) / 2, y});
  }
  return lines;
}

HeatmapOptions AccOptions() {
  HeatmapOptions o;
  o.title = "Feasible reachable function F (synthetic ACC)";
  o.subtitle = "gamma = 0.99, grid 201 x 101 <test & escape>";
  o.contours = {{0.0, "F = 0 (feasible boundary)", "#000000", false, 1.8},
                {std::pow(0.99, 20), "F = 0.99^20 (20-step FR)", "#6a3d9a", true, 1.6},
                {std::pow(0.99, 40), "F = 0.99^40 (40-step FR)", "#1b7837", true, 1.6}};
  Overlay constraints;
  constraints.label = "constraint |ds + dv|dv|/2| = 10";
  constraints.lines = ConstraintLines();
  constraints.color = "#e08214";
  constraints.dashed = true;
  Overlay goal;
  goal.label = "goal set";
  goal.lines = {{{-1, -0.5}, {1, -0.5}, {1, 0.5}, {-1, 0.5}}};
  goal.color = "#00a000";
  goal.closed = true;
  goal.fill_opacity = 0.25;
  o.overlays = {constraints, goal};
  return o;
}

TEST(Svg, EscapesTextAndAttributes) {
  EXPECT_EQ(XmlEscape("a<b & \"c\" 'd'>"), "a&lt;b &amp; &quot;c&quot; &apos;d&apos;&gt;");
  EXPECT_EQ(XmlEscape(std::string("x\x01y\tz")), "xy\tz");
  EXPECT_EQ(XmlEscape("γ^N ≥ 0"), "γ^N ≥ 0");
  Svg svg(10, 10);
  svg.Text(1, 2, "<&>", {{"fill", "a\"b"}});
  const std::string doc = svg.Finish();
  EXPECT_NE(doc.find(">&lt;&amp;&gt;</text>"), std::string::npos);
  EXPECT_NE(doc.find("fill=\"a&quot;b\""), std::string::npos);
  EXPECT_NE(doc.rfind("</svg>"), std::string::npos);
}

TEST(Svg, FormatsNumbersCompactly) {
  EXPECT_EQ(Num(1.5), "1.5");
  EXPECT_EQ(Num(2.0), "2");
  EXPECT_EQ(Num(-0.0001), "0");
  EXPECT_EQ(Num(-1.2346, 3), "-1.235");
  EXPECT_EQ(Num(12.0, 0), "12");
  EXPECT_EQ(Num(std::nan("")), "0");
}

TEST(Svg, DivergingMapIsWhiteAtZeroBlueBelowRedAbove) {
  EXPECT_EQ(DivergingColor(0.0), "#ffffff");
  EXPECT_EQ(DivergingColor(1.0), "#67001f");
  EXPECT_EQ(DivergingColor(-1.0), "#053061");
  EXPECT_EQ(DivergingColor(5.0), DivergingColor(1.0));  // clamped
  EXPECT_NE(DivergingColor(1e-9), "#ffffff");           // any positive value is tinted
  auto channel = [](const std::string& c, int k) {
    return std::stoi(c.substr(1 + 2 * k, 2), nullptr, 16);
  };
  const std::string pos = DivergingColor(0.5), neg = DivergingColor(-0.5);
  EXPECT_GT(channel(pos, 0), channel(pos, 2));
  EXPECT_LT(channel(neg, 0), channel(neg, 2));
  // Asymmetric range: each side scaled on its own, so -0.2 on [-0.2, 1] is full blue.
  EXPECT_EQ(DivergingColor(-0.2, -0.2, 1.0), DivergingColor(-1.0));
}

TEST(Figures, HeatmapRendersWithLegendForEveryCurve) {
  const Field2D f = AccLike(201, 101);
  HeatmapOptions o = AccOptions();
  CategoryLayer cat;
  cat.cls.assign(f.v.size(), -1);
  for (int i = 0; i < f.nx; ++i)
    for (int j = 0; j < f.ny; ++j) {
      const double t = 45 * (std::abs(f.x(i)) / 10 + std::abs(f.y(j)) / 5);
      if (t > 50 && t < 53 && f.at(i, j) >= 0) cat.cls[i * f.ny + j] = f.x(i) > 0 ? 0 : 1;
    }
  cat.colors = {"#ff00ff", "#00bcd4"};
  cat.labels = {"FR only in reference", "FR only in candidate"};
  o.categories = cat;
  const std::string svg = HeatmapFigure(f, o);
  for (const auto& s : o.contours) EXPECT_NE(svg.find(XmlEscape(s.label)), std::string::npos);
  for (const auto& s : o.overlays) EXPECT_NE(svg.find(XmlEscape(s.label)), std::string::npos);
  for (const auto& s : cat.labels) EXPECT_NE(svg.find(s), std::string::npos);
  EXPECT_NE(svg.find("ds [m]"), std::string::npos);
  EXPECT_NE(svg.find("dv [m/s]"), std::string::npos);
  EXPECT_NE(svg.find("&lt;test &amp; escape&gt;"), std::string::npos);
  ExpectRendersCleanly("heatmap_acc", svg);
}

TEST(Figures, LargeHeatmapIsDownsampledToAFewMegabytes) {
  const Field2D f = AccLike(1001, 501);
  HeatmapOptions o = AccOptions();
  o.max_cells = 400;
  o.subtitle = "grid 1001 x 501, drawn as block means of at most 400 x 400 cells";
  const std::string svg = HeatmapFigure(f, o);
  // 1001 x 501 nodes in blocks of 3 x 2: at most 334 x 251 cell rectangles.
  const size_t begin = svg.find("class=\"heatmap\""), end = svg.find("</g>", begin);
  ASSERT_NE(begin, std::string::npos);
  EXPECT_LE(Count(svg.substr(begin, end - begin), "z"), 334u * 251u);
  EXPECT_GT(Count(svg.substr(begin, end - begin), "z"), 100u);
  EXPECT_LT(svg.size(), 4u << 20);
  ExpectRendersCleanly("heatmap_acc_large", svg);
}

TEST(Figures, SmallMultiplesRender) {
  std::vector<Panel> panels;
  for (int k = 0; k < 5; ++k) {
    const double r = 0.5 + 0.25 * k;
    Panel p;
    p.title = "iteration " + std::to_string(10 * k);
    Field2D a = SampleField(-2, 2, 81, -1.5, 1.5, 61,
                            [&](double x, double y) { return r - std::hypot(x, y / 0.8); });
    a.x_name = "x1", a.y_name = "x2";
    Field2D b = SampleField(-2, 2, 81, -1.5, 1.5, 61,
                            [&](double x, double y) { return 0.9 * r - std::hypot(x - 0.1, y); });
    p.layers.push_back({a, {{0.0, "FRPI: F = 0", "#0072b2", false, 1.8, 0.15}}});
    p.layers.push_back({b, {{0.0, "FPI: F = 0", "#d55e00", true, 1.8}}});
    panels.push_back(std::move(p));
  }
  SmallMultiplesOptions o;
  o.title = "FR region over iterations: FRPI vs FPI";
  o.subtitle = "synthetic";
  const std::string svg = SmallMultiples(panels, o);
  EXPECT_EQ(Count(svg, ">FRPI: F = 0<"), 1u);  // one legend for all panels
  EXPECT_EQ(Count(svg, ">iteration "), 5u);
  ExpectRendersCleanly("small_multiples", svg);
}

TEST(Figures, LineChartRendersLinearAndLog) {
  std::vector<Series> s(3);
  s[0].label = "FRPI sup-norm residual";
  s[1].label = "FPI sup-norm residual";
  s[1].dashed = true;
  s[2].label = "with zero entries (skipped on log)";
  s[2].markers = true;
  for (int k = 0; k <= 60; ++k) {
    for (auto& x : s) x.x.push_back(k);
    s[0].y.push_back(std::pow(0.8, k));
    s[1].y.push_back(std::pow(0.9, k));
    s[2].y.push_back(k % 10 == 5 ? 0.0 : 0.5 * std::pow(0.85, k));
  }
  LineChartOptions o;
  o.title = "Convergence";
  o.x_label = "iteration";
  o.y_label = "||F_k+1 - F_k||_inf";
  o.log_y = true;
  const std::string log_svg = LineChart(s, o);
  for (const auto& x : s) EXPECT_NE(log_svg.find(x.label), std::string::npos);
  EXPECT_NE(log_svg.find("10⁻⁵"), std::string::npos);
  ExpectRendersCleanly("line_log", log_svg);
  o.log_y = false;
  ExpectRendersCleanly("line_linear", LineChart(s, o));
}

TEST(Figures, FrozenLakeRendersEveryCell) {
  const std::vector<std::string> map = {"SFFF", "FHFH", "FFFH", "HFFG"};
  std::vector<double> value(16);
  std::vector<int> action(16);
  for (int s = 0; s < 16; ++s) {
    const char t = map[s / 4][s % 4];
    value[s] = t == 'H'   ? -1.0
               : t == 'G' ? 1.0
                          : std::pow(0.9, 6 - s / 4 - s % 4) * (s % 3 ? 1 : 0);
    action[s] = t == 'H' || t == 'G' ? -1 : s % 4;
  }
  FrozenLakeOptions o;
  o.title = "FrozenLake 4x4: F and greedy policy";
  const std::string svg = FrozenLakeFigure(map, value, action, o);
  EXPECT_EQ(Count(svg, "rotate("), 11u + 1u);  // 11 arrows (not holes/goal) + colour bar label
  EXPECT_EQ(Count(svg, "<circle"), 4u);        // holes
  EXPECT_NE(svg.find(">-1<"), std::string::npos);
  ExpectRendersCleanly("frozen_lake_4x4", svg);
  EXPECT_THROW(FrozenLakeFigure(map, {1.0}, {}, o), std::invalid_argument);
}

TEST(Figures, FrozenLakeEightByEightWithoutArrows) {
  const std::vector<std::string> map = {"SFFFFFFF", "FFFFFFFF", "FFFHFFFF", "FFFFFHFF",
                                        "FFFHFFFF", "FHHFFFHF", "FHFFHFHF", "FFFHFFFG"};
  std::vector<double> value(64);
  for (int s = 0; s < 64; ++s)
    value[s] = map[s / 8][s % 8] == 'H' ? -1 : std::pow(0.95, 14 - s / 8 - s % 8);
  FrozenLakeOptions o;
  o.title = "FrozenLake 8x8";
  o.subtitle = "values only";
  ExpectRendersCleanly("frozen_lake_8x8", FrozenLakeFigure(map, value, {}, o));
}

TEST(Figures, DiscHeatmapWithFilledRegion) {
  Field2D f = SampleField(-1.5, 1.5, 31, -1.3, 1.3, 27, [](double x, double y) {
    return std::clamp(1.0 - std::hypot(x, y), -1.0, 1.0);
  });
  HeatmapOptions o;
  o.title = "Disc";
  o.contours = {{0.0, "v = 0", "#000000", false, 1.6, 0.1}};
  ExpectRendersCleanly("heatmap_disc", HeatmapFigure(f, o));
}

}  // namespace
}  // namespace frdp::plots
