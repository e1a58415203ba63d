// Named grid specs (grids/*.toml) and inline grid tables, resolved against a model's state.
//
//   # grids/acc-coarse.toml
//   model = "acc"
//   description = "ACC, 201 x 101 nodes"
//   interpolation = "multilinear"        # or "simplex"
//   [[axis]]
//   name = "ds"                          # must follow the model's state order
//   lo = -10.0                           # lo/hi default to the model's box
//   hi = 10.0
//   n = 201
//   [[axis]]
//   name = "dv"
//   nodes = [-5.0, -2.0, -0.5, 0.0, 0.5, 2.0, 5.0]   # explicit nodes: lo, hi are the ends
//   # or: n = 51 and grade = {at = 0.0, ratio = 3.0}: geometric growth away from `at`,
//   #     the node density at `at` `ratio` × the farther end's (grid/grid.h GradedNodes)
//
// Periodicity comes from the model (angles, phases); periodic axes are uniform.
#pragma once

#include <string>
#include <vector>

#include "grid/grid.h"
#include "model/model.h"  // also forward-declares toml::table (model/params.h)

namespace frdp {

struct GridSpecInfo {
  std::string name, path, model, description;
  std::int64_t nodes = 0;
};

/// Directories searched for named grids: $FRDP_GRID_PATH (colon separated), then
/// GridDataDir() (model/data_dirs.h: the source tree's grids/ or an installed copy).
std::vector<std::string> GridSearchPath();
/// Every grid spec found on the search path.
std::vector<GridSpecInfo> ListGridSpecs();
/// The path of a named grid, or `name_or_path` itself if it names a file.
std::string ResolveGridPath(const std::string& name_or_path);
/// Loads a grid spec file for `model`; throws UserError naming the file and the problem.
Grid LoadGrid(const std::string& name_or_path, const Model& model);
/// A grid from a TOML table (a grid file's root or a config's [grid] table).
Grid GridFromToml(const toml::table& t, const Model& model, const std::string& name,
                  const std::string& where);

}  // namespace frdp
