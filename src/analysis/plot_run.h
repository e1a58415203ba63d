// `frdp plot` as a pipeline: the figures of an existing run directory (SPEC §7). Every run
// gets the F heatmap (or FrozenLake's map) on a slice or max-projection and its convergence
// curve; an `frdp frpi` run also gets FRPI's iterations against FPI's sweeps and the region
// sizes against sweeps (the paper's Figs. 7-8, exact).
#pragma once

#include <optional>
#include <string>
#include <vector>

namespace frdp::analysis {

struct PlotRunOptions {
  std::string run;                  // run directory written by frdp solve or frdp frpi
  std::vector<std::string> slice;   // slice specs, joined into one (grid/slice.h)
  std::optional<std::string> axes;  // "a,b": the drawn axes; else the slice's first free two
  bool project_max = false;         // max over the hidden axes instead of the slice
  std::vector<double> levels;       // F levels drawn as N-step FR curves; empty = the model's
  std::optional<std::string> out;   // output directory; else RUN/figures
};

struct PlotReport {
  std::vector<std::string> files;  // the figures written
};

/// Reads the run, validates every option, then writes the figures (each atomically).
/// Throws UserError on bad input.
PlotReport RunPlot(const PlotRunOptions& options);

}  // namespace frdp::analysis
