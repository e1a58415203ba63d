#include "baselines/penalty_value.h"

#include <algorithm>
#include <cmath>
#include <limits>

#include "baselines/baseline_iteration.h"

namespace frdp {

FrSolution SolvePenaltyValue(const SuccessorTable& t, double gamma, double penalty,
                             double goal_value, const SolverOptions& options) {
  FRDP_THROW_UNLESS(penalty > 0 && std::isfinite(penalty),
                    Str("penalty must be a finite number > 0, got ", penalty));
  // V_p(x) = max_u r(x, u) + γ E[V_p(x')].
  return baselines::SolveGreedyFixedPoint(
      t, gamma, TerminalValues(t, goal_value, -penalty), options, nullptr,
      [&](const double* Vp, std::int64_t i, int* best) {
        double q = -std::numeric_limits<double>::infinity();
        for (int a = 0; a < t.num_actions(); ++a) {
          const double qa =
              t.reward(i, a) + gamma * QValue(t, Vp, i, a, Semantics::kExpected);
          if (qa > q) {
            q = qa;
            if (best) *best = a;
          }
        }
        return q;
      });
}

double DefaultPenalty(const SuccessorTable& t, double gamma) {
  double m = 0;
  for (std::int64_t i : t.free_nodes())
    for (int a = 0; a < t.num_actions(); ++a)
      m = std::max(m, std::abs(t.reward(i, a)));
  return m > 0 ? m / (1 - gamma) : 1.0;
}

}  // namespace frdp
