#include "analysis/figures.h"

#include <cstdio>
#include <filesystem>

#include "common/error.h"
#include "io/run_dir.h"

namespace frdp::analysis {

Slice FigureSlice(const Grid& g, const std::vector<std::string>& specs,
                  const std::optional<std::string>& axes) {
  if (g.dim() < 2 && specs.empty() && !axes) return {};  // no heatmap to slice
  std::string spec;
  for (const std::string& s : specs) spec += (spec.empty() ? "" : ",") + s;
  if (!axes) return ParseSlice(g, spec);
  const auto [ax, ay] = ParseSliceAxes(g, *axes);
  return ParseSlice(g, spec, ax, ay);
}

std::vector<std::string> WriteFigures(const std::string& dir, const Problem& p, const FigureData& d,
                                      const Slice& slice, bool project_max) {
  std::filesystem::create_directories(dir);
  std::vector<std::string> written;
  const std::string what = d.suffix.empty() ? "" : " (" + d.suffix.substr(1) + ")";
  char gamma[32];
  std::snprintf(gamma, sizeof gamma, "%g", p.model->gamma());
  const std::string title =
      Str(p.model->name(), ": F* on ", p.grid.name(), what, ", gamma = ", gamma);
  const std::string f_path = dir + "/F" + d.suffix + ".svg";
  if (const TabularModel* tab = p.tabular(); tab && !tab->map_rows().empty()) {
    FRDP_ASSERT(d.policy != nullptr);
    WriteFileAtomic(f_path, plots::MapSvg(*tab, *d.F, *d.policy, title));
    written.push_back(f_path);
  } else if (p.grid.dim() >= 2) {
    WriteFileAtomic(f_path, plots::FHeatmapSvg({*p.model, p.grid, *d.F, d.bound,
                                                d.levels.value_or(p.model->default_levels()), slice,
                                                project_max, title}));
    written.push_back(f_path);
  }
  if (!d.history.empty()) {
    const std::string c_path = dir + "/convergence" + d.suffix + ".svg";
    WriteFileAtomic(c_path, plots::ConvergenceSvg(d.history, "convergence: " + title));
    written.push_back(c_path);
  }
  return written;
}

}  // namespace frdp::analysis
