// frdp plot: the figures of an existing run (F heatmap on a slice or projection,
// convergence), written into RUN/figures/ or --out.
#include <cstdio>
#include <fstream>
#include <memory>

#include "cli/commands.h"
#include "cli/figures.h"
#include "common/error.h"
#include "io/npy.h"

namespace frdp::cli {
namespace {

struct PlotArgs {
  std::string run;
  std::vector<std::string> slice;
  std::string axes;
  bool project_max = false;
  std::vector<double> levels;
  std::string out;
};

std::vector<double> ReadHistory(const std::string& path) {
  std::vector<double> h;
  std::ifstream in(path);
  std::string line;
  std::getline(in, line);  // header
  while (std::getline(in, line)) {
    const auto comma = line.find(',');
    if (comma != std::string::npos) h.push_back(std::stod(line.substr(comma + 1)));
  }
  return h;
}

int RunPlot(const PlotArgs& a) {
  nlohmann::json j;
  Problem p = LoadRunProblem(a.run, &j);
  const NpyArray F = ReadNpy(a.run + "/F.npy");
  FRDP_THROW_UNLESS(F.size() == p.grid.size(),
                    Str(a.run, "/F.npy has ", F.size(), " values, the grid has ", p.grid.size()));
  std::vector<std::int32_t> policy;
  if (p.tabular()) {
    const NpyArray P = ReadNpy(a.run + "/policy.npy");
    FRDP_THROW_UNLESS(P.size() == p.grid.size(), Str(a.run, "/policy.npy has the wrong size"));
    policy.assign(P.data.begin(), P.data.end());
  }
  const plots::SliceSpec slice = plots::ParseSlice(p.grid, a.slice, a.axes, a.project_max);
  FigureData d;
  d.F = &F.data;
  d.policy = &policy;
  d.bound = j.at("solver").at("bound").get<double>();
  d.history = ReadHistory(a.run + "/convergence.csv");
  const std::string dir = a.out.empty() ? a.run + "/figures" : a.out;
  if (!a.levels.empty()) {
    for (double L : a.levels)
      FRDP_THROW_UNLESS(L > 0 && L <= 1, Str("--levels must be in (0, 1], got ", L));
    d.levels = a.levels;
  }
  const std::vector<std::string> files = WriteFigures(dir, p, d, slice);
  for (const auto& f : files) std::printf("wrote %s\n", f.c_str());
  return 0;
}

}  // namespace

void AddPlotCommand(CLI::App& app, int* exit_code) {
  auto args = std::make_shared<PlotArgs>();
  CLI::App* cmd = app.add_subcommand(
      "plot", "draw a run's figures (F heatmap with region boundaries, gamma^N levels, "
              "constraint lines, goal outline; convergence) as SVG");
  cmd->add_option("run", args->run, "run directory written by frdp solve")->required();
  cmd->add_option("--slice", args->slice,
                  "fix a hidden axis for >2-D runs: --slice theta=0 (repeatable; default: the "
                  "node nearest 0)")
      ->take_all();
  cmd->add_option("--axes", args->axes, "the two axes drawn, e.g. --axes x,z (default: first two)");
  cmd->add_flag("--project-max", args->project_max, "max over the hidden axes instead of a slice");
  cmd->add_option("--levels", args->levels,
                  "F levels drawn as N-step FR curves (default: the model's, e.g. 0.1 0.2 0.3)")
      ->delimiter(',');
  cmd->add_option("--out,-o", args->out, "output directory (default RUN/figures)");
  cmd->callback([args, exit_code]() { *exit_code = RunPlot(*args); });
}

}  // namespace frdp::cli
