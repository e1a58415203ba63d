// Draws bench/results/scaling.csv (from bench/scaling.sh) as an SVG: total time and peak
// memory against node count, both on log scales, one series per model, with a slope-1
// reference line so linear growth is visible.
//   frdp_scaling_plot scaling.csv scaling.svg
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
  if (!series.empty() && !series[0].x.empty()) {
    // Reference: growth ∝ nodes through the first point of the first series.
    frdp::plots::Series ref;
    ref.label = "slope 1 (linear in nodes)";
    ref.color = "#999999";
    ref.dashed = true;
    const double x0 = series[0].x.front(), y0 = series[0].y.front();
    for (double x = x0; x <= series[0].x.back() + 1e-9; x += 0.25) {
      ref.x.push_back(x);
      ref.y.push_back(y0 * std::pow(10.0, x - x0));
    }
    series.push_back(ref);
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
