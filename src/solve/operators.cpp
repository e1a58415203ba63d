#include "solve/operators.h"

#include <algorithm>
#include <cmath>

#include "common/error.h"

namespace frdp {

double ApplyRiskyBellman(const SuccessorTable& t, double gamma, const std::vector<double>& F,
                         std::vector<double>& out, Semantics sem,
                         std::vector<std::int32_t>* policy) {
  if (policy) policy->assign(t.num_nodes, -1);
  return ApplyOnFreeNodes(t, F, out, [&](const double* X, std::int64_t i) {
    int best = 0;
    const double v = gamma * MaxQ(t, X, i, sem, &best);
    if (policy) (*policy)[i] = best;  // each free node written by one thread
    return v;
  });
}

double ApplyFrOperator(const SuccessorTable& t, double gamma, const std::vector<std::int32_t>& policy,
                       const std::vector<double>& F, std::vector<double>& out, Semantics sem) {
  FRDP_ASSERT(static_cast<std::int64_t>(policy.size()) == t.num_nodes);
  return ApplyOnFreeNodes(t, F, out, [&](const double* X, std::int64_t i) {
    return gamma * QValue(t, X, i, policy[i], sem);
  });
}

}  // namespace frdp
