// Draws bench/results/scaling.csv (from bench/scaling.sh) as an SVG: total time and peak
// memory against node count, both on log scales, one series per model, with a slope-1
// reference line so linear growth is visible.
//   frdp_scaling_plot scaling.csv scaling.svg
#include <algorithm>
#include <cmath>
#include <cstdio>
#include <fstream>
#include <map>
#include <sstream>
#include <string>
#include <vector>

#include "io/run_dir.h"
#include "plots/svg.h"

int main(int argc, char** argv) {
  if (argc != 3) {
    std::fprintf(stderr, "usage: frdp_scaling_plot scaling.csv out.svg\n");
    return 2;
  }
  std::ifstream in(argv[1]);
  std::string line;
  std::getline(in, line);
  std::map<std::string, frdp::plots::Series> time, mem;
  while (std::getline(in, line)) {
    std::vector<std::string> c;
    std::stringstream ss(line);
    std::string f;
    while (std::getline(ss, f, ',')) c.push_back(f);
    if (c.size() < 11) continue;
    const double nodes = std::stod(c[2]);
    auto& t = time[c[0]];
    t.label = c[0] + ": total time [s]";
    t.markers = true;
    t.x.push_back(std::log10(nodes));
    t.y.push_back(std::stod(c[6]));
    auto& m = mem[c[0]];
    m.label = c[0] + ": peak memory [GB]";
    m.markers = true;
    m.dashed = true;
    m.x.push_back(std::log10(nodes));
    m.y.push_back(std::stod(c[8]) / 1024.0);
  }
  std::vector<frdp::plots::Series> series;
  for (auto& [k, s] : time) series.push_back(s);
  for (auto& [k, s] : mem) series.push_back(s);
  if (!series.empty()) {
    // Reference: growth ∝ nodes through the largest run's time (small runs are dominated by
    // fixed costs), across the whole node range.
    const frdp::plots::Series* far = nullptr;
    double x_lo = 1e300;
    for (const auto& s : series) {
      if (s.x.empty()) continue;
      x_lo = std::min(x_lo, s.x.front());
      if (far == nullptr || s.x.back() > far->x.back()) far = &s;
    }
    frdp::plots::Series ref;
    ref.label = "slope 1 (linear in nodes)";
    ref.color = "#999999";
    ref.dashed = true;
    if (far != nullptr) {
      const double x1 = far->x.back(), y1 = far->y.back();
      for (double x = x_lo; x < x1 + 0.125; x += 0.25) {
        const double xx = std::min(x, x1);
        ref.x.push_back(xx);
        ref.y.push_back(y1 * std::pow(10.0, xx - x1));
      }
      series.push_back(ref);
    }
  }
  frdp::plots::LineChartOptions opt;
  opt.title = "frdp scaling: time and memory against grid size";
  opt.subtitle = "end-to-end frdp solve (successors + risky Bellman to residual 1e-9)";
  opt.x_label = "log10(nodes)";
  opt.y_label = "seconds / GB";
  opt.log_y = true;
  frdp::WriteFileAtomic(argv[2], frdp::plots::LineChart(series, opt));
  return 0;
}
