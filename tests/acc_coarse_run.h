// The built-in ACC solved on acc-coarse in-process: model, grid and F* with its greedy
// policy, for tests of what is computed from a run (controllers, witnesses).
#pragma once

#include <memory>

#include "common/progress.h"
#include "dynamics/successors.h"
#include "model/grid_spec.h"
#include "model/registry.h"
#include "solve/solver.h"

namespace frdp {

struct AccCoarseRun {
  std::unique_ptr<Model> model = MakeModel("acc", FindModel("acc").defaults());
  const ContinuousModel& acc = dynamic_cast<const ContinuousModel&>(*model);
  Grid grid = LoadGrid("acc-coarse", *model);
  FrSolution solution;
  AccCoarseRun() {
    Progress quiet(false);
    const SuccessorTable t = BuildSuccessors(acc, grid, {}, quiet);
    solution = SolveRiskyBellman(t, acc.gamma(), {}, quiet);
  }
};

}  // namespace frdp
