// A tabular model given as arrays rather than code (the Python bindings' frdp.TabularModel,
// built from Gym's env.unwrapped.P): explicit transitions per (state, action), a goal mask
// and a constraint (unsafe) mask. F* follows SPEC §1 as for any tabular model.
//
//   ArrayModelData d;  d.states = 2;  d.actions = 1;
//   d.offsets = {0, 1, 2};  d.next = {1, 1};  d.prob = {1, 1};  d.reward = {1, 0};
//   d.goal = {0, 1};  d.unsafe = {0, 0};
//   auto m = MakeArrayModel(d);   // F*(0) = γ·1, state 1 is the goal
#pragma once

#include <cstdint>
#include <memory>
#include <string>
#include <vector>

#include "model/model.h"

namespace frdp::models {

struct ArrayModelData {
  std::int64_t states = 0;
  int actions = 0;
  /// Outcomes of pair (s, a) are entries offsets[s·actions + a] .. offsets[s·actions + a + 1]
  /// of next, prob and reward (states·actions + 1 offsets).
  std::vector<std::int64_t> offsets, next;
  std::vector<double> prob, reward;
  std::vector<std::uint8_t> goal, unsafe;  // one flag per state
  std::vector<int> shape;                  // grid shape, product = states; empty: {states}
  double gamma = 0.99;
  std::string name = "tabular";
};

/// Validates the arrays and makes the model; throws UserError naming the first bad entry:
/// sizes, next states in range, probabilities finite and ≥ 0 summing to 1 (within 1e-9) for
/// every pair of a state that is neither goal nor unsafe, γ in (0, 1). Zero-probability
/// outcomes are dropped. Axes: "state" (1-D), "row", "col" (2-D), else s0, s1, ...
std::unique_ptr<Model> MakeArrayModel(ArrayModelData data);

/// The arrays of a model MakeArrayModel made (shape filled in), else null: a run of it
/// stores them so that it can be loaded back (analysis/run_record.h WriteModelArrays).
const ArrayModelData* ArrayDataOf(const Model& model);

}  // namespace frdp::models
