// Helpers of the sound-mode tests: a model (built-in by name, or a model file by its path)
// with parameter overrides on a grid, its cell images and, solved, its bracket.
#pragma once

#include <memory>
#include <string>
#include <vector>

#include "common/progress.h"
#include "dynamics/integrator.h"
#include "file_model_util.h"
#include "model/grid_spec.h"
#include "sound/bracket.h"
#include "sound/cell_image.h"

namespace frdp {

struct SoundCase {
  std::unique_ptr<Model> model;
  Grid grid;
  std::unique_ptr<sound::CellImages> images;
  sound::Bracket bracket;  // empty unless made by SolveSoundCase
  const ContinuousModel& cont() const { return static_cast<const ContinuousModel&>(*model); }
};

// The model on `grid` (or on its grid named `grid_name`) with its cell images.
inline SoundCase MakeSoundCase(const std::string& model, const Grid* grid,
                               const std::string& grid_name = "",
                               const std::vector<std::string>& sets = {}, int max_hold = 4) {
  SoundCase s;
  s.model = MakeModelOrFile(model, sets);
  s.grid = grid ? *grid : LoadGrid(grid_name, *s.model);
  Progress quiet(false);
  s.images =
      std::make_unique<sound::CellImages>(s.cont(), s.grid, IntegratorOptions{}, max_hold, quiet);
  return s;
}

// MakeSoundCase and its bracket.
inline SoundCase SolveSoundCase(const std::string& model, const Grid* grid,
                                const std::string& grid_name = "",
                                const std::vector<std::string>& sets = {}, int max_hold = 4,
                                TableStorage storage = TableStorage::kAuto) {
  SoundCase s = MakeSoundCase(model, grid, grid_name, sets, max_hold);
  Progress quiet(false);
  s.bracket = sound::SolveBracket(s.cont(), s.grid, *s.images, 0, quiet, storage);
  return s;
}

}  // namespace frdp
