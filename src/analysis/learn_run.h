// The learn pipeline (frdp learn): a tabular learner (learn/learners.h, paper Fig. 5) on
// FrozenLake, its learned region against the exact F^π of its greedy policy (Alg. 1) and
// against the maximum FR region {F* > bound} (eq. 9). RunLearnAnalysis computes a report,
// WriteLearnRun turns it into a run directory (src/frpi/README.md lists the files).
//
//   LearnOptions o; o.learner = Learner::kFpi; o.seed = 3;
//   LearnReport r = RunLearnAnalysis(problem, o);
//   std::string dir = WriteLearnRun(problem, r);
#pragma once

#include <chrono>
#include <cstdint>
#include <string>
#include <vector>

#include "analysis/problem.h"
#include "analysis/run_record.h"
#include "learn/learners.h"
#include "regions/set_comparison.h"

namespace frdp::analysis {

struct LearnReport {
  std::chrono::steady_clock::time_point start;
  LearnOptions options;
  SuccessorTable table;
  LearnResult result;
  /// The learner's region, 1 in, -1 out (penalty: {F^π > 0} of its greedy policy).
  std::vector<std::int8_t> region;
  std::vector<std::int8_t> policy_region;  // exact RegionLabel of F^π of the greedy policy
  SetComparison region_vs_maximum_fr;
};

/// Runs the learner on a resolved tabular problem; throws UserError on bad input (a
/// non-tabular model, invalid options, an unwritable run directory) before learning.
LearnReport RunLearnAnalysis(const Problem& p, const LearnOptions& options);

/// Writes the run directory of `r` (Q tables, visits, policy, regions, episodes.csv,
/// result.json) and returns its path.
std::string WriteLearnRun(const Problem& p, const LearnReport& r);

}  // namespace frdp::analysis
