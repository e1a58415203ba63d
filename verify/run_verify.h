// All checks of `frdp verify` on one solution (SPEC §6), as a Report of named checks.
//
//   VerifyInputs in{&model, &grid, &table, result_json, F, policy, region, trace};
//   Report r = VerifySolution(in, VerifyOptions{});
//   r.Failed();   // some check exceeded its tolerance
//
// Checks and tolerances (ε = RoundingEpsilon(K), r_s the run's stored residual, b_s its
// stored bound, r the recomputed residual):
//   terminal_values     F = +1 on goal nodes, -1 on violating nodes, |F| ≤ 1 (exact).
//   residual            r = ‖F - D*F‖∞ on the rebuilt table ≤ γ r_s + 4ε (the stored F is
//                       D*F_prev with ‖F_prev - D*F_prev‖ = r_s, so ‖F - D*F‖ ≤ γ r_s).
//   bound               interval iteration: the certified max |F - F*| ≤ b_s + 8ε/(1-γ).
//   certified_fraction  nodes with a decided sign ≥ min_certified of all nodes.
//   region_labels       stored region.npy equals Classify(F, b_s), and no node labelled FR
//                       (infeasible) is certainly not FR (certainly FR).
//   greedy_policy       Q(x, π(x)) ≥ max_a Q(x, a) - 2ε on every free node.
//   self_consistency    F^π of the stored policy (direct sparse LU up to 20,000 free nodes,
//                       else D^π iterated from F to max(1e-13, r/10)): ‖D^π F^π - F^π‖ small
//                       and ‖F^π - F‖ ≤ (r + 2ε + r_π)/(1-γ) (greedy π: D^π F = D*F).
//   stencils            every stored successor of a free node is a distribution (indices
//                       in the value array, weights finite and ≥ 0 summing to 1 within
//                       4Kε): D* and D^π are then γ-contractions, for every pair at once.
//   contraction         ‖D F1 - D F2‖ ≤ γ‖F1 - F2‖ + 2ε on seeded random pairs, D* and D^π
//                       (D* by the column sweep where the solve's default kernel is it).
//   forward_invariance  Q(x, π(x)) > ε on every node of {F^π > b_s}.
//   region_expansion    FRPI's per-iteration FR counts never decrease (trace.json).
//   simulation_*        continuous models: closed-loop SUNDIALS simulation (simulate.h):
//                       claimed FR reach the goal ≥ min_success (a gate only without the
//                       witness search, else "info": the policy's own rate); claimed
//                       infeasible reach it ≤ 1 - min_success; the boundary band is reported.
//   witness_fr          continuous models, witness search on: claimed-FR samples with a
//                       safe goal-reaching trajectory (the simulation's own, or one the
//                       witness search finds from those the policy did not take to the
//                       goal) ≥ min_success. The FR claim is existential: any replayed
//                       trajectory proves it at that state.
//   witness_fr_by_level info: the same per level ℓ = γ^N (the model's, 0.25, 0.5, 0.75):
//                       samples claimed at F ≥ ℓ, confirmed, and confirmed within N steps.
//   witness_infeasible  continuous models: claimed-infeasible samples with a witness (a
//                       safe goal-reaching trajectory of the sampled-time system: the
//                       simulation's own, or one found by the witness search, witness.h)
//                       ≤ max_witness.
//   claims_by_cell      info: the claimed-FR samples whose grid cell has every corner FR
//                       (the region's interior at the grid's resolution) and those in cells
//                       straddling the boundary, confirmed each (simulation or witness);
//                       the claimed-infeasible ones in cells without an FR corner and in
//                       straddling cells, with a witness each.
//   acc_braking         models declaring ExactReference::kAccBraking (the built-in acc; a
//                       model file declares none): grid FR region vs the discrete-time
//                       braking condition; every disagreeing node within band_cells cells
//                       of the exact boundary.
//   acc_level_sets      the same models: {F ≥ γ^N} vs exact minimum step counts
//                       (acc_exact.h); the grid may not claim N steps where N + slack steps
//                       are impossible.
//   exact_rational      tabular, expected semantics: exact F* (GMP) vs F, ≤ b_s + ε/(1-γ).
// A `--semantics sound` run's bracket (sound/bracket.h; verify/sound_checks.cpp), besides the
// checks above of its interpolated F:
//   sound_bracket       the arrays' invariants: inner ⊆ outer with M ≤ N, an action on every
//                       inner cell outside the goal and none elsewhere, 1 ≤ hold ≤ N, the
//                       cell counts of result.json (exact).
//   sound_inner_simulation  states sampled uniformly in inner cells with N > 0 (a cell by
//                       volume, a uniform point in it; one in the goal is drawn again), closed loop
//                       under the inner controller (the least-N inner cell's inner_policy, held
//                       inner_hold steps) with SUNDIALS, h watched over every step by root finding
//                       and the box at dt/substeps: all must reach the goal within N(start) steps.
//   sound_outer_witness safe states sampled outside the outer region (half uniformly, half
//                       in its cells next to the outer region; cells unsafe at every test
//                       point, centre, corners up to 4-D and 8 seeded, are left out), the witness
//                       search (witness.h, sample semantics, guided by γ^M) from each: a witness,
//                       or a safe start already in the goal, disproves "F ≤ 0"; need none.
//   sound_outer_steps   safe states sampled in outer cells with M ≥ 1, the same search: a
//                       witness shorter than the cell's M (or a start in the goal)
//                       disproves F ≤ γ^M; need none.
//   sound_acc_exact     models declaring kAccBraking: inner ⊆ exact discrete braking set ⊆
//                       outer at the corners, centre and 2 seeded points of every decided
//                       cell, and the exact minimum step count ≤ N at the centre and the
//                       seeded points of inner cells.
#pragma once

#include <cstdint>
#include <nlohmann/json.hpp>
#include <string>
#include <vector>

#include "dynamics/successors.h"
#include "grid/grid.h"
#include "model/model.h"
#include "verify/simulate.h"
#include "verify/verify.h"
#include "verify/witness.h"

namespace frdp::verify {

struct VerifyOptions {
  double min_certified = 0.99;   // fraction of nodes that must get a certain sign
  double min_success = 0.99;     // simulation: claimed FR that must reach the goal
  double band_cells = 3;         // ACC: disagreement allowed within this many cells
  double level_slack_steps = 0;  // ACC level sets: 0 = derived (see acc_checks.cpp)
  int contraction_pairs = 8;
  IntervalOptions intervals;
  bool simulate = true;
  SimulationOptions simulation;
  bool witness = true;        // search witnesses from the claimed-infeasible samples and
                              // from the claimed-FR samples the simulation failed
  double max_witness = 0.05;  // fraction of them that may have one
  WitnessOptions witness_search;
  std::uint64_t seed = 1;
  bool progress = true;
};

/// VerifyInputs::region's entry for a stored label that is no small integer (it matches no
/// RegionLabel, so the region_labels check counts it as a mismatch).
inline constexpr std::int8_t kBadRegionLabel = -128;

struct VerifyInputs {
  const Model* model = nullptr;
  const Grid* grid = nullptr;
  const SuccessorTable* table = nullptr;
  nlohmann::json result;             // the run's result.json
  std::vector<double> F;             // grid.size() values, or + 2 with the sinks (+1, -1) last
  std::vector<std::int32_t> policy;  // grid.size() actions
  std::vector<std::int8_t> region;   // region.npy labels (kBadRegionLabel where a value is not
                                     // a small integer), empty if absent
  std::vector<double> F_secondary;   // tabular: F_sure.npy / F_expected.npy (may be empty)
  std::vector<std::int32_t> policy_secondary;
  nlohmann::json trace;  // trace.json, null if absent
  // A `--semantics sound` run's bracket (analysis/sound_run.h), all empty otherwise:
  // inner.npy, outer.npy, inner_policy.npy, inner_hold.npy.
  std::vector<std::int32_t> inner, outer, inner_policy, inner_hold;
};

/// `f` (grid.size() node values) with the two sinks appended (+1, then -1), as the
/// successor table indexes them.
std::vector<double> WithSinks(const std::vector<double>& f);

/// Runs every applicable check; `summary` receives extra measured numbers for the report.
Report VerifySolution(const VerifyInputs& in, const VerifyOptions& options,
                      nlohmann::json* summary);

}  // namespace frdp::verify
