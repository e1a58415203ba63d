// Closed-loop simulation of the grid policy in continuous time (SPEC §6): from seeded
// uniform samples of the claimed FR region, the claimed infeasible region and the band of
// cells that straddle the FR boundary, integrate the true ODE with SUNDIALS (the model's
// flow Φ over dt, action held) under the grid policy, and count who reaches the goal
// without a violation.
//
// Policy at an off-node state x: a control::Controller (control/controller.h), by default
// the one-step lookahead on the interpolated F; the chosen successor is the trajectory's
// step, so the trajectory is the true flow, and it stops at the first terminal event.
// As in the grid problem (SPEC §2), g and c are evaluated at the sample times k·dt, and
// with the integrator options' between-sample check on, c over the whole of each step
// (counted as violations, and apart as violated_between_samples).
//
// Horizon: a claimed F(x) = γ^N says "goal within about N steps", so a class is simulated
// for horizon_factor · ln(F_min)/ln γ steps, F_min the smallest claimed F among its samples
// (at most max_steps).
#pragma once

#include <cstdint>
#include <nlohmann/json.hpp>
#include <string>
#include <vector>

#include "control/controller.h"
#include "dynamics/integrator.h"
#include "grid/grid.h"
#include "model/model.h"
#include "verify/verify.h"

namespace frdp::verify {

using control::ControllerKind;
using control::Outcome;

struct SimulationOptions {
  int samples = 1000;  // claimed-FR samples; claimed-infeasible and boundary get half
  double horizon_factor = 3;
  int max_steps = 5000;
  std::uint64_t seed = 1;
  ControllerKind policy = ControllerKind::kLookahead;
  IntegratorOptions integrator;
  int worst = 10;                     // counterexamples listed per class
  std::int64_t max_draws = 50000000;  // rejection-sampling budget per class
};

struct Trajectory {
  std::vector<double> x0, x_end;
  double claimed_F = 0;  // interpolated stored F at x0
  int cell_side = 0;     // x0's grid cell (grid/cells.h CellSideAt): +1 wholly FR, -1 no FR
                         // corner, 0 straddling
  Outcome outcome = Outcome::kTimeout;
  int steps = 0;
};

struct ClassResult {
  std::string name;        // claimed_fr, claimed_infeasible, boundary_band
  std::int64_t draws = 0;  // uniform draws needed to fill the class
  int horizon = 0;         // steps
  std::vector<Trajectory> runs;
  std::int64_t reached = 0, violated = 0, left_box = 0, timed_out = 0;
  bool between = false;               // steps were checked between samples
  std::int64_t violated_between = 0;  // of `violated`: met a constraint before a sample time
  Interval ci{0, 1};  // Wilson 95 % for reached / runs
  double fraction() const { return runs.empty() ? 0 : double(reached) / runs.size(); }
  /// Counts, the `worst` most confident counterexamples (claims the simulation contradicts)
  /// and counterexamples_by_quartile: per axis and for claimed_F, the samples in four
  /// equal-count bins by that value, with the counterexamples in each.
  nlohmann::json ToJson(const std::vector<std::string>& axis_names, int worst, bool fr_claim) const;
};

struct SimulationResult {
  ControllerKind policy;
  ClassResult claimed_fr, claimed_infeasible, boundary;
  std::int64_t integrations = 0;
  double seconds = 0;
};

/// F has grid.size() (or + 2) entries; policy has grid.size() entries; zero_tol the
/// certified bound below which |F| counts as 0.
SimulationResult SimulateClosedLoop(const ContinuousModel& model, const Grid& grid,
                                    const std::vector<double>& F,
                                    const std::vector<std::int32_t>& policy, double zero_tol,
                                    const SimulationOptions& options);

}  // namespace frdp::verify
