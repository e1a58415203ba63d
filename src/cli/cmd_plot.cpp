// frdp plot: the figures of an existing run (F heatmap on a slice or projection,
// convergence; FRPI against FPI for frpi runs), written into RUN/figures/ or --out.
#include <cstdio>
#include <memory>

#include "analysis/plot_run.h"
#include "cli/commands.h"

namespace frdp::cli {

void AddPlotCommand(CLI::App& app, int* exit_code) {
  auto a = std::make_shared<analysis::PlotRunOptions>();
  CLI::App* cmd =
      app.add_subcommand("plot",
                         "draw a run's figures (F heatmap with region boundaries, gamma^N levels, "
                         "constraint lines, goal outline; convergence) as SVG");
  cmd->add_option("run", a->run, "run directory written by frdp solve")->required();
  cmd->add_option("--slice", a->slice,
                  "fix hidden axes of >2-D runs, 'axis=value[,axis=value...]' at the nearest node "
                  "(repeatable; the same slices as frdp check): the first two axes left unnamed "
                  "are drawn, every other axis sits at its node nearest 0")
      ->take_all();
  cmd->add_option(
      "--axes", a->axes,
      "the two axes drawn, e.g. --axes x,z (default: the first two --slice leaves unnamed)");
  cmd->add_flag("--project-max", a->project_max, "max over the hidden axes instead of a slice");
  cmd->add_option("--levels", a->levels,
                  "F levels drawn as N-step FR curves (default: the model's, e.g. 0.1 0.2 0.3)")
      ->delimiter(',');
  cmd->add_option("--out,-o", a->out, "output directory (default RUN/figures)");
  cmd->callback([a, exit_code]() {
    for (const auto& f : analysis::RunPlot(*a).files) std::printf("wrote %s\n", f.c_str());
    *exit_code = 0;
  });
}

}  // namespace frdp::cli
