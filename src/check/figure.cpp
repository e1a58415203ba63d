// The overlay figure of frdp check, drawn with the shared figure code (plots/svg.h): one panel
// per slice with the truth's and the learned boundary, disagreeing nodes shaded (the
// {indicator > 1/2} region around each node of a class), unsafe inclusion in its own colour,
// and one legend.
#include <cmath>
#include <string>
#include <vector>

#include "check/check.h"
#include "common/error.h"
#include "plots/svg.h"

namespace frdp::check {
namespace {

// Okabe–Ito colours (colour-blind friendly).
constexpr const char* kTruthColor = "#000000";
constexpr const char* kLearnedColor = "#0072B2";
constexpr const char* kMissedColor = "#56B4E9";
constexpr const char* kUnsafeColor = "#D55E00";
constexpr const char* kOverclaimColor = "#CC79A7";

// 1 on the slice nodes of class `cls`, 0 elsewhere.
plots::Field2D Indicator(const SliceResult& r, Agreement cls) {
  plots::Field2D f = r.truth_field;
  for (size_t k = 0; k < f.v.size(); ++k) f.v[k] = r.classes[k] == cls ? 1.0 : 0.0;
  return f;
}

}  // namespace

std::string OverlayFigure(const Grid& g, const std::vector<SliceResult>& slices,
                          const std::string& title) {
  std::vector<plots::Panel> panels;
  for (size_t s = 0; s < slices.size(); ++s) {
    const SliceResult& r = slices[s];
    const bool first = s == 0;  // legend entries once
    plots::Panel p;
    p.title = Str(r.slice.Describe(g), ": Hausdorff ",
                  std::isfinite(r.hausdorff) ? Short(r.hausdorff, 4) : std::string("inf"));
    for (auto [cls, color, label] :
         {std::tuple{Agreement::kMissed, kMissedColor, "missed (truth only)"},
          std::tuple{Agreement::kUnsafe, kUnsafeColor, "unsafe inclusion"},
          std::tuple{Agreement::kOverclaim, kOverclaimColor, "over-claimed, not infeasible"}}) {
      plots::PanelLayer layer{Indicator(r, cls), {}};
      layer.levels.push_back({0.5, first ? label : "", color, false, 0.6, 0.55, true});
      p.layers.push_back(layer);
    }
    p.overlays.push_back({first ? "truth boundary" : "", r.truth_curves, kTruthColor, false,
                          false, 0.0, 1.8});
    p.overlays.push_back({first ? "learned boundary" : "", r.learned_curves, kLearnedColor, true,
                          false, 0.0, 1.8});
    panels.push_back(std::move(p));
  }
  plots::SmallMultiplesOptions opt;
  opt.title = title;
  opt.columns = slices.size() > 1 ? 2 : 1;
  opt.panel_width = 520;
  opt.panel_height = 380;
  return plots::SmallMultiples(panels, opt);
}

}  // namespace frdp::check
