// A run directory's record (SPEC §5): the parts of result.json every run has, and the node
// arrays (F.npy, policy.npy, region.npy) in the grid's shape.
#pragma once

#include <cstdint>
#include <filesystem>
#include <nlohmann/json.hpp>
#include <string>
#include <vector>

#include "analysis/problem.h"
#include "dynamics/successors.h"
#include "grid/grid.h"
#include "io/npy.h"
#include "io/run_dir.h"
#include "solve/solver.h"

namespace frdp::analysis {

/// What result.json records of a successor table; a distributed solve (src/distributed/)
/// adds up the summaries of its slabs.
struct TableSummary {
  std::int64_t nodes = 0, goal = 0, violation = 0, free = 0;
  int num_actions = 0, stencil_size = 0;
  bool invariant = false;
  SuccessorStats stats;
};
TableSummary SummarizeTable(const SuccessorTable& t);

/// The parts of result.json every run has: model, params, grid axes, actions, γ, dt,
/// integrator, successor statistics, out-of-box counts.
nlohmann::json DescribeRun(const Problem& p, const TableSummary& t);
nlohmann::json DescribeRun(const Problem& p, const SuccessorTable& t);
/// The solver options and summary as JSON (result.json's "solver").
nlohmann::json DescribeSolve(const SolverOptions& o, const SolveSummary& s);
/// Array shape of node arrays: the grid's node counts in axis order.
std::vector<std::int64_t> NodeShape(const Grid& g);
/// Writes `j` as result.json into the run directory.
void WriteResultJson(const RunDir& dir, const nlohmann::json& j);

/// A tabular model made from arrays (models/array_model.h, the Python package's
/// TabularModel) has no name to be rebuilt from: its arrays go into the run directory
/// (model_offsets.npy, model_next.npy, model_prob.npy, model_reward.npy, model_goal.npy,
/// model_unsafe.npy), listed with the shape under result.json's model.arrays. Does
/// nothing for any other model. Every writer of a run calls it before WriteResultJson.
void WriteModelArrays(const RunDir& dir, const Model& model, nlohmann::json& j);
/// The model of such a run, rebuilt from its arrays (`model` is result.json's "model");
/// throws UserError naming the file that is missing or malformed, or MakeArrayModel's
/// message.
std::unique_ptr<Model> ReadModelArrays(const std::filesystem::path& dir,
                                       const nlohmann::json& model);

/// A node array of a run: `dir/file` must exist, parse, have the grid's shape and hold
/// only finite values; throws UserError naming the file otherwise.
NpyArray ReadNodeArray(const std::filesystem::path& dir, const std::string& file, const Grid& grid);
/// ReadNodeArray of a policy file, every entry an action index (or -1); throws UserError
/// naming the entry that is not an integer.
std::vector<std::int32_t> ReadPolicyArray(const std::filesystem::path& dir, const std::string& file,
                                          const Grid& grid);

}  // namespace frdp::analysis
