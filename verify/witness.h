// Witness search (frdp verify, continuous models): a per-state check of a claim "x is not
// FR", independent of frdp's own policy. A witness is an action sequence under which the
// sampled-time system (ẋ = f(x, u) integrated with SUNDIALS, u held over each dt) stays in
// the box on every non-periodic axis, violates no constraint at any sample time, and
// reaches the goal: the same problem the grid solves, without the grid. One witness
// disproves the claim at that state.
//
// The search is a beam search over action sequences guided by the grid's F:
//   beam_0 = {x0};  beam_{k+1} = the `beam` best of {Φ(x, u) : x ∈ beam_k, u ∈ U}
// after dropping successors that leave the box or violate, and stopping at the first one in
// the goal. "Best" is the interpolated F (larger F: later violation, or a nearer goal),
// keeping one candidate per grid cell (the nearest node) so the beam does not collapse onto
// one path, with a seeded random share of the beam drawn from the rest for exploration.
// Unless `revisit`, a successor entering a cell that a state of an earlier beam occupied is
// dropped (its own parent's cell excepted: a step shorter than a cell stays in it), so a
// beam circling in a region it cannot leave safely dies instead of filling the horizon, and
// its room goes to cells not yet tried.
//
// Tolerances: the search integrates at search_rtol (or the given tolerances if these are
// looser), since it only proposes action sequences; a witness counts only once a fresh
// integrator at 100x tighter tolerances than the given ones replays it (ReplayWitness).
// A proposal that fails the replay (a path grazing an obstacle within the loose error) is
// searched again from its start at the given tolerances, as if the loose search had not
// been made.
//
//   WitnessOptions o;                                   // beam 32, 600 steps, seeded
//   WitnessSearch s = SearchWitnesses(model, grid, F, starts, o);
//   s.found, s.ci                                       // fraction with a Wilson interval
#pragma once

#include <cstdint>
#include <nlohmann/json.hpp>
#include <string>
#include <vector>

#include "dynamics/integrator.h"
#include "grid/grid.h"
#include "model/model.h"
#include "verify/verify.h"

namespace frdp::verify {

struct WitnessOptions {
  int beam = 32;                 // states kept per step
  int horizon = 600;             // steps searched at most
  std::int64_t budget = 100000;  // integrations per start state
  double explore = 0.25;         // share of the beam drawn at random from the rest
  std::uint64_t seed = 1;        // per start: seed + its index
  bool revisit = false;          // true: successors may re-enter cells of earlier beams
  double search_rtol = 1e-6;     // 0: search at `integrator`'s tolerances
  IntegratorOptions integrator;  // the run's; the replay uses 100x tighter
  /// The search's integrator: `integrator` with both tolerances scaled up by
  /// search_rtol / integrator.rtol when that is > 1.
  IntegratorOptions SearchIntegrator() const;
  /// The replay's integrator: `integrator` with both tolerances 100x tighter.
  IntegratorOptions ReplayIntegrator() const;
  /// Writes the search's settings into a check's details: beam, horizon_steps,
  /// budget_integrations, revisit_cells, search_rtol and replay_rtol.
  void Describe(nlohmann::json& details) const;
  /// Empty if valid, else what is wrong.
  std::string Invalid() const;
};

/// Why a search from one start ended.
enum class SearchEnd { kGoal, kBeamEmpty, kHorizon, kBudget };

struct Witness {
  std::vector<double> x0;
  bool found = false;             // replayed at the tight tolerances
  SearchEnd end = SearchEnd::kHorizon;
  int steps = 0;                  // beam steps searched
  bool searched_again = false;    // the loose search's proposal failed the replay
  std::vector<int> actions;       // action index per step, the last one enters the goal
  std::vector<double> x_goal;     // the state on arrival
  std::int64_t integrations = 0;  // spent on this start
};

/// Searches one start state x0 (grid.dim() entries, inside the box). `F` has grid.size()
/// node values (the claim being tested guides the search; it does not decide it). `flow`
/// and `ws` (the model's workspace, may be null) belong to the calling thread.
Witness SearchWitness(const ContinuousModel& model, const Grid& grid, const double* F,
                      const double* x0, const WitnessOptions& options, std::uint64_t seed,
                      FlowIntegrator& flow, ModelWorkspace* ws);

/// Replays `actions` from x0 with a fresh integrator: true iff every sample stays in the box
/// (periodic axes wrapped), none violates, and the last one, only the last, is in the goal.
/// `x_end` (optional) receives the final state.
bool ReplayWitness(const ContinuousModel& model, const Grid& grid, const double* x0,
                   const std::vector<int>& actions, const IntegratorOptions& integrator,
                   std::vector<double>* x_end = nullptr);

struct WitnessSearch {
  std::vector<Witness> witnesses;  // one per start, in order
  std::int64_t found = 0;          // replayed witnesses
  std::int64_t searched_again = 0;  // starts whose loose proposal failed the replay
  std::int64_t integrations = 0;
  Interval ci{0, 1};  // Wilson 95 % for found / starts
  double seconds = 0;
  double fraction() const {
    return witnesses.empty() ? 0 : double(found) / double(witnesses.size());
  }
  /// Counts, interval, and up to `listed` witnesses (start, steps, actions, arrival).
  nlohmann::json ToJson(const std::vector<std::string>& axis_names, int listed) const;
};

/// Searches every start (OpenMP over starts, one integrator per tolerance per thread).
WitnessSearch SearchWitnesses(const ContinuousModel& model, const Grid& grid,
                              const std::vector<double>& F,
                              const std::vector<std::vector<double>>& starts,
                              const WitnessOptions& options);

}  // namespace frdp::verify
