#include "analysis/frpi_run.h"

#include <algorithm>
#include <cmath>
#include <limits>

#include "analysis/run_arrays.h"
#include "baselines/constraint_decay.h"
#include "baselines/discounted_hj.h"
#include "baselines/penalty_value.h"
#include "common/error.h"
#include "frpi/feasible_reachable_bellman.h"
#include "io/npy.h"

namespace frdp::analysis {

double DefaultGoalValue(const Problem& p) {
  return (p.continuous() && p.model->params().Has("goal_reward"))
             ? p.model->params().Double("goal_reward") / (1 - p.model->gamma())
             : 0.0;
}

namespace {

std::vector<std::int8_t> Labels(const std::vector<double>& F, std::int64_t n, double tol) {
  std::vector<std::int8_t> l(n);
  for (std::int64_t i = 0; i < n; ++i) l[i] = static_cast<std::int8_t>(Classify(F[i], tol));
  return l;
}

std::vector<bool> FrMask(const std::vector<std::int8_t>& labels) {
  std::vector<bool> fr(labels.size());
  for (std::size_t i = 0; i < labels.size(); ++i) fr[i] = labels[i] == 1;
  return fr;
}

// The policy with terminal nodes' -1 replaced by action 0 (any valid action: terminal
// nodes are not evaluated).
std::vector<std::int32_t> Evaluable(std::vector<std::int32_t> policy) {
  for (auto& a : policy) a = std::max(a, 0);
  return policy;
}

double MeanOver(const std::vector<double>& V, const std::vector<std::int64_t>& states) {
  if (states.empty()) return std::numeric_limits<double>::quiet_NaN();
  double sum = 0;
  for (std::int64_t s : states) sum += V[s];
  return sum / static_cast<double>(states.size());
}

// The policy of a user file: same shape as the grid, an integer dtype, actions in range on
// free nodes (terminal nodes may hold anything, e.g. frdp's -1).
std::vector<std::int32_t> ReadPolicy(const std::string& path, const Grid& grid,
                                     const SuccessorTable& t) {
  const NpyArray a = ReadNpy(path);
  const auto shape = NodeShape(grid);
  auto fmt = [](const std::vector<std::int64_t>& s) {
    std::string r = "(";
    for (std::size_t k = 0; k < s.size(); ++k) r += (k ? ", " : "") + std::to_string(s[k]);
    return r + ")";
  };
  FRDP_THROW_UNLESS(a.shape == shape, Str("policy ", path, " has shape ", fmt(a.shape),
                                          ", expected the run's grid shape ", fmt(shape)));
  const std::string d = a.descr.substr(1);
  FRDP_THROW_UNLESS(
      d == "i1" || d == "i2" || d == "i4" || d == "i8" || d == "u1" || d == "u2" || d == "u4",
      Str("policy ", path, " has dtype '", a.descr,
          "', expected an integer array of action indices (e.g. int32)"));
  std::vector<std::int32_t> p(t.num_nodes(), 0);
  for (std::int64_t i = 0; i < t.num_nodes(); ++i) {
    if (t.kind(i) != NodeKind::kFree) continue;
    const double v = a.data[i];
    FRDP_THROW_UNLESS(v >= 0 && v < t.num_actions(),
                      Str("policy ", path, " has action ", v, " at node ", i,
                          " (a free node); expected 0 .. ", t.num_actions() - 1));
    p[i] = static_cast<std::int32_t>(v);
  }
  return p;
}

// h(x) = max_i h_i(x) at every node (tabular: +1 on holes, -1 elsewhere).
std::vector<double> ConstraintAtNodes(const Problem& p, const SuccessorTable& t) {
  std::vector<double> h(t.num_nodes());
  if (p.tabular()) {
    for (std::int64_t i = 0; i < t.num_nodes(); ++i) h[i] = p.tabular()->Violates(i) ? 1.0 : -1.0;
    return h;
  }
  const ContinuousModel& m = *p.continuous();
  std::vector<double> x(p.grid.dim()), hi(m.num_constraints());
  const std::unique_ptr<ModelWorkspace> ws = m.NewWorkspace();
  for (std::int64_t i = 0; i < t.num_nodes(); ++i) {
    p.grid.Point(i, x.data());
    m.Constraints(x.data(), hi.data(), ws.get());
    h[i] = *std::max_element(hi.begin(), hi.end());
  }
  return h;
}

// FRPI and FPI rerun, counting sweeps until their estimates stay near their final regions.
SweepsToRegion CountSweepsToRegion(const Problem& p, const FrpiReport& r,
                                   const std::vector<bool>& g_feasible) {
  const SuccessorTable& t = r.table;
  const double gamma = p.model->gamma();
  RegionTracker frpi_track(r.fr, kRegionAgreement);
  FrpiOptions o2 = r.options;
  o2.region_observer = [&](std::int64_t s, const std::vector<double>& F) {
    frpi_track.Observe(s, [&](std::size_t i) { return F[i] > r.frpi.F_bound; });
  };
  Progress quiet(false);
  RunFrpi(t, gamma, o2, quiet);
  RegionTracker fpi_track(g_feasible, kRegionAgreement);
  std::int64_t gs = 0;
  SolveConstraintDecay(t, gamma, p.solver, [&](const std::vector<double>& X) {
    fpi_track.Observe(++gs, [&](std::size_t i) { return X[i] <= kFpiRho; });
  });
  SweepsToRegion s;
  s.frpi_sweeps = frpi_track.SweepsToRegion();
  s.frpi_first_within = frpi_track.first_within;
  s.frpi_final_fr = frpi_track.final_size;
  s.fpi_sweeps = fpi_track.SweepsToRegion();
  s.fpi_first_within = fpi_track.first_within;
  s.fpi_final_feasible = fpi_track.final_size;
  const int k = r.options.evaluation_sweeps;
  s.table_row = Str("| ", p.model->name(), " | ", p.grid.name(), " | ", t.num_nodes(), " | ",
                    ToString(p.solver.method), " | ", k > 0 ? Str("≤ ", k, " sweeps") : "full",
                    " | ", s.frpi_sweeps, " | ", s.frpi_first_within, " | ", r.frpi.total_sweeps,
                    " (", r.frpi.trace.size(), " it.) | ", s.fpi_sweeps, " | ", s.fpi_first_within,
                    " | ", r.G.summary.sweeps, " |");
  return s;
}

// F^π and V^π of the user's policy, against the maximum FR region.
EvaluatedPolicy EvaluateUserPolicy(const FrpiReport& r, const std::string& path,
                                   const std::vector<std::int32_t>& policy, double gamma) {
  const SuccessorTable& t = r.table;
  EvaluatedPolicy e;
  e.path = path;
  e.evaluation = EvaluatePolicyFrAndValue(t, gamma, policy, r.options);
  e.policy = policy;
  for (std::int64_t i = 0; i < t.num_nodes(); ++i)
    if (t.kind(i) != NodeKind::kFree) e.policy[i] = -1;
  e.labels = Labels(e.evaluation.F, t.num_nodes(), e.evaluation.f_eval.bound);
  e.fr_vs_maximum_fr = CompareSets(FrMask(e.labels), r.star_fr);
  e.v_initial = MeanOver(e.evaluation.V, r.options.initial_states);
  return e;
}

// FRPI's result against F*, eq. 8's V* and π_8 (Theorem 5.6's claims).
void CompareWithEq8(const Problem& p, FrpiReport& r) {
  const SuccessorTable& t = r.table;
  const std::int64_t n = t.num_nodes();
  const double gamma = p.model->gamma();
  const double bF_star = r.star.summary.bound;
  const FrpiOptions& opt = r.options;
  r.labels = Labels(r.frpi.F, n, r.frpi.F_bound);
  r.fr = FrMask(r.labels);
  // V* of eq. 8 on {F* > 0}.
  r.v_star = SolveFeasibleReachableBellman(t, gamma, r.star.F, bF_star, opt.goal_value,
                                           opt.violation_value, p.solver, &r.v_star_summary);
  for (std::int64_t i = 0; i < n; ++i) {
    r.label_mismatches += r.labels[i] != r.star_labels[i];
    if (r.fr[i] && r.star_fr[i])
      r.max_abs_dV_on_fr = std::max(r.max_abs_dV_on_fr, std::abs(r.frpi.V[i] - r.v_star[i]));
    r.max_abs_dF = std::max(r.max_abs_dF, std::abs(r.frpi.F[i] - r.star.F[i]));
  }
  for (const auto& it : r.frpi.trace) r.region_shrinks += it.change.shrank();
  r.frpi_vs_maximum_fr = CompareSets(r.fr, r.star_fr);
  // Eq. 8's own optimal policy and its F-region: on stochastic grids the part of {F* > 0}
  // that no V*-optimal policy keeps (frpi/feasible_reachable_bellman.h).
  r.pi8 = FeasibleReachableBellmanPolicy(t, gamma, r.star.F, r.v_star, bF_star);
  r.pi8_evaluation = EvaluatePolicyFrAndValue(t, gamma, Evaluable(r.pi8), opt);
  const std::vector<bool> fr8 =
      FrMask(Labels(r.pi8_evaluation.F, n, r.pi8_evaluation.f_eval.bound));
  for (std::int64_t i : t.free_nodes()) r.pi8_policy_differences += r.frpi.policy[i] != r.pi8[i];
  r.pi8_vs_maximum_fr = CompareSets(fr8, r.star_fr);
  r.frpi_vs_pi8 = CompareSets(r.fr, fr8);
}

// The baselines' certificates on the same table, and their regions against F*'s.
std::vector<bool> RunBaselines(const Problem& p, const FrpiRequest& req, FrpiReport& r) {
  const SuccessorTable& t = r.table;
  const std::int64_t n = t.num_nodes();
  const double gamma = p.model->gamma();
  r.G = SolveConstraintDecay(t, gamma, p.solver, nullptr);
  r.Vh = SolveDiscountedHj(t, gamma, ConstraintAtNodes(p, t), p.solver);
  r.penalty = req.penalty.value_or(0) > 0 ? *req.penalty : DefaultPenalty(t, gamma);
  r.Vp = SolvePenaltyValue(t, gamma, r.penalty, r.options.goal_value, p.solver);
  const std::vector<double> Fp =
      EvaluatePolicyFrAndValue(t, gamma, Evaluable(r.Vp.policy), r.options).F;
  std::vector<bool> g_feas(n), h_feas(n), p_fr(n);
  for (std::int64_t i = 0; i < n; ++i) {
    g_feas[i] = r.G.F[i] <= kFpiRho;
    h_feas[i] = r.Vh.F[i] <= 0;
    p_fr[i] = Fp[i] > 0;
  }
  r.g_vs_maximum_feasible = CompareSets(g_feas, r.star_feasible);
  r.g_vs_maximum_fr = CompareSets(g_feas, r.star_fr);
  r.h_vs_maximum_feasible = CompareSets(h_feas, r.star_feasible);
  r.h_vs_maximum_fr = CompareSets(h_feas, r.star_fr);
  r.penalty_fr_vs_maximum_fr = CompareSets(p_fr, r.star_fr);
  return g_feas;
}

}  // namespace

FrpiReport RunFrpiAnalysis(const Problem& p, const FrpiRequest& req, Progress& progress) {
  FrpiReport r;
  r.start = std::chrono::steady_clock::now();
  FrpiOptions& opt = r.options;
  opt = req.frpi;
  opt.solver = p.solver;
  if (req.sweeps_to_region) opt.evaluation = Evaluation::kIterative;
  opt.goal_value = req.goal_value ? *req.goal_value : DefaultGoalValue(p);
  opt.violation_value = 0;
  RunDir::ValidateTarget(p.out);
  std::string why;
  FRDP_THROW_UNLESS(opt.IsValid(&why), "FRPI options: " + why);

  r.table = BuildTable(p, progress);
  const SuccessorTable& t = r.table;
  const std::int64_t n = t.num_nodes();
  const double gamma = p.model->gamma();
  r.initial_action = req.initial_action.value_or(t.num_actions() / 2);
  std::vector<std::int32_t> user_policy;
  if (!req.evaluate.empty()) user_policy = ReadPolicy(req.evaluate, p.grid, t);
  if (req.initial_action) opt.initial_policy.assign(n, *req.initial_action);

  // F* (eq. 9) and the maximum FR region, the reference for everything below.
  r.star = SolveRiskyBellman(t, gamma, p.solver, progress);
  r.star_labels = Labels(r.star.F, n, r.star.summary.bound);
  r.star_fr = FrMask(r.star_labels);
  r.star_feasible.resize(n);
  for (std::int64_t i = 0; i < n; ++i) r.star_feasible[i] = r.star_labels[i] >= 0;
  // The initial distribution.
  std::vector<std::int64_t> init;
  if (p.tabular()) init = p.tabular()->initial_states();
  const bool model_start = !init.empty();
  if (!model_start)
    for (std::int64_t i : t.free_nodes())
      if (r.star_fr[i]) init.push_back(i);
  opt.initial_states = init;
  r.initial_definition = model_start
                             ? "the model's start states (FrozenLake S), uniform"
                             : "uniform over the free nodes of the maximum FR region {F* > bound}";

  if (!req.evaluate.empty()) {
    r.evaluated = EvaluateUserPolicy(r, req.evaluate, user_policy, gamma);
    return r;
  }
  r.frpi = RunFrpi(t, gamma, opt, progress);
  CompareWithEq8(p, r);
  const std::vector<bool> g_feasible = RunBaselines(p, req, r);
  if (req.sweeps_to_region) r.sweeps_to_region = CountSweepsToRegion(p, r, g_feasible);
  return r;
}

}  // namespace frdp::analysis

namespace frdp::analysis {
namespace {

nlohmann::json NullIfNan(double v) { return std::isnan(v) ? nlohmann::json() : nlohmann::json(v); }

nlohmann::json SummaryJson(const SolveSummary& s) {
  return {{"termination", ToString(s.termination)},
          {"sweeps", s.sweeps},
          {"residual", s.residual},
          {"bound", s.bound},
          {"seconds", s.seconds}};
}

void WriteTrace(const RunDir& dir, const FrpiResult& r, const Grid& grid) {
  nlohmann::json tr = nlohmann::json::array();
  std::string csv =
      "iteration,policy_changes,fr,feasible,infeasible,unreachable,v_initial,v_sweeps,f_sweeps,"
      "cumulative_sweeps,f_bound,v_bound,evaluation_converged,gained,lost,region\n";
  std::vector<int> multi(grid.dim());
  for (const FrpiIteration& it : r.trace) {
    const char* verdict = it.iteration == 0    ? "initial"
                          : it.change.shrank() ? "shrank"
                          : it.change.gained   ? "grew"
                                               : "held";
    nlohmann::json lost = nlohmann::json::array();
    for (std::int64_t i : it.change.lost_nodes) {
      grid.Multi(i, multi.data());
      lost.push_back({{"node", i}, {"index", multi}});
    }
    tr.push_back({{"iteration", it.iteration},
                  {"policy_changes", it.policy_changes},
                  {"fr", it.fr},
                  {"feasible", it.feasible},
                  {"infeasible", it.infeasible},
                  {"unreachable", it.unreachable},
                  {"v_initial", NullIfNan(it.v_initial)},
                  {"v_sweeps", it.v_eval.sweeps},
                  {"f_sweeps", it.f_eval.sweeps},
                  {"direct", it.f_eval.direct},
                  {"cumulative_sweeps", it.cumulative_sweeps},
                  {"f_bound", it.f_eval.bound},
                  {"v_bound", it.v_eval.bound},
                  {"evaluation_converged", it.evaluation_converged()},
                  {"region", verdict},
                  {"gained", it.change.gained},
                  {"lost", it.change.lost},
                  {"lost_nodes", lost},
                  {"seconds", it.seconds}});
    csv += Str(it.iteration, ",", it.policy_changes, ",", it.fr, ",", it.feasible, ",",
               it.infeasible, ",", it.unreachable, ",", it.v_initial, ",", it.v_eval.sweeps, ",",
               it.f_eval.sweeps, ",", it.cumulative_sweeps, ",", it.f_eval.bound, ",",
               it.v_eval.bound, ",", it.evaluation_converged() ? 1 : 0, ",", it.change.gained, ",",
               it.change.lost, ",", verdict, "\n");
  }
  WriteFileAtomic(dir.Path("trace.json"), tr.dump(2) + "\n");
  WriteFileAtomic(dir.Path("trace.csv"), csv);
}

// result.json's keys of an --evaluate run, and its arrays.
void DescribeEvaluation(const EvaluatedPolicy& e, const std::vector<std::int64_t>& shape,
                        const RegionReport& sets, RunArrays& arrays, nlohmann::json& j) {
  const PolicyEvaluation& ev = e.evaluation;
  j["command"] = "frpi --evaluate";
  j["evaluated_policy"] = e.path;
  j["evaluation"] = {{"f_bound", ev.f_eval.bound},
                     {"v_bound", ev.v_eval.bound},
                     {"direct", ev.f_eval.direct},
                     {"f_sweeps", ev.f_eval.sweeps},
                     {"v_sweeps", ev.v_eval.sweeps}};
  j["sets"] = sets.ToJson();
  j["fr_vs_maximum_fr_region"] = e.fr_vs_maximum_fr.ToJson();
  j["v_initial"] = NullIfNan(e.v_initial);
  arrays.Write("F", shape, ev.F, "F^pi of the evaluated policy (eq. 4)");
  arrays.Write("V", shape, ev.V, "V^pi of the evaluated policy");
  arrays.Write("policy", shape, e.policy, "the evaluated policy; -1 on terminal nodes");
  arrays.Write("region", shape, e.labels,
               "1 FR, 0 feasible-unreachable, -1 infeasible (F^pi, certified bound)");
}

// result.json's FRPI keys ("frpi", "eq8_policy", "frpi_vs_risky_bellman").
void DescribeFrpi(const FrpiReport& r, nlohmann::json& j) {
  const FrpiResult& f = r.frpi;
  j["command"] = "frpi";
  j["method"] = "frpi";
  j["frpi"] = {{"termination", r.converged() ? "policy_stable" : "max_iterations"},
               {"iterations", static_cast<std::int64_t>(f.trace.size())},
               {"evaluation", f.trace.front().f_eval.direct ? "direct (UMFPACK)" : "iterative"},
               {"evaluation_sweeps", r.options.evaluation_sweeps},
               {"direct_max_free_nodes", r.options.direct_max_free_nodes},
               {"total_sweeps", f.total_sweeps},
               {"f_bound", f.F_bound},
               {"v_bound", f.V_bound},
               {"initial_policy", r.initial_action},
               {"v_initial", NullIfNan(f.trace.back().v_initial)},
               {"region_shrank_in_iterations", r.region_shrinks},
               {"seconds", f.seconds}};
  j["eq8_policy"] = {
      {"definition",
       "pi_8 = argmax_{u: E F*(x') > bound} r + gamma E V*(x') on {F* > bound} (eq. 8), "
       "F*-greedy elsewhere; its own F-region {F^{pi_8} > 0}"},
      {"fr_region_vs_maximum_fr", r.pi8_vs_maximum_fr.ToJson()},
      {"frpi_fr_region_vs_eq8_fr_region", r.frpi_vs_pi8.ToJson()},
      {"frpi_policy_differences", r.pi8_policy_differences},
      {"f_bound", r.pi8_evaluation.f_eval.bound}};
  j["frpi_vs_risky_bellman"] = {
      {"label_mismatches", r.label_mismatches},
      {"note", "labels of F^pi (bound f_bound) against labels of F* (bound risky_bellman bound)"},
      {"fr_region", r.frpi_vs_maximum_fr.ToJson()},
      {"max_abs_F_minus_F_star", r.max_abs_dF},
      {"max_abs_V_minus_V_star_on_fr", r.max_abs_dV_on_fr},
      {"v_star_bound", r.v_star_summary.bound},
      {"v_star_sweeps", r.v_star_summary.sweeps}};
}

// result.json's "baselines" and "sweeps_to_region".
void DescribeBaselines(const Problem& p, const FrpiReport& r, nlohmann::json& j) {
  j["baselines"] = {{"fpi_constraint_decay",
                     {{"definition",
                       "G = 1 on violation, gamma min_u E G(x'); goal treated as safe (G = 0); "
                       "feasible {G <= rho}"},
                      {"rho", kFpiRho},
                      {"solver", SummaryJson(r.G.summary)},
                      {"feasible_vs_maximum_feasible", r.g_vs_maximum_feasible.ToJson()},
                      {"feasible_vs_maximum_fr", r.g_vs_maximum_fr.ToJson()}}},
                    {"hj_discounted",
                     {{"definition",
                       "V_h = (1-gamma) h + gamma max{h, min_u E V_h(x')}, h = max_i h_i at the "
                       "node (tabular: +1 hole, -1 else); feasible {V_h <= 0}"},
                      {"solver", SummaryJson(r.Vh.summary)},
                      {"feasible_vs_maximum_feasible", r.h_vs_maximum_feasible.ToJson()},
                      {"feasible_vs_maximum_fr", r.h_vs_maximum_fr.ToJson()}}},
                    {"penalty_reward",
                     {{"definition",
                       "V_p = max_u r + gamma E V_p(x'), V_p = -penalty on violation, goal_value "
                       "at the goal; region {F^{pi_p} > 0} of its greedy policy"},
                      {"penalty", r.penalty},
                      {"solver", SummaryJson(r.Vp.summary)},
                      {"fr_vs_maximum_fr", r.penalty_fr_vs_maximum_fr.ToJson()}}}};
  if (!r.sweeps_to_region) return;
  const SweepsToRegion& s = *r.sweeps_to_region;
  j["sweeps_to_region"] = {{"definition",
                            "sweeps after which the region estimate stays within 1% (symmetric "
                            "difference / final size) of its own final region; FRPI counts V "
                            "sweeps, F sweeps and one pass per improvement"},
                           {"method", ToString(p.solver.method)},
                           {"evaluation_sweeps", r.options.evaluation_sweeps},
                           {"frpi",
                            {{"sweeps", s.frpi_sweeps},
                             {"first_within", s.frpi_first_within},
                             {"total_sweeps", r.frpi.total_sweeps},
                             {"final_fr", s.frpi_final_fr}}},
                           {"fpi",
                            {{"sweeps", s.fpi_sweeps},
                             {"first_within", s.fpi_first_within},
                             {"total_sweeps", r.G.summary.sweeps},
                             {"final_feasible", s.fpi_final_feasible}}}};
}

}  // namespace

std::string WriteFrpiRun(const Problem& p, const FrpiReport& r) {
  const SuccessorTable& t = r.table;
  const auto shape = NodeShape(p.grid);
  auto sets = [&](const std::vector<double>& F, double bound) {
    return ProblemRegions(p, F, bound);
  };
  nlohmann::json j = DescribeRun(p, t);
  j["solver"] = DescribeSolve(p.solver, r.star.summary);
  j["risky_bellman"] = {{"solver", DescribeSolve(p.solver, r.star.summary)},
                        {"sets", sets(r.star.F, r.star.summary.bound).ToJson()}};
  j["value_convention"] = {
      {"goal_value", r.options.goal_value},
      {"violation_value", r.options.violation_value},
      {"note",
       "V = r + gamma V(x') on free nodes; reaching the goal or a violation ends the "
       "episode and pays goal_value / violation_value once (V = 0 beyond termination)"}};
  j["initial_distribution"] = {
      {"states", static_cast<std::int64_t>(r.options.initial_states.size())},
      {"definition", r.initial_definition}};
  RunDir dir(p.out);
  RunArrays arrays(dir);
  arrays.Write("F_star", shape, r.star.F, "F* by risky Bellman iteration (eq. 9)");
  nlohmann::json timings = {{"successors_s", t.stats().seconds}};
  if (r.evaluated) {
    const EvaluatedPolicy& e = *r.evaluated;
    DescribeEvaluation(e, shape, sets(e.evaluation.F, e.evaluation.f_eval.bound), arrays, j);
  } else {
    DescribeFrpi(r, j);
    j["sets"] = sets(r.frpi.F, r.frpi.F_bound).ToJson();
    DescribeBaselines(p, r, j);
    arrays.Write("F", shape, r.frpi.F, "F^pi of FRPI's final policy (eq. 4)");
    arrays.Write("V", shape, r.frpi.V, "V^pi of FRPI's final policy");
    arrays.Write("V_star", shape, r.v_star,
                 "V* of the feasible reachable Bellman equation (eq. 8)");
    arrays.Write("G", shape, r.G.F, "FPI's constraint decay function");
    arrays.Write("Vh", shape, r.Vh.F, "discounted HJ safety value (RCRL/RAC)");
    arrays.Write("Vp", shape, r.Vp.F, "penalty-reward value");
    arrays.Write("policy", shape, r.frpi.policy,
                 "FRPI's final action index into 'actions'; -1 on terminal nodes");
    arrays.Write("region", shape, r.labels,
                 "1 FR, 0 feasible-unreachable, -1 infeasible (F^pi, f_bound)");
    if (r.frpi.history_complete) {
      std::vector<std::int64_t> hshape{static_cast<std::int64_t>(r.frpi.trace.size())};
      hshape.insert(hshape.end(), shape.begin(), shape.end());
      arrays.Write("fr_history", hshape, r.frpi.fr_history,
                   "region labels of F^pi_k per iteration k (1/0/-1)");
    } else {
      j["fr_history_omitted"] = "iterations x nodes exceeds 64 MB";
    }
    WriteTrace(dir, r.frpi, p.grid);
    arrays.info()["trace"] = {{"json", "trace.json"}, {"csv", "trace.csv"}};
    timings["risky_bellman_s"] = r.star.summary.seconds;
    timings["frpi_s"] = r.frpi.seconds;
  }
  j["arrays"] = arrays.info();
  timings["total_s"] = SecondsSince(r.start);
  j["timings"] = timings;
  WriteModelArrays(dir, *p.model, j);
  WriteResultJson(dir, j);
  dir.Commit();
  return dir.final_path();
}

}  // namespace frdp::analysis
