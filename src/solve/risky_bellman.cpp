#include "solve/risky_bellman.h"

namespace frdp {

double ApplyRiskyBellman(const SuccessorTable& t, double gamma, const std::vector<double>& F,
                         std::vector<double>& out, Semantics sem,
                         std::vector<std::int32_t>* policy) {
  if (policy) policy->assign(t.num_nodes(), -1);
  return ApplyOnFreeNodes(t, F, out, [&](const double* X, std::int64_t i) {
    int best = 0;
    const double v = gamma * MaxQ(t, X, i, sem, &best);
    if (policy) (*policy)[i] = best;  // each free node written by one thread
    return v;
  });
}

}  // namespace frdp
