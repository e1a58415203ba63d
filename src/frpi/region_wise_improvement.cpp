#include "frpi/region_wise_improvement.h"

#include <algorithm>
#include <limits>
#include <vector>

#include "solve/q_value.h"

namespace frdp {

GreedyChoice RegionWiseGreedy(const SuccessorTable& t, double gamma, const double* F,
                              const double* V, std::int64_t i, double zero_tol, double v_tie,
                              int current) {
  const int A = t.num_actions();
  auto qv = [&](int a) {
    return t.reward(i, a) + gamma * QValue(t, V, i, a, Semantics::kExpected);
  };
  // The F-ties tolerance: two estimates within zero_tol of the truth differ by ≤ 2 zero_tol.
  const double f_tie = 2 * zero_tol + 4 * std::numeric_limits<double>::epsilon();
  GreedyChoice c;
  double qf[64];
  std::vector<double> qf_heap;
  double* q = qf;
  if (A > 64) {
    qf_heap.resize(A);
    q = qf_heap.data();
  }
  double qf_max = -std::numeric_limits<double>::infinity();
  for (int a = 0; a < A; ++a) {
    q[a] = QValue(t, F, i, a, Semantics::kExpected);
    qf_max = std::max(qf_max, q[a]);
  }
  c.in_region = F[i] > zero_tol;
  auto admissible = [&](int a) { return c.in_region ? q[a] > zero_tol : q[a] >= qf_max - f_tie; };
  if (c.in_region) {
    bool any = false;
    for (int a = 0; a < A && !any; ++a) any = q[a] > zero_tol;
    if (!any) c.in_region = false;
  }
  double best = -std::numeric_limits<double>::infinity();
  for (int a = 0; a < A; ++a) {
    if (!admissible(a)) continue;
    const double v = qv(a);
    if (v > best) {
      best = v;
      c.action = a;
    }
  }
  c.value = best;
  if (current >= 0 && current < A && current != c.action && admissible(current)) {
    const double v = qv(current);
    if (v >= best - v_tie) {
      c.action = current;
      c.value = v;
    }
  }
  return c;
}

}  // namespace frdp
