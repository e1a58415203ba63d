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

void GreedyRiskyPolicy(const SuccessorTable& t, const std::vector<double>& F, Semantics sem,
                       std::vector<std::int32_t>& policy) {
  policy.assign(t.num_nodes(), -1);
  const FreeNodes& free = t.free_nodes();
#pragma omp parallel for schedule(static)
  for (std::int64_t w = 0; w < free.words(); ++w)
    free.ForEachInWord(w, [&](std::int64_t i) {
      int best = 0;
      MaxQ(t, F.data(), i, sem, &best);
      policy[i] = best;
    });
}

}  // namespace frdp
