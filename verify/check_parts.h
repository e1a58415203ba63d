// The parts of VerifySolution (run_verify.h), one file per kind of check:
//   solution_checks.cpp   checks of any value array with its greedy policy
//   acc_checks.cpp        ACC's exact braking and level-set references (acc_exact.h), and
//                         a sound run's bracket against them
//   simulation_checks.cpp closed-loop simulation and the witnesses of infeasibility
//   sound_checks.cpp      a --semantics sound run's inner and outer regions
//   run_verify.cpp        tabular exact solve, FRPI's region expansion, the driver
#pragma once

#include <chrono>
#include <cstdint>
#include <cstdio>
#include <nlohmann/json.hpp>
#include <string>
#include <vector>

#include "common/progress.h"
#include "verify/acc_exact.h"
#include "verify/run_verify.h"

namespace frdp::verify::parts {

using nlohmann::json;

inline Check Make(std::string name, bool pass, std::string message, json details = json::object()) {
  return {std::move(name), pass ? "pass" : "fail", std::move(message), std::move(details)};
}

inline std::string Tag(const std::string& name, const std::string& tag) {
  return tag.empty() ? name : name + "[" + tag + "]";
}

/// The node's index and coordinates by axis name (null when out of range).
json NodeJson(const Grid& grid, std::int64_t i);

class Timer {
 public:
  explicit Timer(bool on) : on_(on), start_(std::chrono::steady_clock::now()) {}
  double Lap(const char* what) {
    const double s = SecondsSince(start_);
    if (on_) std::fprintf(stderr, "[frdp verify] %s: %.2f s\n", what, s);
    start_ = std::chrono::steady_clock::now();
    return s;
  }

 private:
  bool on_;
  std::chrono::steady_clock::time_point start_;
};

/// The checks that apply to any value array with its greedy policy (run_verify.h's list
/// from terminal_values to forward_invariance); `Fpi_out` receives F^pi when non-null.
void VerifyArray(const VerifyInputs& in, const VerifyOptions& opt, const std::string& tag,
                 Semantics sem, const std::vector<double>& F,
                 const std::vector<std::int32_t>& policy, const json& solver,
                 const std::vector<std::int8_t>* region, bool full, Report& rep, json& summary,
                 std::vector<double>* Fpi_out);

/// ACC's parameters as acc_exact.h takes them, from the model's.
AccParams AccParamsOf(const ParamSet& params);

/// acc_braking, acc_level_sets and, given a simulation, acc_simulation_consistency.
void VerifyAcc(const VerifyInputs& in, const VerifyOptions& opt, const std::vector<double>& F,
               double b_s, const SimulationResult* sim, Report& rep, json& summary);

/// The claimed-FR samples by claimed level (witness_fr_by_level's details["levels"]): per
/// level ℓ of the model's γ^N levels and 0.25, 0.5, 0.75, ascending, the samples with claimed
/// F ≥ ℓ, those confirmed (the policy's trajectory reached the goal, or the witness the search
/// made from it, `ws` holding one per sample the policy did not take there, in order), and
/// those confirmed within N = floor(ln ℓ / ln γ) steps (a claim F ≥ γ^N is one of reaching
/// the goal within N steps), with Wilson 95 % intervals.
json FrClaimsByLevel(const ContinuousModel& model, const ClassResult& fr, const WitnessSearch& ws);

/// simulation_fr, simulation_infeasible, witness_infeasible, witness_fr,
/// witness_fr_by_level, claims_by_cell, simulation_boundary.
SimulationResult VerifySimulation(const VerifyInputs& in, const VerifyOptions& opt,
                                  const std::vector<double>& F, double b_s, Report& rep,
                                  json& summary);

/// A sound run's bracket against ACC's closed form: sound_acc_exact (acc_checks.cpp).
void VerifyAccBracket(const VerifyInputs& in, const VerifyOptions& opt, Report& rep,
                      json& summary);

/// sound_bracket, sound_inner_simulation, sound_outer_witness, sound_outer_steps and, for
/// models declaring the ACC braking reference, sound_acc_exact (in.inner etc. hold the
/// bracket).
void VerifySound(const VerifyInputs& in, const VerifyOptions& opt, Report& rep, json& summary);

}  // namespace frdp::verify::parts
