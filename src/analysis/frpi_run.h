// The frpi pipeline (frdp frpi): FRPI (paper Alg. 2) beside F* (eq. 9), eq. 8's V* and its
// optimal policy π_8, and the baselines' certificates, all on one successor table; or the
// evaluation (Alg. 1) of a user's policy. RunFrpiAnalysis computes a report, WriteFrpiRun
// turns it into a run directory (src/frpi/README.md lists the files and result.json keys).
//
// Domain choices made here:
//   goal value      V at the goal nodes: continuous models pay r = goal_reward on goal
//                   states, read as an absorbing goal, V(goal) = goal_reward / (1 - γ);
//                   FrozenLake pays +1 on the transition into G (in r(x, u)) and ends
//                   there, so its goal value is 0 (frpi/fr_region_identification.h).
//   initial states  FrozenLake's start state S, else uniform over the free nodes of the
//                   maximum FR region {F* > bound}.
//
//   FrpiRequest req;                                  // FrpiOptions' defaults
//   FrpiReport r = RunFrpiAnalysis(problem, req, progress);
//   std::string dir = WriteFrpiRun(problem, r);
#pragma once

#include <chrono>
#include <cstdint>
#include <optional>
#include <string>
#include <vector>

#include "analysis/problem.h"
#include "analysis/run_record.h"
#include "frpi/frpi.h"
#include "regions/set_comparison.h"
#include "solve/solver.h"

namespace frdp::analysis {

struct FrpiRequest {
  /// Evaluation, direct-solve limit, iteration limit and truncation; the solver options,
  /// goal value, initial policy and initial states are set from the problem and the fields
  /// below.
  FrpiOptions frpi;
  std::optional<double> goal_value;   // default: DefaultGoalValue
  std::optional<int> initial_action;  // this action everywhere; default FrpiOptions' A/2
  std::optional<double> penalty;      // penalty baseline; default DefaultPenalty
  std::string evaluate;               // a policy .npy: evaluate it instead of running FRPI
  bool sweeps_to_region = false;      // rerun FRPI and FPI counting sweeps to the region
};

/// The goal value of the V convention above for this problem.
double DefaultGoalValue(const Problem& p);

/// The `--evaluate` result: F^π and V^π of the user's policy.
struct EvaluatedPolicy {
  std::string path;
  std::vector<std::int32_t> policy;  // -1 on terminal nodes
  PolicyEvaluation evaluation;
  std::vector<std::int8_t> labels;  // RegionLabel of F^π at its bound
  SetComparison fr_vs_maximum_fr;
  double v_initial = 0;  // mean V^π over the initial states (NaN if none)
};

/// FRPI's and FPI's sweeps until their region estimates stay within kRegionAgreement of
/// their final regions.
struct SweepsToRegion {
  std::int64_t frpi_sweeps = -1, frpi_first_within = -1, frpi_final_fr = 0;
  std::int64_t fpi_sweeps = -1, fpi_first_within = -1, fpi_final_feasible = 0;
  std::string table_row;  // the row of bench/sweeps_to_region.md
};
inline constexpr double kRegionAgreement = 0.01;  // "within 1%": |A Δ B| / |B| ≤ 0.01

struct FrpiReport {
  std::chrono::steady_clock::time_point start;
  SuccessorTable table;
  FrpiOptions options;     // as run: goal value, initial states and policy filled in
  int initial_action = 0;  // the initial policy's action everywhere
  std::string initial_definition;
  FrSolution star;                           // F* (eq. 9)
  std::vector<std::int8_t> star_labels;      // RegionLabel of F* at its bound
  std::vector<bool> star_fr, star_feasible;  // the maximum FR and feasible regions
  std::optional<EvaluatedPolicy> evaluated;  // set by --evaluate; then nothing below is

  FrpiResult frpi;
  std::vector<std::int8_t> labels;  // RegionLabel of FRPI's F^π at F_bound
  std::vector<bool> fr;
  std::vector<double> v_star;  // eq. 8's V*
  SolveSummary v_star_summary;
  std::int64_t label_mismatches = 0, region_shrinks = 0;
  double max_abs_dF = 0, max_abs_dV_on_fr = 0;
  std::vector<std::int32_t> pi8;  // eq. 8's optimal policy (-1 on terminal nodes)
  PolicyEvaluation pi8_evaluation;
  SetComparison pi8_vs_maximum_fr, frpi_vs_pi8, frpi_vs_maximum_fr;
  std::int64_t pi8_policy_differences = 0;

  FrSolution G, Vh, Vp;  // baselines: FPI's G, discounted HJ V_h, penalty value V_p
  double penalty = 0;
  SetComparison g_vs_maximum_feasible, g_vs_maximum_fr, h_vs_maximum_feasible, h_vs_maximum_fr,
      penalty_fr_vs_maximum_fr;
  std::optional<SweepsToRegion> sweeps_to_region;

  bool converged() const { return frpi.termination == Termination::kConverged; }
};

/// Runs the pipeline on a resolved problem (expected semantics). Throws UserError on bad
/// input (options, an unwritable run directory, the --evaluate policy) before any heavy
/// computation.
FrpiReport RunFrpiAnalysis(const Problem& p, const FrpiRequest& request, Progress& progress);

/// Writes the run directory of `r` (arrays, trace, result.json) and returns its path.
std::string WriteFrpiRun(const Problem& p, const FrpiReport& r);

}  // namespace frdp::analysis
