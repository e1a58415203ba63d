#include "baselines/discounted_hj.h"

#include <algorithm>
#include <cmath>

#include "baselines/baseline_iteration.h"

namespace frdp {

FrSolution SolveDiscountedHj(const SuccessorTable& t, double gamma, const std::vector<double>& h,
                             const SolverOptions& options) {
  FRDP_THROW_UNLESS(static_cast<std::int64_t>(h.size()) == t.num_nodes(),
                    Str("h has ", h.size(), " entries, expected ", t.num_nodes()));
  double scale = 0;
  for (double v : h) scale = std::max(scale, std::abs(v));
  if (scale == 0) scale = 1;
  std::vector<double> X = TerminalValues(t, -scale, scale);
  for (std::int64_t i = 0; i < t.num_nodes(); ++i)
    if (t.kind(i) != NodeKind::kFree) X[i] = h[i];
  // V_h(x) = (1-γ) h(x) + γ max{h(x), min_u E[V_h(x')]}.
  return baselines::SolveGreedyFixedPoint(
      t, gamma, std::move(X), options, nullptr, [&](const double* Vh, std::int64_t i, int* best) {
        return (1 - gamma) * h[i] + gamma * std::max(h[i], baselines::MinExpectedQ(t, Vh, i, best));
      });
}

}  // namespace frdp
