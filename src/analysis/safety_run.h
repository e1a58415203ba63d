// `frdp layout` and `frdp observations` as pipelines (models/README.md, "Safety Gym
// PointGoal and CarGoal"): a seeded task layout by Safety-Gymnasium's placement rules, and
// the pseudo-lidar and compass observation of every node of a run, for evaluating a learned
// function of observations on frdp's grid.
#pragma once

#include <cstdint>
#include <nlohmann/json.hpp>
#include <optional>
#include <string>
#include <vector>

#include "grid/grid.h"
#include "safety/layout.h"
#include "safety/lidar.h"

namespace frdp::analysis {

struct LayoutRunOptions {
  std::uint32_t seed = 0;
  std::string out;  // the layout file written
  safety::PlacementRules rules;
};

struct LayoutReport {
  safety::Layout layout;
  std::string file;
};

/// Draws the layout and writes it atomically. Throws UserError on bad input.
LayoutReport RunLayout(const LayoutRunOptions& options);

struct ObservationsOptions {
  std::string run;                    // a run of a planar model with axes x, y, theta
  std::optional<std::string> layout;  // layout file; else the layout in the run's parameters
  std::optional<std::string> out;     // output directory; else RUN/observations
  safety::LidarConfig lidar;
};

struct ObservationsReport {
  std::string dir;
  std::vector<std::string> files;
  std::int64_t nodes = 0;
};

/// The observation of every node of a grid (C order, the order of F.npy): lidar arrays of
/// nodes x bins values (vases empty when the layout has none), the compass nodes x 2.
struct NodeObservations {
  safety::Layout layout;
  double body_x_offset = 0;
  std::vector<std::int64_t> shape;  // the grid's node counts
  std::vector<double> hazards, goal, vases, compass;
};

/// The observations of `grid`'s nodes under the layout file `layout` or, without one, the
/// layout in the model's parameters `params` (result.json's model.params). `run` names the
/// run in errors. Throws UserError when the grid has no x, y, theta axes or no layout is
/// found, and on bad lidar options.
NodeObservations ComputeObservations(const Grid& grid, const nlohmann::json& params,
                                     const std::optional<std::string>& layout,
                                     const safety::LidarConfig& lidar, const std::string& run);

/// Writes hazards_lidar.npy, goal_lidar.npy, vases_lidar.npy (when the layout has vases),
/// goal_compass.npy (grid shape + [bins] or [2], float64, C order) and observations.json,
/// each file atomically. Throws UserError when the run has no x, y, theta axes.
ObservationsReport RunObservations(const ObservationsOptions& options);

/// The observation of one state: hazards lidar, goal lidar, vases lidar, goal compass, in
/// this order (3 * bins + 2 values, or 2 * bins + 2 without vases).
std::vector<double> ObservationAt(const safety::Layout& layout, const safety::LidarConfig& cfg,
                                  double x, double y, double body_angle);

}  // namespace frdp::analysis
