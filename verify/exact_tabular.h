// Exact rational solution of F* for small tabular models (GMP mpq_class), expected
// semantics. The model's probabilities and γ are doubles; each is read as the simplest
// rational within 1e-15 relative of it (continued fractions: 1/3 for 0.333…, 99/100 for
// 0.99), which is the number the model meant; the conversion is reported.
//
// Exact policy iteration: start from the given (floating-point) policy; evaluate it
// exactly, F^π = g + c + (1-g)(1+c) γ P_π F^π, by rational Gaussian elimination on the free
// states (I - γ P_π restricted to free states is strictly diagonally dominant, so no
// pivoting is needed); improve greedily with exact comparisons, keeping the current action
// on ties; stop when stable. The final F is F* exactly (policy iteration terminates at an
// optimal policy of a finite MDP).
#pragma once

#include <cstdint>
#include <string>
#include <vector>

#include "dynamics/successors.h"

namespace frdp::verify {

struct ExactResult {
  std::vector<double> F;                // num_nodes + 2: F* rounded to double (sinks last)
  std::vector<std::string> F_text;      // num_nodes exact values "p/q"
  std::vector<std::int32_t> policy;     // an exactly optimal policy (-1 on terminal nodes)
  int iterations = 0;                   // policy evaluations
  std::int64_t initial_not_greedy = 0;  // free states where the start policy was not optimal
  std::string gamma_rational;
  double max_probability_conversion = 0;  // max |p - rational(p)|
  double seconds = 0;
};

/// The rational nearest-simplest to x: the first continued-fraction convergent p/q with
/// |x - p/q| ≤ rel·|x| (or |x| ≤ rel), denominators below 2^53.
std::string SimplestRational(double x, double rel = 1e-15);

/// Exact F* (see above). `start_policy` has num_nodes entries (entries on terminal nodes
/// are ignored; out-of-range ones start at action 0).
ExactResult SolveExact(const SuccessorTable& t, double gamma,
                       const std::vector<std::int32_t>& start_policy, int max_iterations = 1000);

}  // namespace frdp::verify
