#include "solve/fr_operator.h"

#include "common/error.h"

namespace frdp {

double ApplyFrOperator(const SuccessorTable& t, double gamma,
                       const std::vector<std::int32_t>& policy, const std::vector<double>& F,
                       std::vector<double>& out, Semantics sem) {
  FRDP_ASSERT(static_cast<std::int64_t>(policy.size()) == t.num_nodes());
  return ApplyOnFreeNodes(t, F, out, [&](const double* X, std::int64_t i) {
    return gamma * QValue(t, X, i, policy[i], sem);
  });
}

}  // namespace frdp
