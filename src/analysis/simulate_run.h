// `frdp simulate RUN` as a pipeline: closed-loop trajectories of a continuous run under its
// controller (control/controller.h), integrated with SUNDIALS, written as arrays, CSV and a
// figure over the F slice.
//
//   SimulateRunOptions o;
//   o.run = "runs/acc";  o.starts = {{2.0, 0.0}};
//   const SimulateReport r = RunSimulate(o);   // writes o.out (default RUN/simulate)
//
// Starts: the given states (--from), then `samples` seeded uniform draws from the claimed
// FR region (non-terminal states of the box with interpolated F > the run's bound).
// A trajectory stops at its first terminal successor (goal, violation, left the box) or
// after `steps` steps (outcome timeout). Simulate computes without files (the Python
// package's run.simulate); RunSimulate reads a run directory, simulates and writes
// (WriteSimulation). Files in the output directory:
//   states.npy   (n_traj, steps+1, dim)  state k·dt; NaN after the trajectory ended
//   actions.npy  (n_traj, steps)         action index played at step k; -1 after the end
//   F.npy        (n_traj, steps+1)       V of each state: interpolated F, ±1 at terminal ones
//   outcome.npy  (n_traj,)               0 goal, 1 violation, 2 left_box, 3 timeout,
//                                        4 violation between samples (run checked them)
//   length.npy   (n_traj,)               steps played
//   trajectories.csv, simulate.json, trajectories.svg (the F slice through the first start)
#pragma once

#include <cstdint>
#include <nlohmann/json.hpp>
#include <optional>
#include <string>
#include <vector>

#include "analysis/problem.h"
#include "common/progress.h"
#include "control/controller.h"

namespace frdp::analysis {

struct SimulateRunOptions {
  std::string run;                          // run directory of a continuous model
  std::vector<std::vector<double>> starts;  // explicit starts, dim values each
  int samples = 0;                          // seeded draws from the claimed FR region
  std::uint64_t seed = 1;
  control::ControllerKind controller = control::ControllerKind::kLookahead;
  int steps = 1000;  // horizon per trajectory
  std::string out;   // "" = RUN/simulate
  std::optional<int> threads;
  bool figure = true;
  std::string start_name = "--from";  // how messages name a start (the Python package: x0)
};

struct SimulatedTrajectory {
  std::vector<std::vector<double>> states;  // length + 1 states
  std::vector<int> actions;                 // length actions
  std::vector<double> values;               // length + 1 values of V
  control::Outcome outcome = control::Outcome::kTimeout;
};

struct SimulateReport {
  std::vector<SimulatedTrajectory> trajectories;
  std::int64_t integrations = 0;
  std::string dir;      // where the files went
  nlohmann::json json;  // simulate.json
};

/// A state given from outside (a start, a controller's query): `values` entries (the grid's
/// dimension), finite, inside the box (periodic axes count as inside). Throws UserError
/// naming `what` and the state otherwise.
void CheckState(const Grid& grid, const double* x, std::size_t values, const std::string& what);

/// The certified bound b of a run's result.json (its solver's "bound"; 0 without one): the
/// claimed FR region is {F > b}.
double RunBound(const nlohmann::json& result);

/// What a simulation runs on: a continuous problem, its run's F (grid.size() entries, or
/// + 2) and policy (grid.size()), the bound, and the run's name for simulate.json.
struct SimulateInput {
  const Problem& problem;
  const double* F;
  const std::int32_t* policy;
  double bound = 0;
  std::string run;
};

/// Simulates every start of `options` (its `run`, `out` and `figure` unused) and fills
/// `json` (simulate.json); writes nothing. Reports one unit per trajectory to `progress` if
/// given; a cancellation there stops the run (Cancelled) after the trajectories under way.
/// Throws UserError on a tabular problem, a start of the wrong dimension, not finite or
/// outside the box.
SimulateReport Simulate(const SimulateInput& in, const SimulateRunOptions& options,
                        Progress* progress = nullptr);

/// The arrays of the files, as written: states (n, steps+1, dim), actions (n, steps), F
/// (n, steps+1), outcome (n), length (n), all float64 (NaN / -1 after a trajectory ends).
struct SimulateArrays {
  std::int64_t n = 0, steps = 0, dim = 0;
  std::vector<double> states, actions, values, outcome, length;
};
SimulateArrays TrajectoryArrays(const SimulateReport& r, int dim, int steps);

/// The file that marks a directory as `frdp simulate`'s output (replaced by the next
/// simulation into it; any other existing path is refused).
inline constexpr const char* kSimulateMarker = "simulate.json";

/// Writes the files of a simulation into `dir` atomically (a temporary sibling renamed when
/// complete; io/run_dir.h): the arrays, trajectories.csv, simulate.json and, if
/// options.figure and the grid has two axes or more, the figure. Throws UserError if `dir`
/// exists and is not a simulation's output (e.g. the run directory itself).
void WriteSimulation(const SimulateInput& in, const SimulateReport& r,
                     const SimulateRunOptions& options, const std::string& dir);

/// Reads the run, simulates every start and writes the files; throws UserError on a
/// tabular run, a start of the wrong dimension, not finite or outside the box.
SimulateReport RunSimulate(const SimulateRunOptions& options);

}  // namespace frdp::analysis
