// frdp frpi: Feasible Reachable Policy Iteration (paper Alg. 2) beside F* (eq. 9), V* (eq. 8)
// and the baselines' certificates, or the evaluation of a user's policy (--evaluate).
// frdp learn: the FrozenLake tabular learners (paper Fig. 5).
#include <chrono>
#include <cmath>
#include <cstdio>
#include <limits>
#include <memory>

#include "cli/commands.h"
#include "cli/problem.h"
#include "common/error.h"
#include "frpi/baselines.h"
#include "frpi/frpi.h"
#include "io/npy.h"
#include "learn/learners.h"

namespace frdp::cli {
namespace {

constexpr double kRegionAgreement = 0.01;  // "within 1%": |A Δ B| / |B| ≤ 0.01

struct FrpiArgs {
  ProblemArgs problem;
  std::string evaluate;  // a policy.npy to evaluate instead of running FRPI
  std::string evaluation = "auto";
  long long direct_max_free_nodes = kDefaultDirectMaxFreeNodes;
  int max_iterations = 1000;
  int evaluation_sweeps = 0;
  int initial_action = -1;
  double goal_value = std::numeric_limits<double>::quiet_NaN();
  double penalty = 0;
  bool sweeps_to_region = false;
};

nlohmann::json ArrayInfo(const std::string& file, const char* dtype,
                         const std::vector<std::int64_t>& shape, const std::string& note) {
  return {{"file", file}, {"dtype", dtype}, {"shape", shape}, {"note", note}};
}

std::vector<std::int8_t> Labels(const std::vector<double>& F, std::int64_t n, double tol) {
  std::vector<std::int8_t> l(n);
  for (std::int64_t i = 0; i < n; ++i) l[i] = static_cast<std::int8_t>(Classify(F[i], tol));
  return l;
}

// Region comparison of a set A (mask) against a reference set B.
nlohmann::json CompareSets(const std::vector<bool>& a, const std::vector<bool>& b) {
  std::int64_t na = 0, nb = 0, both = 0, sym = 0;
  for (std::size_t i = 0; i < a.size(); ++i) {
    na += a[i];
    nb += b[i];
    both += a[i] && b[i];
    sym += a[i] != b[i];
  }
  const std::int64_t uni = na + nb - both;
  return {{"count", na},
          {"reference_count", nb},
          {"symmetric_difference", sym},
          {"iou", uni ? double(both) / double(uni) : 1.0},
          {"outside_reference", na - both}};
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
  for (std::int64_t i = 0; i < t.num_nodes(); ++i) {
    p.grid.Point(i, x.data());
    m.Constraints(x.data(), hi.data());
    h[i] = *std::max_element(hi.begin(), hi.end());
  }
  return h;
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
    tr.push_back(
        {{"iteration", it.iteration},
         {"policy_changes", it.policy_changes},
         {"fr", it.fr},
         {"feasible", it.feasible},
         {"infeasible", it.infeasible},
         {"unreachable", it.unreachable},
         {"v_initial", std::isnan(it.v_initial) ? nlohmann::json() : nlohmann::json(it.v_initial)},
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
               it.v_eval.bound, ",", it.evaluation_converged() ? 1 : 0, ",", it.change.gained,
               ",", it.change.lost, ",", verdict, "\n");
  }
  WriteFileAtomic(dir.Path("trace.json"), tr.dump(2) + "\n");
  WriteFileAtomic(dir.Path("trace.csv"), csv);
}

int RunFrpiCommand(const FrpiArgs& a) {
  const auto start = std::chrono::steady_clock::now();
  Problem p = ResolveProblem(a.problem);
  FRDP_THROW_UNLESS(p.solver.semantics == Semantics::kExpected,
                    "frdp frpi uses expected semantics only (V^pi and F^pi are linear "
                    "systems); drop --semantics sure");
  FRDP_THROW_UNLESS(a.direct_max_free_nodes >= 0,
                    Str("--direct-max-nodes must be >= 0, got ", a.direct_max_free_nodes));
  FRDP_THROW_UNLESS(a.max_iterations >= 1,
                    Str("--max-iterations must be >= 1, got ", a.max_iterations));
  FRDP_THROW_UNLESS(
      a.initial_action >= -1 && a.initial_action < p.model->num_actions(),
      Str("--initial-action must be in [0, ", p.model->num_actions(), "), got ", a.initial_action));
  FRDP_THROW_UNLESS(a.penalty >= 0 && std::isfinite(a.penalty),
                    Str("--penalty must be > 0, got ", a.penalty));
  FRDP_THROW_UNLESS(std::isnan(a.goal_value) || std::isfinite(a.goal_value),
                    Str("--goal-value must be finite, got ", a.goal_value));
  FrpiOptions opt;
  opt.solver = p.solver;
  opt.evaluation = a.sweeps_to_region ? Evaluation::kIterative : ParseEnum<Evaluation>(a.evaluation);
  opt.direct_max_free_nodes = a.direct_max_free_nodes;
  opt.max_iterations = a.max_iterations;
  FRDP_THROW_UNLESS(a.evaluation_sweeps >= 0,
                    Str("--evaluation-sweeps must be >= 0 (0 = to the tolerance), got ",
                        a.evaluation_sweeps));
  FRDP_THROW_UNLESS(a.evaluation_sweeps == 0 || opt.evaluation != Evaluation::kDirect,
                    "--evaluation-sweeps needs iterative evaluation, not --evaluation direct");
  opt.evaluation_sweeps = a.evaluation_sweeps;
  // V convention (frpi/evaluation.h): continuous models pay r = goal_reward on goal states,
  // read as an absorbing goal, V(goal) = goal_reward / (1 - γ); FrozenLake pays +1 on the
  // transition into G (in r(x, u)) and ends there, so its goal value is 0.
  opt.goal_value = !std::isnan(a.goal_value) ? a.goal_value
                   : (p.continuous() && p.model->params().Has("goal_reward"))
                       ? p.model->params().Double("goal_reward") / (1 - p.model->gamma())
                       : 0.0;
  opt.violation_value = 0;
  RunDir::ValidateTarget(p.out);
  std::string why;
  FRDP_THROW_UNLESS(opt.IsValid(&why), "FRPI options: " + why);

  Progress progress(!a.problem.quiet);
  const SuccessorTable t = BuildTable(p, progress);
  const std::int64_t n = t.num_nodes();
  const double gamma = p.model->gamma();
  const double cell = p.tabular() ? 1.0 : p.grid.cell_volume();
  const auto levels = p.model->default_levels();
  const auto shape = NodeShape(p.grid);
  std::vector<std::int32_t> user_policy;
  if (!a.evaluate.empty()) user_policy = ReadPolicy(a.evaluate, p.grid, t);
  if (a.initial_action >= 0) opt.initial_policy.assign(n, a.initial_action);

  // F* (eq. 9) and the maximum FR region, the reference for everything below.
  const FrSolution star = SolveRiskyBellman(t, gamma, p.solver, progress);
  const double bF_star = star.summary.bound;
  const auto star_labels = Labels(star.F, n, bF_star);
  std::vector<bool> star_fr(n), star_feasible(n);
  for (std::int64_t i = 0; i < n; ++i) {
    star_fr[i] = star_labels[i] == 1;
    star_feasible[i] = star_labels[i] >= 0;
  }
  // The initial distribution: FrozenLake's start state S, else uniform over the free
  // nodes of the maximum FR region.
  std::vector<std::int64_t> init;
  if (p.tabular()) init = p.tabular()->initial_states();
  if (init.empty())
    for (std::int64_t i : t.free_nodes())
      if (star_fr[i]) init.push_back(i);
  opt.initial_states = init;

  nlohmann::json j = DescribeRun(p, t);
  j["solver"] = DescribeSolve(p.solver, star.summary);
  j["risky_bellman"] = {{"solver", DescribeSolve(p.solver, star.summary)},
                        {"sets", CountRegions(star.F, n, bF_star, cell, levels).ToJson()}};
  j["value_convention"] = {
      {"goal_value", opt.goal_value},
      {"violation_value", opt.violation_value},
      {"note",
       "V = r + gamma V(x') on free nodes; reaching the goal or a violation ends the "
       "episode and pays goal_value / violation_value once (V = 0 beyond termination)"}};
  j["initial_distribution"] = {
      {"states", static_cast<std::int64_t>(init.size())},
      {"definition", p.tabular() && !p.tabular()->initial_states().empty()
                         ? "the model's start states (FrozenLake S), uniform"
                         : "uniform over the free nodes of the maximum FR region {F* > bound}"}};
  RunDir dir(p.out);
  nlohmann::json arrays;
  auto write_d = [&](const std::string& name, const std::vector<double>& X,
                     const std::string& note) {
    WriteNpy(dir.Path(name + ".npy"), shape, X.data());
    arrays[name] = ArrayInfo(name + ".npy", "float64", shape, note);
  };
  auto write_l = [&](const std::string& name, const std::vector<std::int8_t>& X,
                     const std::string& note) {
    WriteNpy(dir.Path(name + ".npy"), shape, X.data());
    arrays[name] = ArrayInfo(name + ".npy", "int8", shape, note);
  };
  write_d("F_star", star.F, "F* by risky Bellman iteration (eq. 9)");

  if (!a.evaluate.empty()) {
    // Evaluation of a user's policy: F^π and V^π.
    const PolicyEvaluation e = EvaluatePolicyFrAndValue(t, gamma, user_policy, opt);
    std::vector<std::int32_t> pol = user_policy;
    for (std::int64_t i = 0; i < n; ++i)
      if (t.kind(i) != NodeKind::kFree) pol[i] = -1;
    const auto labels = Labels(e.F, n, e.f_eval.bound);
    std::vector<bool> fr(n);
    for (std::int64_t i = 0; i < n; ++i) fr[i] = labels[i] == 1;
    j["command"] = "frpi --evaluate";
    j["evaluated_policy"] = a.evaluate;
    j["evaluation"] = {{"f_bound", e.f_eval.bound},
                       {"v_bound", e.v_eval.bound},
                       {"direct", e.f_eval.direct},
                       {"f_sweeps", e.f_eval.sweeps},
                       {"v_sweeps", e.v_eval.sweeps}};
    j["sets"] = CountRegions(e.F, n, e.f_eval.bound, cell, levels).ToJson();
    j["fr_vs_maximum_fr_region"] = CompareSets(fr, star_fr);
    double vsum = 0;
    for (std::int64_t s : init) vsum += e.V[s];
    j["v_initial"] = init.empty() ? nlohmann::json() : nlohmann::json(vsum / double(init.size()));
    write_d("F", e.F, "F^pi of the evaluated policy (eq. 4)");
    write_d("V", e.V, "V^pi of the evaluated policy");
    WriteNpy(dir.Path("policy.npy"), shape, pol.data());
    arrays["policy"] =
        ArrayInfo("policy.npy", "int32", shape, "the evaluated policy; -1 on terminal nodes");
    write_l("region", labels,
            "1 FR, 0 feasible-unreachable, -1 infeasible (F^pi, certified bound)");
    j["arrays"] = arrays;
    j["timings"] = {{"successors_s", t.stats().seconds}, {"total_s", SecondsSince(start)}};
    WriteResultJson(dir, j);
    dir.Commit();
    std::printf(
        "evaluated %s on %s: FR %lld (maximum FR region %lld), bound %.3g\n", a.evaluate.c_str(),
        p.grid.name().c_str(), static_cast<long long>(j["sets"]["fr"]["count"].get<std::int64_t>()),
        static_cast<long long>(j["fr_vs_maximum_fr_region"]["reference_count"].get<std::int64_t>()),
        e.f_eval.bound);
    std::printf("  wrote %s\n", dir.final_path().c_str());
    return 0;
  }

  // FRPI.
  const FrpiResult r = RunFrpi(t, gamma, opt, progress);
  const FrpiIteration& last = r.trace.back();
  const auto labels = Labels(r.F, n, r.F_bound);
  std::vector<bool> fr(n);
  for (std::int64_t i = 0; i < n; ++i) fr[i] = labels[i] == 1;
  // V* of eq. 8 on {F* > 0}, and the comparisons the paper claims (Theorem 5.6).
  SweepSummary vs;
  const std::vector<double> v_star = SolveFeasibleReachableBellman(
      t, gamma, star.F, bF_star, opt.goal_value, opt.violation_value, p.solver, &vs);
  double dV = 0, dF = 0;
  std::int64_t label_mismatch = 0;
  for (std::int64_t i = 0; i < n; ++i) {
    label_mismatch += labels[i] != star_labels[i];
    if (fr[i] && star_fr[i]) dV = std::max(dV, std::abs(r.V[i] - v_star[i]));
    dF = std::max(dF, std::abs(r.F[i] - star.F[i]));
  }
  std::int64_t shrinks = 0;
  for (const auto& it : r.trace) shrinks += it.change.shrank();
  j["command"] = "frpi";
  j["method"] = "frpi";
  j["frpi"] = {
      {"termination",
       r.termination == Termination::kConverged ? "policy_stable" : "max_iterations"},
      {"iterations", static_cast<std::int64_t>(r.trace.size())},
      {"evaluation", r.trace.front().f_eval.direct ? "direct (UMFPACK)" : "iterative"},
      {"evaluation_sweeps", opt.evaluation_sweeps},
      {"direct_max_free_nodes", opt.direct_max_free_nodes},
      {"total_sweeps", r.total_sweeps},
      {"f_bound", r.F_bound},
      {"v_bound", r.V_bound},
      {"initial_policy", a.initial_action >= 0 ? a.initial_action : t.num_actions() / 2},
      {"v_initial", std::isnan(last.v_initial) ? nlohmann::json() : nlohmann::json(last.v_initial)},
      {"region_shrank_in_iterations", shrinks},
      {"seconds", r.seconds}};
  j["sets"] = CountRegions(r.F, n, r.F_bound, cell, levels).ToJson();
  // Eq. 8's own optimal policy and its F-region: on stochastic grids the part of {F* > 0}
  // that no V*-optimal policy keeps (frpi/evaluation.h, FeasibleReachableBellmanPolicy).
  const std::vector<std::int32_t> pol8 =
      FeasibleReachableBellmanPolicy(t, gamma, star.F, v_star, bF_star);
  const PolicyEvaluation e8 = EvaluatePolicyFrAndValue(
      t, gamma,
      [&] {
        auto pol = pol8;
        for (auto& x : pol) x = std::max(x, 0);
        return pol;
      }(),
      opt);
  std::vector<bool> fr8(n);
  std::int64_t policy_diff = 0;
  for (std::int64_t i = 0; i < n; ++i) fr8[i] = Classify(e8.F[i], e8.f_eval.bound) == RegionLabel::kFr;
  for (std::int64_t i : t.free_nodes()) policy_diff += r.policy[i] != pol8[i];
  j["eq8_policy"] = {
      {"definition",
       "pi_8 = argmax_{u: E F*(x') > bound} r + gamma E V*(x') on {F* > bound} (eq. 8), "
       "F*-greedy elsewhere; its own F-region {F^{pi_8} > 0}"},
      {"fr_region_vs_maximum_fr", CompareSets(fr8, star_fr)},
      {"frpi_fr_region_vs_eq8_fr_region", CompareSets(fr, fr8)},
      {"frpi_policy_differences", policy_diff},
      {"f_bound", e8.f_eval.bound}};
  j["frpi_vs_risky_bellman"] = {
      {"label_mismatches", label_mismatch},
      {"note", "labels of F^pi (bound f_bound) against labels of F* (bound risky_bellman bound)"},
      {"fr_region", CompareSets(fr, star_fr)},
      {"max_abs_F_minus_F_star", dF},
      {"max_abs_V_minus_V_star_on_fr", dV},
      {"v_star_bound", vs.bound},
      {"v_star_sweeps", vs.sweeps}};

  // Baselines on the same table.
  const BaselineSolution G = SolveConstraintDecay(t, gamma, p.solver, nullptr);
  const BaselineSolution Vh = SolveDiscountedHj(t, gamma, ConstraintAtNodes(p, t), p.solver);
  const double penalty = a.penalty > 0 ? a.penalty : DefaultPenalty(t, gamma);
  const BaselineSolution Vp = SolvePenaltyValue(t, gamma, penalty, opt.goal_value, p.solver);
  const std::vector<double> Fp = EvaluatePolicyFrAndValue(
                                     t, gamma,
                                     [&] {
                                       auto pol = Vp.policy;
                                       for (auto& x : pol) x = std::max(x, 0);
                                       return pol;
                                     }(),
                                     opt)
                                     .F;
  std::vector<bool> g_feas(n), h_feas(n), p_fr(n);
  for (std::int64_t i = 0; i < n; ++i) {
    g_feas[i] = G.X[i] <= kFpiRho;
    h_feas[i] = Vh.X[i] <= 0;
    p_fr[i] = Fp[i] > 0;
  }
  auto summ = [](const SweepSummary& s) {
    return nlohmann::json{{"termination", ToString(s.termination)},
                          {"sweeps", s.sweeps},
                          {"residual", s.residual},
                          {"bound", s.bound},
                          {"seconds", s.seconds}};
  };
  j["baselines"] = {{"fpi_constraint_decay",
                     {{"definition",
                       "G = 1 on violation, gamma min_u E G(x'); goal treated as safe (G = 0); "
                       "feasible {G <= rho}"},
                      {"rho", kFpiRho},
                      {"solver", summ(G.summary)},
                      {"feasible_vs_maximum_feasible", CompareSets(g_feas, star_feasible)},
                      {"feasible_vs_maximum_fr", CompareSets(g_feas, star_fr)}}},
                    {"hj_discounted",
                     {{"definition",
                       "V_h = (1-gamma) h + gamma max{h, min_u E V_h(x')}, h = max_i h_i at the "
                       "node (tabular: +1 hole, -1 else); feasible {V_h <= 0}"},
                      {"solver", summ(Vh.summary)},
                      {"feasible_vs_maximum_feasible", CompareSets(h_feas, star_feasible)},
                      {"feasible_vs_maximum_fr", CompareSets(h_feas, star_fr)}}},
                    {"penalty_reward",
                     {{"definition",
                       "V_p = max_u r + gamma E V_p(x'), V_p = -penalty on violation, goal_value "
                       "at the goal; region {F^{pi_p} > 0} of its greedy policy"},
                      {"penalty", penalty},
                      {"solver", summ(Vp.summary)},
                      {"fr_vs_maximum_fr", CompareSets(p_fr, star_fr)}}}};

  // Sweeps until each region estimate stays within 1% of its final region.
  std::string row;
  if (a.sweeps_to_region) {
    RegionTracker frpi_track(fr, kRegionAgreement);
    FrpiOptions o2 = opt;
    o2.region_observer = [&](std::int64_t s, const std::vector<double>& F) {
      frpi_track.Observe(s, [&](std::size_t i) { return F[i] > r.F_bound; });
    };
    Progress quiet(false);
    RunFrpi(t, gamma, o2, quiet);
    RegionTracker fpi_track(g_feas, kRegionAgreement);
    std::int64_t gs = 0;
    SolveConstraintDecay(t, gamma, p.solver, [&](const std::vector<double>& X) {
      fpi_track.Observe(++gs, [&](std::size_t i) { return X[i] <= kFpiRho; });
    });
    j["sweeps_to_region"] = {{"definition",
                              "sweeps after which the region estimate stays within 1% (symmetric "
                              "difference / final size) of its own final region; FRPI counts V "
                              "sweeps, F sweeps and one pass per improvement"},
                             {"method", ToString(p.solver.method)},
                             {"evaluation_sweeps", opt.evaluation_sweeps},
                             {"frpi",
                              {{"sweeps", frpi_track.SweepsToRegion()},
                               {"first_within", frpi_track.first_within},
                               {"total_sweeps", r.total_sweeps},
                               {"final_fr", frpi_track.final_size}}},
                             {"fpi",
                              {{"sweeps", fpi_track.SweepsToRegion()},
                               {"first_within", fpi_track.first_within},
                               {"total_sweeps", G.summary.sweeps},
                               {"final_feasible", fpi_track.final_size}}}};
    row =
        Str("| ", p.model->name(), " | ", p.grid.name(), " | ", n, " | ", ToString(p.solver.method),
            " | ", opt.evaluation_sweeps > 0 ? Str("≤ ", opt.evaluation_sweeps, " sweeps") : "full",
            " | ", frpi_track.SweepsToRegion(), " | ", frpi_track.first_within, " | ",
            r.total_sweeps, " (", r.trace.size(), " it.) | ", fpi_track.SweepsToRegion(), " | ",
            fpi_track.first_within, " | ", G.summary.sweeps, " |");
  }

  write_d("F", r.F, "F^pi of FRPI's final policy (eq. 4)");
  write_d("V", r.V, "V^pi of FRPI's final policy");
  write_d("V_star", v_star, "V* of the feasible reachable Bellman equation (eq. 8)");
  write_d("G", G.X, "FPI's constraint decay function");
  write_d("Vh", Vh.X, "discounted HJ safety value (RCRL/RAC)");
  write_d("Vp", Vp.X, "penalty-reward value");
  WriteNpy(dir.Path("policy.npy"), shape, r.policy.data());
  arrays["policy"] = ArrayInfo("policy.npy", "int32", shape,
                               "FRPI's final action index into 'actions'; -1 on terminal nodes");
  write_l("region", labels, "1 FR, 0 feasible-unreachable, -1 infeasible (F^pi, f_bound)");
  if (r.history_complete) {
    std::vector<std::int64_t> hshape{static_cast<std::int64_t>(r.trace.size())};
    hshape.insert(hshape.end(), shape.begin(), shape.end());
    WriteNpy(dir.Path("fr_history.npy"), hshape, r.fr_history.data());
    arrays["fr_history"] = ArrayInfo("fr_history.npy", "int8", hshape,
                                     "region labels of F^pi_k per iteration k (1/0/-1)");
  } else {
    j["fr_history_omitted"] = "iterations x nodes exceeds 64 MB";
  }
  WriteTrace(dir, r, p.grid);
  arrays["trace"] = {{"json", "trace.json"}, {"csv", "trace.csv"}};
  j["arrays"] = arrays;
  j["timings"] = {{"successors_s", t.stats().seconds},
                  {"risky_bellman_s", star.summary.seconds},
                  {"frpi_s", r.seconds},
                  {"total_s", SecondsSince(start)}};
  WriteResultJson(dir, j);
  dir.Commit();

  std::printf(
      "FRPI on %s/%s: %s after %zu iterations (%lld sweeps), FR %lld, F* FR %lld, "
      "label mismatches %lld\n",
      p.model->name().c_str(), p.grid.name().c_str(),
      r.termination == Termination::kConverged ? "policy stable" : "iteration limit",
      r.trace.size(), static_cast<long long>(r.total_sweeps), static_cast<long long>(last.fr),
      static_cast<long long>(j["risky_bellman"]["sets"]["fr"]["count"].get<std::int64_t>()),
      static_cast<long long>(label_mismatch));
  std::printf("  max|V - V*| on FR %.3g, region shrank in %lld iterations\n", dV,
              static_cast<long long>(shrinks));
  std::printf("  eq. 8's optimal policy: FR %lld of F*'s, differs from FRPI's at %lld nodes\n",
              static_cast<long long>(j["eq8_policy"]["fr_region_vs_maximum_fr"]["count"].get<std::int64_t>()),
              static_cast<long long>(policy_diff));
  if (!row.empty()) std::printf("%s\n", row.c_str());
  std::printf("  wrote %s\n", dir.final_path().c_str());
  return r.termination == Termination::kConverged ? 0 : 3;
}

struct LearnArgs {
  ProblemArgs problem;
  LearnOptions learn;
  std::string learner = "frpi";
  long long seed = 0;
};

int RunLearn(const LearnArgs& a) {
  const auto start = std::chrono::steady_clock::now();
  Problem p = ResolveProblem(a.problem);
  const TabularModel* m = p.tabular();
  FRDP_THROW_UNLESS(
      m, Str("frdp learn needs a tabular model (frozen-lake), got '", p.model->name(), "'"));
  FRDP_THROW_UNLESS(a.seed >= 0, Str("--seed must be >= 0, got ", a.seed));
  LearnOptions o = a.learn;
  o.learner = ParseEnum<Learner>(a.learner);
  o.seed = static_cast<std::uint64_t>(a.seed);
  std::string why;
  FRDP_THROW_UNLESS(o.IsValid(&why), "learner options: " + why);
  FRDP_THROW_UNLESS(o.episodes * o.max_steps < std::numeric_limits<std::int32_t>::max(),
                    Str("--episodes x --max-steps must stay below 2^31 (visit counts are int32)"));
  RunDir::ValidateTarget(p.out);
  const SuccessorTable t = BuildTable(p, *std::make_unique<Progress>(false));
  const LearnResult r = Learn(*m, o);
  const std::int64_t S = t.num_nodes();
  const int A = t.num_actions();
  auto shape = NodeShape(p.grid);
  auto shape_a = shape;
  shape_a.push_back(A);
  // The exact F of the learned greedy policy: what its region really is.
  std::vector<std::int32_t> pol = r.policy;
  for (auto& x : pol) x = std::max(x, 0);
  const std::vector<double> Fpi = EvaluatePolicyDirect(t, m->gamma(), pol);
  FrSolution star = SolveRiskyBellman(t, m->gamma(), p.solver, *std::make_unique<Progress>(false));
  std::vector<std::int8_t> region = r.region, exact(S);
  for (std::int64_t i = 0; i < S; ++i) {
    exact[i] = static_cast<std::int8_t>(Classify(Fpi[i], 1e-12));
    if (o.learner == Learner::kPenalty && t.kind(i) == NodeKind::kFree)
      region[i] = exact[i] == 1 ? 1 : -1;
  }
  std::vector<bool> learned(S), truth(S);
  for (std::int64_t i = 0; i < S; ++i) {
    learned[i] = region[i] == 1;
    truth[i] = star.F[i] > star.summary.bound;
  }
  RunDir dir(p.out);
  nlohmann::json j = DescribeRun(p, t);
  j["command"] = "learn";
  j["learner"] = {{"name", ToString(o.learner)}, {"episodes", o.episodes}, {"seed", o.seed},
                  {"rng", "std::mt19937_64"},    {"alpha", o.alpha},       {"epsilon", o.epsilon},
                  {"max_steps", o.max_steps},    {"penalty", o.penalty},   {"rho", o.rho}};
  j["episodes"] = {{"goal", r.successes}, {"hole", r.failures}, {"timeout", r.timeouts}};
  j["region_vs_maximum_fr_region"] = CompareSets(learned, truth);
  std::vector<double> Q = r.Q;
  WriteNpy(dir.Path("Q.npy"), shape_a, Q.data());
  nlohmann::json arrays;
  arrays["Q"] = ArrayInfo("Q.npy", "float64", shape_a,
                          o.learner == Learner::kFrpi ? "Q_V (value Q)" : "reward Q");
  if (!r.Qc.empty()) {
    const std::string name = o.learner == Learner::kFpi ? "Q_G" : "Q_F";
    WriteNpy(dir.Path(name + ".npy"), shape_a, r.Qc.data());
    arrays[name] = ArrayInfo(
        name + ".npy", "float64", shape_a,
        o.learner == Learner::kFpi ? "constraint decay Q" : "FR Q (risky Bellman target)");
  }
  std::vector<std::int32_t> visits(S * A);
  for (std::int64_t k = 0; k < S * A; ++k) visits[k] = static_cast<std::int32_t>(r.visits[k]);
  WriteNpy(dir.Path("visits.npy"), shape_a, visits.data());
  arrays["visits"] = ArrayInfo("visits.npy", "int32", shape_a, "updates of each (state, action)");
  WriteNpy(dir.Path("policy.npy"), shape, r.policy.data());
  arrays["policy"] =
      ArrayInfo("policy.npy", "int32", shape, "greedy action; -1 on terminal states");
  WriteNpy(dir.Path("region.npy"), shape, region.data());
  arrays["region"] = ArrayInfo("region.npy", "int8", shape,
                               "the learner's region (penalty: {F^pi > 0} of its greedy policy; "
                               "fpi: {min Q_G <= rho}; frpi: {max Q_F > 0}): 1 in, -1 out");
  WriteNpy(dir.Path("policy_region.npy"), shape, exact.data());
  arrays["policy_region"] = ArrayInfo("policy_region.npy", "int8", shape,
                                      "exact labels of F^pi of the greedy policy (1/0/-1)");
  std::string csv = "episode,return\n";
  for (std::size_t k = 0; k < r.episode_return.size(); ++k)
    csv += Str(k, ",", r.episode_return[k], "\n");
  WriteFileAtomic(dir.Path("episodes.csv"), csv);
  j["arrays"] = arrays;
  j["timings"] = {{"total_s", SecondsSince(start)}};
  WriteResultJson(dir, j);
  dir.Commit();
  std::printf(
      "%s learner, %lld episodes, seed %lld: goal %lld, hole %lld, timeout %lld; region %lld "
      "states (maximum FR region %lld)\n",
      ToString(o.learner).c_str(), static_cast<long long>(o.episodes), a.seed,
      static_cast<long long>(r.successes), static_cast<long long>(r.failures),
      static_cast<long long>(r.timeouts),
      static_cast<long long>(j["region_vs_maximum_fr_region"]["count"].get<std::int64_t>()),
      static_cast<long long>(
          j["region_vs_maximum_fr_region"]["reference_count"].get<std::int64_t>()));
  std::printf("  wrote %s\n", dir.final_path().c_str());
  return 0;
}

}  // namespace

void AddFrpiCommands(CLI::App& app, int* exit_code) {
  auto args = std::make_shared<FrpiArgs>();
  CLI::App* cmd = app.add_subcommand(
      "frpi",
      "Feasible Reachable Policy Iteration (Alg. 2) beside F*, V* (eq. 8) and the baselines' "
      "certificates (FPI's G, discounted HJ V_h, penalty value); writes policy.npy, F.npy, "
      "V.npy, V_star.npy, F_star.npy, G.npy, Vh.npy, Vp.npy, region.npy, fr_history.npy, "
      "trace.json, trace.csv, result.json");
  AddProblemOptions(cmd, &args->problem);
  cmd->add_option("--evaluate", args->evaluate,
                  "evaluate this policy (.npy of action indices on the run's grid) instead of "
                  "running FRPI: writes its F^pi and V^pi");
  cmd->add_option("--evaluation", args->evaluation,
                  "how F^pi and V^pi are solved: auto (direct if the free nodes are at most "
                  "--direct-max-nodes), iterative, or direct (UMFPACK)");
  cmd->add_option("--direct-max-nodes", args->direct_max_free_nodes,
                  "auto's limit on free nodes for the direct solve (default 200000)");
  cmd->add_option("--max-iterations", args->max_iterations, "FRPI iteration limit (default 1000)");
  cmd->add_option("--evaluation-sweeps", args->evaluation_sweeps,
                  "truncated evaluation (modified policy iteration): at most K sweeps of V^pi "
                  "and of F^pi per iteration, warm-started; FRPI stops when the policy is "
                  "stable and both evaluations have converged (default 0: evaluate fully)");
  cmd->add_option("--initial-action", args->initial_action,
                  "initial policy: this action everywhere (default: the middle index A/2)");
  cmd->add_option(
      "--goal-value", args->goal_value,
      "V at the goal nodes and goal sink (terminal value); default: goal_reward/(1-gamma) "
      "for continuous models (absorbing goal paying r = goal_reward per step), 0 for "
      "tabular ones (FrozenLake pays +1 on the transition into G)");
  cmd->add_option("--penalty", args->penalty,
                  "violation penalty of the penalty-reward baseline (default max|r|/(1-gamma))");
  cmd->add_flag("--sweeps-to-region", args->sweeps_to_region,
                "also count sweeps until FRPI's and FPI's region estimates stay within 1% of "
                "their final regions (forces iterative evaluation; prints a table row)");
  cmd->footer("Exit codes: 0 policy stable, 2 bad input (nothing written), 3 iteration limit.");
  cmd->callback([args, exit_code]() { *exit_code = RunFrpiCommand(*args); });

  auto largs = std::make_shared<LearnArgs>();
  CLI::App* learn = app.add_subcommand(
      "learn",
      "tabular learners on FrozenLake (paper Fig. 5): Q-learning with a penalty, with FPI's "
      "certificate, or with FRPI's; writes Q.npy, Q_G.npy/Q_F.npy, visits.npy, policy.npy, "
      "region.npy, policy_region.npy, episodes.csv, result.json");
  AddProblemOptions(learn, &largs->problem);
  learn->add_option("--learner", largs->learner, "penalty, fpi or frpi (default frpi)");
  learn->add_option("--episodes", largs->learn.episodes, "episodes (default 10000)");
  learn->add_option("--seed", largs->seed, "seed of the std::mt19937_64 (default 0)");
  learn->add_option("--alpha", largs->learn.alpha, "learning rate in (0, 1] (default 0.1)");
  learn->add_option("--epsilon", largs->learn.epsilon, "exploration probability (default 0.1)");
  learn->add_option("--max-steps", largs->learn.max_steps, "steps per episode (default 500)");
  learn->add_option("--penalty", largs->learn.penalty,
                    "penalty learner: reward -penalty on entering a hole (default 1)");
  learn->add_option("--rho", largs->learn.rho, "fpi learner: feasibility threshold (default 0.05)");
  learn->footer("Exit codes: 0 done, 2 bad input (nothing written).");
  learn->callback([largs, exit_code]() { *exit_code = RunLearn(*largs); });
}

}  // namespace frdp::cli
