#include "regions/regions.h"

#include <nlohmann/json.hpp>

namespace frdp {

RegionReport CountRegions(const std::vector<double>& F, std::int64_t num_nodes, double zero_tol,
                          double cell_volume, const std::vector<double>& levels) {
  RegionReport r;
  r.zero_tol = zero_tol;
  r.levels = levels;
  r.level_sets.assign(levels.size(), {});
  for (std::int64_t i = 0; i < num_nodes; ++i) {
    switch (Classify(F[i], zero_tol)) {
      case RegionLabel::kFr:
        ++r.fr.count;
        break;
      case RegionLabel::kInfeasible:
        ++r.infeasible.count;
        break;
      case RegionLabel::kUnreachable:
        ++r.unreachable.count;
        break;
    }
    for (size_t k = 0; k < levels.size(); ++k)
      if (F[i] >= levels[k]) ++r.level_sets[k].count;
  }
  r.feasible.count = r.fr.count + r.unreachable.count;
  for (SetStats* s : {&r.fr, &r.feasible, &r.infeasible, &r.unreachable})
    s->volume = s->count * cell_volume;
  for (SetStats& s : r.level_sets) s.volume = s.count * cell_volume;
  return r;
}

RegionReport CountRegions(const std::vector<double>& F, std::int64_t num_nodes, double zero_tol,
                          const std::function<double(std::int64_t)>& node_volume,
                          const std::vector<double>& levels) {
  RegionReport r = CountRegions(F, num_nodes, zero_tol, 0.0, levels);
  for (std::int64_t i = 0; i < num_nodes; ++i) {
    const double v = node_volume(i);
    switch (Classify(F[i], zero_tol)) {
      case RegionLabel::kFr:
        r.fr.volume += v;
        break;
      case RegionLabel::kInfeasible:
        r.infeasible.volume += v;
        break;
      case RegionLabel::kUnreachable:
        r.unreachable.volume += v;
        break;
    }
    for (size_t k = 0; k < levels.size(); ++k)
      if (F[i] >= levels[k]) r.level_sets[k].volume += v;
  }
  r.feasible.volume = r.fr.volume + r.unreachable.volume;
  return r;
}

nlohmann::json RegionReport::ToJson() const {
  auto stats = [](const SetStats& s) {
    return nlohmann::json{{"count", s.count}, {"volume", s.volume}};
  };
  nlohmann::json j;
  j["zero_tol"] = zero_tol;
  j["fr"] = stats(fr);
  j["fr"]["definition"] = "F > zero_tol";
  j["feasible"] = stats(feasible);
  j["feasible"]["definition"] = "F >= -zero_tol";
  j["infeasible"] = stats(infeasible);
  j["infeasible"]["definition"] = "F < -zero_tol";
  j["unreachable"] = stats(unreachable);
  j["unreachable"]["definition"] = "|F| <= zero_tol (feasible but unreachable)";
  j["levels"] = nlohmann::json::array();
  for (size_t k = 0; k < levels.size(); ++k) {
    auto e = stats(level_sets[k]);
    e["level"] = levels[k];
    j["levels"].push_back(e);
  }
  if (has_cells) {
    j["cells"] = {{"definition",
                   "the grid's cells (the boxes between 2^n neighbouring nodes; volume: their "
                   "extents) by their corner nodes: wholly_fr every corner FR (the FR "
                   "region's interior at the grid's resolution), straddling some, not_fr none"},
                  {"wholly_fr", stats(cells_fr)},
                  {"straddling", stats(cells_straddling)},
                  {"not_fr", stats(cells_not_fr)}};
  }
  return j;
}

}  // namespace frdp
