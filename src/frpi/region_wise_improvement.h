// Region-wise policy improvement (paper Alg. 2, improvement step): the action FRPI's
// improvement, and eq. 8's optimal policy, pick at one node from F and V estimates.
//
//   GreedyChoice c = RegionWiseGreedy(table, gamma, F.data(), V.data(), i, b_F, v_tie, pi[i]);
//   next_policy[i] = c.action;
#pragma once

#include <cstdint>

#include "dynamics/successors.h"

namespace frdp {

/// FRPI's region-wise greedy action at free node i (paper Alg. 2, improvement step), with
/// Q_F(x, u) = E[F(x') | x, u] and Q_V(x, u) = r(x, u) + γ E[V(x') | x, u]:
///   in-region  (F(x) > zero_tol):  argmax Q_V over {u : Q_F(x, u) > zero_tol};
///   out-region (or no such u):     argmax Q_F; among actions within 2·zero_tol of the
///                                  maximum, the largest Q_V (F first, then V).
/// `current` (or -1) is kept when it is admissible and within `v_tie` of the best Q_V, so
/// that evaluation noise below the certified bounds cannot make the policy cycle.
struct GreedyChoice {
  int action = -1;
  double value = 0;  // Q_V of the chosen action
  bool in_region = false;
};
GreedyChoice RegionWiseGreedy(const SuccessorTable& t, double gamma, const double* F,
                              const double* V, std::int64_t i, double zero_tol, double v_tie,
                              int current);

}  // namespace frdp
