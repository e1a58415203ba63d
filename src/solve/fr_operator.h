// The FR operator of a policy π (SPEC §1, paper eq. 4). On a free node x (neither goal nor
// violating, so g + c = 0 and (1-g)(1+c) = 1)
//
//   (D^π F)(x) = γ Q(x, π(x))          (Q as in solve/q_value.h);
//
// goal nodes keep F = 1 and violating nodes F = -1 (g + c). D^π is a γ-contraction in the
// sup norm; its fixed point F^π is found by EvaluatePolicy (solve/solver.h, Alg. 1).
#pragma once

#include <cstdint>
#include <vector>

#include "dynamics/successors.h"
#include "solve/q_value.h"

namespace frdp {

/// out = D^π F; returns ‖out - F‖∞. `policy` has num_nodes entries (ignored on terminal nodes).
double ApplyFrOperator(const SuccessorTable& t, double gamma,
                       const std::vector<std::int32_t>& policy, const std::vector<double>& F,
                       std::vector<double>& out, Semantics sem);

}  // namespace frdp
