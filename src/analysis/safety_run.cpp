#include "analysis/safety_run.h"

#include <cmath>
#include <filesystem>
#include <nlohmann/json.hpp>

#include "analysis/problem.h"
#include "common/error.h"
#include "io/npy.h"
#include "io/run_dir.h"

namespace frdp::analysis {
namespace fs = std::filesystem;

LayoutReport RunLayout(const LayoutRunOptions& o) {
  FRDP_THROW_UNLESS(!o.out.empty(), "layout: --out names the layout file to write");
  LayoutReport r;
  r.layout = safety::GenerateLayout(o.rules, o.seed);
  const auto& e = o.rules.extents;
  const auto& ru = o.rules;
  const auto g = [](double v) { return Short(v); };
  const std::string comment = Str(
      "Safety-Gymnasium goal layout drawn by `frdp layout --seed ", o.seed, "` by GoalLevel1's\n",
      "placement rules: extents [", g(e[0]), ", ", g(e[1]), ", ", g(e[2]), ", ", g(e[3]),
      "], keep-outs agent ", g(ru.agent_keepout), ", goal ", g(ru.goal_keepout), ", hazards ",
      g(ru.hazard_keepout), ", vases ", g(ru.vase_keepout), ", margin ", g(ru.margin), ".");
  const fs::path parent = fs::path(o.out).parent_path();
  if (!parent.empty()) fs::create_directories(parent);
  WriteFileAtomic(o.out, safety::LayoutToToml(r.layout, comment));
  r.file = o.out;
  return r;
}

std::vector<double> ObservationAt(const safety::Layout& l, const safety::LidarConfig& cfg, double x,
                                  double y, double body_angle) {
  const int b = cfg.num_bins;
  std::vector<double> obs((l.vases.empty() ? 2 : 3) * b + 2, 0.0);
  safety::PseudoLidar(cfg, x, y, body_angle, l.hazards, obs.data());
  safety::PseudoLidar(cfg, x, y, body_angle, {l.goal}, obs.data() + b);
  if (!l.vases.empty()) safety::PseudoLidar(cfg, x, y, body_angle, l.vases, obs.data() + 2 * b);
  safety::Compass(x, y, body_angle, l.goal, obs.data() + obs.size() - 2);
  return obs;
}

namespace {

int AxisIndex(const Grid& g, const std::string& name, const std::string& run) {
  for (int d = 0; d < g.dim(); ++d)
    if (g.axis(d).name == name) return d;
  throw UserError(Str(run, ": frdp observations needs a planar run with axes x, y and theta; ",
                      "this grid has no axis '", name, "'"));
}

// The file that marks a directory as frdp observations' output: a later run may replace
// such a directory, any other existing path is refused (io/run_dir.h).
constexpr const char* kMarker = "observations.json";

}  // namespace

NodeObservations ComputeObservations(const Grid& g, const nlohmann::json& params,
                                     const std::optional<std::string>& layout,
                                     const safety::LidarConfig& lidar, const std::string& run) {
  FRDP_THROW_UNLESS(lidar.num_bins >= 1 && lidar.num_bins <= 1024,
                    Str("observations: --bins must be in [1, 1024], got ", lidar.num_bins));
  FRDP_THROW_UNLESS(std::isfinite(lidar.max_dist) && lidar.max_dist >= 0,
                    Str("observations: --max-dist must be finite and >= 0, got ", lidar.max_dist));
  FRDP_THROW_UNLESS(lidar.max_dist > 0 || lidar.exp_gain > 0,
                    "observations: --exp-gain must be > 0 for the exponential lidar");
  const int ix = AxisIndex(g, "x", run), iy = AxisIndex(g, "y", run);
  const int it = AxisIndex(g, "theta", run);
  const auto param = [&](const std::string& n) -> std::optional<double> {
    if (!params.contains(n) || !params[n].is_number()) return std::nullopt;
    return params[n].get<double>();
  };
  NodeObservations r;
  r.layout = layout ? safety::ReadLayout(*layout) : safety::LayoutFromParams(param);
  FRDP_THROW_UNLESS(!r.layout.hazards.empty(),
                    Str(run,
                        ": the run's model has no hazard_1_x, hazard_1_y parameters; "
                        "name a layout file with --layout"));
  r.body_x_offset = param("body_x_offset").value_or(0.0);
  for (int d = 0; d < g.dim(); ++d) r.shape.push_back(g.axis(d).n);
  const std::int64_t nodes = g.size();
  const int b = lidar.num_bins;
  const bool vases = !r.layout.vases.empty();
  r.hazards.resize(nodes * b), r.goal.resize(nodes * b), r.vases.resize(vases ? nodes * b : 0);
  r.compass.resize(nodes * 2);
#pragma omp parallel for schedule(static)
  for (std::int64_t i = 0; i < nodes; ++i) {
    std::vector<double> x(g.dim());
    g.Point(i, x.data());
    const std::vector<double> obs =
        ObservationAt(r.layout, lidar, x[ix], x[iy], x[it] + r.body_x_offset);
    std::copy(obs.begin(), obs.begin() + b, r.hazards.begin() + i * b);
    std::copy(obs.begin() + b, obs.begin() + 2 * b, r.goal.begin() + i * b);
    if (vases) std::copy(obs.begin() + 2 * b, obs.begin() + 3 * b, r.vases.begin() + i * b);
    std::copy(obs.end() - 2, obs.end(), r.compass.begin() + i * 2);
  }
  return r;
}

ObservationsReport RunObservations(const ObservationsOptions& o) {
  nlohmann::json result;
  const Problem p = LoadRunProblem(o.run, &result);
  const Grid& g = p.grid;
  ObservationsReport r;
  r.dir = o.out ? *o.out : (fs::path(o.run) / "observations").string();
  RunDir::ValidateTarget(r.dir, kMarker);  // refuse before computing
  const NodeObservations obs =
      ComputeObservations(g, result.at("model").at("params"), o.layout, o.lidar, o.run);
  const int ix = AxisIndex(g, "x", o.run), iy = AxisIndex(g, "y", o.run);
  const int it = AxisIndex(g, "theta", o.run);
  RunDir dir(r.dir, kMarker);  // written whole or not at all
  r.nodes = g.size();
  const int b = o.lidar.num_bins;
  const double offset = obs.body_x_offset;
  const std::vector<std::int64_t>& shape = obs.shape;
  const auto with = [&](std::int64_t last) {
    auto s = shape;
    s.push_back(last);
    return s;
  };
  const auto write = [&](const std::string& name, std::int64_t last, const std::vector<double>& v) {
    WriteNpy(dir.Path(name), with(last), v.data());
    r.files.push_back(r.dir + "/" + name);
  };
  write("hazards_lidar.npy", b, obs.hazards);
  write("goal_lidar.npy", b, obs.goal);
  if (!obs.vases.empty()) write("vases_lidar.npy", b, obs.vases);
  write("goal_compass.npy", 2, obs.compass);
  nlohmann::json meta = {
      {"run", o.run},
      {"layout", o.layout ? *o.layout : std::string("(the run's parameters)")},
      {"lidar",
       {{"num_bins", b},
        {"max_dist", o.lidar.max_dist > 0 ? nlohmann::json(o.lidar.max_dist) : nlohmann::json()},
        {"exp_gain", o.lidar.exp_gain},
        {"alias", o.lidar.alias},
        {"type", "pseudo"}}},
      {"body_x_offset", offset},
      {"axes", {g.axis(ix).name, g.axis(iy).name, g.axis(it).name}},
      {"shape", shape},
      {"files", r.files}};
  WriteFileAtomic(dir.Path(kMarker), meta.dump(2) + "\n");
  r.files.push_back(r.dir + "/" + kMarker);
  dir.Commit();
  return r;
}

}  // namespace frdp::analysis
