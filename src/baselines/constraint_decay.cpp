#include "baselines/constraint_decay.h"

#include "baselines/baseline_iteration.h"

namespace frdp {

FrSolution SolveConstraintDecay(const SuccessorTable& t, double gamma, const SolverOptions& options,
                                const SweepObserver& observer) {
  // G(x) = γ min_u E[G(x')].
  return baselines::SolveGreedyFixedPoint(t, gamma, TerminalValues(t, 0.0, 1.0), options, observer,
                                          [&](const double* G, std::int64_t i, int* best) {
                                            return gamma * baselines::MinExpectedQ(t, G, i, best);
                                          });
}

}  // namespace frdp
