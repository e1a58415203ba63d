#include "frpi/frpi.h"

#include <algorithm>
#include <chrono>
#include <cmath>
#include <cstdio>
#include <limits>

#include "common/error.h"
#include "frpi/region_wise_improvement.h"

namespace frdp {

bool FrpiOptions::IsValid(std::string* why) const {
  if (!solver.IsValid(why)) return false;
  if (solver.semantics != Semantics::kExpected) {
    *why = "FRPI uses expected semantics only (V^pi and F^pi are linear systems)";
    return false;
  }
  if (evaluation_sweeps < 0) {
    *why = Str("evaluation_sweeps must be >= 0 (0 = evaluate to the tolerance), got ",
               evaluation_sweeps);
    return false;
  }
  if (evaluation_sweeps > 0 && evaluation == Evaluation::kDirect) {
    *why = "truncated evaluation (evaluation_sweeps > 0) needs iterative evaluation, not direct";
    return false;
  }
  if (max_iterations < 1) {
    *why = Str("max_iterations must be >= 1, got ", max_iterations);
    return false;
  }
  if (!std::isfinite(goal_value) || !std::isfinite(violation_value)) {
    *why = Str("goal and violation values must be finite, got ", goal_value, ", ", violation_value);
    return false;
  }
  return true;
}

EvaluationOptions FrpiOptions::evaluation_options() const {
  EvaluationOptions e;
  e.evaluation = evaluation_sweeps > 0 ? Evaluation::kIterative : evaluation;
  e.solver = solver;
  e.direct_max_free_nodes = direct_max_free_nodes;
  return e;
}

namespace {

std::vector<std::int32_t> InitialPolicy(const SuccessorTable& t, const FrpiOptions& o) {
  if (o.initial_policy.empty()) return std::vector<std::int32_t>(t.num_nodes(), t.num_actions() / 2);
  FRDP_THROW_UNLESS(
      static_cast<std::int64_t>(o.initial_policy.size()) == t.num_nodes(),
      Str("initial policy has ", o.initial_policy.size(), " entries, expected ", t.num_nodes()));
  std::vector<std::int32_t> p = o.initial_policy;
  for (std::int64_t i = 0; i < t.num_nodes(); ++i) {
    if (t.kind(i) != NodeKind::kFree) {
      p[i] = 0;
      continue;
    }
    FRDP_THROW_UNLESS(
        p[i] >= 0 && p[i] < t.num_actions(),
        Str("initial policy action ", p[i], " at node ", i, " is not in [0, ", t.num_actions(), ")"));
  }
  return p;
}

}  // namespace

PolicyEvaluation EvaluatePolicyFrAndValue(const SuccessorTable& t, double gamma,
                                          const std::vector<std::int32_t>& policy,
                                          const FrpiOptions& o) {
  std::string why;
  FRDP_THROW_UNLESS(o.IsValid(&why), "FRPI options: " + why);
  const EvaluationOptions eo = o.evaluation_options();
  PolicyEvaluation e;
  const std::vector<double> r = PolicyReward(t, policy);
  const PolicySystem vsys{&t, gamma, &policy, &r, o.goal_value, o.violation_value};
  e.v_eval = EvaluatePolicy(vsys, eo, e.V);
  e.f_eval = EvaluatePolicy(FrSystem(t, gamma, policy), eo, e.F);
  return e;
}

FrpiResult RunFrpi(const SuccessorTable& t, double gamma, const FrpiOptions& o,
                   Progress& progress) {
  std::string why;
  FRDP_THROW_UNLESS(o.IsValid(&why), "FRPI options: " + why);
  FRDP_THROW_UNLESS(gamma > 0 && gamma < 1, Str("gamma must be in (0, 1), got ", gamma));
  for (std::int64_t s : o.initial_states)
    FRDP_THROW_UNLESS(s >= 0 && s < t.num_nodes(),
                      Str("initial state ", s, " is not a node in [0, ", t.num_nodes(), ")"));
  const auto start = std::chrono::steady_clock::now();
  const EvaluationOptions full = o.evaluation_options();
  const bool truncated = o.evaluation_sweeps > 0;
  // Truncated phase: capped sweeps per evaluation until an evaluation first converges (the
  // policy has then been stable for a while); from there on full evaluation, i.e. exact
  // FRPI, which cannot cycle on evaluation noise (truncated estimates can: near-tied nodes
  // may flip periodically, src/frpi/README.md).
  EvaluationOptions capped = full;
  if (truncated)
    capped.solver.max_sweeps =
        std::min<std::int64_t>(capped.solver.max_sweeps, o.evaluation_sweeps);
  bool truncating = truncated;
  const double target_bound = gamma / (1 - gamma) * o.solver.tol;
  FrpiResult res;
  std::vector<std::int32_t> policy = InitialPolicy(t, o);
  std::vector<double> F, V;  // warm starts across iterations
  std::vector<std::int8_t> labels, prev_labels;
  std::int64_t sweeps = 0, changes = 0;
  const std::int64_t n = t.num_nodes();
  progress.Begin("FRPI", o.max_iterations);
  for (int k = 0; k < o.max_iterations; ++k) {
    const auto it_start = std::chrono::steady_clock::now();
    FrpiIteration it;
    it.iteration = k;
    it.policy_changes = changes;
    // 1. Policy evaluation: V^π = r_π + γ P_π V^π.
    const std::vector<double> r = PolicyReward(t, policy);
    const PolicySystem vsys{&t, gamma, &policy, &r, o.goal_value, o.violation_value};
    const EvaluationOptions& eval_opt = truncating ? capped : full;
    it.v_eval = EvaluatePolicy(vsys, eval_opt, V);
    sweeps += it.v_eval.sweeps;
    // 2. FR region identification: F^π = D^π F^π (Alg. 1).
    std::int64_t f_sweeps = 0;
    SweepObserver observer;
    if (o.region_observer)
      observer = [&](const std::vector<double>& X) { o.region_observer(sweeps + ++f_sweeps, X); };
    it.f_eval = EvaluatePolicy(FrSystem(t, gamma, policy), eval_opt, F, observer);
    sweeps += it.f_eval.sweeps;
    // Truncated evaluations are not certified: their regions and ties use the bound the
    // converged answer will have (the stopping test below waits for convergence).
    const double bF = it.f_eval.termination == Termination::kConverged
                          ? it.f_eval.bound
                          : std::min(it.f_eval.bound, target_bound);
    const double bV = it.v_eval.termination == Termination::kConverged
                          ? it.v_eval.bound
                          : std::min(it.v_eval.bound, target_bound);
    // Region labels at the certified tolerance, and Theorem 5.5's check.
    labels.resize(n);
    for (std::int64_t i = 0; i < n; ++i) {
      const RegionLabel l = Classify(F[i], bF);
      labels[i] = static_cast<std::int8_t>(l);
      it.fr += l == RegionLabel::kFr;
      it.infeasible += l == RegionLabel::kInfeasible;
      it.unreachable += l == RegionLabel::kUnreachable;
    }
    it.feasible = it.fr + it.unreachable;
    if (k > 0) it.change = CompareRegions(prev_labels, labels);
    if (res.history_complete) {
      if (static_cast<std::int64_t>(res.fr_history.size() + n) <= o.history_limit_bytes) {
        res.fr_history.insert(res.fr_history.end(), labels.begin(), labels.end());
      } else {
        res.history_complete = false;
        res.fr_history.clear();
        res.fr_history.shrink_to_fit();
      }
    }
    it.v_initial = std::numeric_limits<double>::quiet_NaN();
    if (!o.initial_states.empty()) {
      double sum = 0;
      for (std::int64_t s : o.initial_states) sum += V[s];
      it.v_initial = sum / static_cast<double>(o.initial_states.size());
    }
    // 3. Region-wise policy improvement. A new action must beat the current one by more
    // than the evaluation uncertainty 2γ b_V (plus rounding), so the iteration terminates.
    std::vector<std::int32_t> next = policy;
    changes = 0;
    for (std::int64_t i : t.free_nodes()) {
      const double v_tie = 2 * gamma * bV + 1e-12 * (1 + std::abs(V[i]));
      const GreedyChoice c =
          RegionWiseGreedy(t, gamma, F.data(), V.data(), i, bF, v_tie, policy[i]);
      if (c.action != policy[i]) {
        next[i] = c.action;
        ++changes;
      }
    }
    ++sweeps;  // the improvement pass
    it.cumulative_sweeps = sweeps;
    it.seconds = SecondsSince(it_start);
    res.trace.push_back(it);
    res.F_bound = bF;
    res.V_bound = bV;
    prev_labels.swap(labels);
    if (progress.enabled()) {
      char detail[96];
      std::snprintf(detail, sizeof detail, "iterations, FR %lld, %lld actions changed",
                    static_cast<long long>(it.fr), static_cast<long long>(changes));
      progress.Update(k + 1, detail);
    }
    if (it.evaluation_converged()) truncating = false;
    if (changes == 0 && (it.evaluation_converged() || !truncated)) {
      res.termination = Termination::kConverged;
      break;
    }
    if (k + 1 == o.max_iterations) break;  // keep the last evaluated policy with its F, V
    if (changes > 0) policy.swap(next);
  }
  progress.End();
  for (std::int64_t i = 0; i < n; ++i)
    if (t.kind(i) != NodeKind::kFree) policy[i] = -1;
  res.policy = std::move(policy);
  res.F = std::move(F);
  res.V = std::move(V);
  res.total_sweeps = sweeps;
  res.seconds = SecondsSince(start);
  return res;
}

}  // namespace frdp
