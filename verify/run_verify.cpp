#include "verify/run_verify.h"

#include <algorithm>
#include <chrono>
#include <cmath>
#include <cstdio>
#include <memory>

#include "common/error.h"
#include "common/progress.h"
#include "frpi/fr_region_identification.h"
#include "regions/regions.h"
#include "solve/solver.h"
#include "verify/acc_exact.h"
#include "verify/exact_tabular.h"

namespace frdp::verify {
namespace {

using nlohmann::json;

Check Make(std::string name, bool pass, std::string message, json details = json::object()) {
  return {std::move(name), pass ? "pass" : "fail", std::move(message), std::move(details)};
}

std::string Tag(const std::string& name, const std::string& tag) {
  return tag.empty() ? name : name + "[" + tag + "]";
}

json NodeJson(const Grid& grid, std::int64_t i) {
  if (i < 0 || i >= grid.size()) return nullptr;
  std::vector<double> x(grid.dim());
  grid.Point(i, x.data());
  json j = {{"index", i}};
  for (int d = 0; d < grid.dim(); ++d) j[grid.axis(d).name] = x[d];
  return j;
}

class Timer {
 public:
  explicit Timer(bool on) : on_(on), start_(std::chrono::steady_clock::now()) {}
  double Lap(const char* what) {
    const double s = SecondsSince(start_);
    if (on_) std::fprintf(stderr, "[frdp verify] %s: %.2f s\n", what, s);
    start_ = std::chrono::steady_clock::now();
    return s;
  }

 private:
  bool on_;
  std::chrono::steady_clock::time_point start_;
};

// The checks that apply to any value array with its greedy policy.
void VerifyArray(const VerifyInputs& in, const VerifyOptions& opt, const std::string& tag,
                 Semantics sem, const std::vector<double>& F,
                 const std::vector<std::int32_t>& policy, const json& solver,
                 const std::vector<double>* region, bool full, Report& rep, json& summary,
                 std::vector<double>* Fpi_out) {
  const SuccessorTable& t = *in.table;
  const Grid& grid = *in.grid;
  const double gamma = in.model->gamma();
  const double eps = RoundingEpsilon(t.stencil_size());
  const double r_s = solver.value("residual", 0.0);
  const double b_s = solver.value("bound", 0.0);
  const double one_minus = 1 - gamma;
  json& sum = summary[tag.empty() ? "primary" : tag];
  Timer timer(opt.progress);

  // terminal_values
  // A risky-Bellman run stores F ≈ F*; any other run (e.g. FRPI) stores F ≈ F^π of its
  // stored policy, so the residual and the intervals use D^π there.
  const bool optimal = in.result.value("method", std::string("risky-bellman")) == "risky-bellman";
  const std::vector<std::int32_t>* op_policy = optimal ? nullptr : &policy;
  const ResidualResult rr = RecomputeResidual(t, gamma, F, sem, op_policy);
  rep.Add(Make(Tag("terminal_values", tag), rr.terminal_mismatch == 0 && rr.max_abs <= 1.0,
               Str(rr.terminal_mismatch, " goal/violation nodes differ from +1/-1; max |F| = ",
                   rr.max_abs, " (must be <= 1)"),
               {{"terminal_mismatch", rr.terminal_mismatch}, {"max_abs", rr.max_abs}}));

  // residual
  const double r_tol = gamma * r_s + 4 * eps;
  rep.Add(Make(Tag("residual", tag), rr.residual <= r_tol,
               Str("recomputed ||F - D F||_inf = ", rr.residual, " on the rebuilt table; stored ",
                   "residual ", r_s, " implies <= gamma*r + 4eps = ", r_tol),
               {{"recomputed", rr.residual},
                {"stored", r_s},
                {"tolerance", r_tol},
                {"worst_node", NodeJson(grid, rr.worst_node)},
                {"a_posteriori_bound", rr.bound},
                {"a_posteriori_bound_definition", "||F - F*||_inf <= (r + eps)/(1 - gamma)"}}));
  timer.Lap("residual");

  // bound and intervals
  const IntervalResult iv = CertifyIntervals(t, gamma, F, sem, opt.intervals, op_policy);
  const double b_tol = b_s + 8 * eps / one_minus;
  rep.Add(Make(Tag("bound", tag), iv.bracket_verified && iv.max_deviation <= b_tol,
               Str(iv.bracket_verified ? "" : "initial bracket F +- beta NOT verified; ",
                   "certified max |F - F*| = ", iv.max_deviation, " against the stored bound ", b_s,
                   " (+8eps/(1-gamma): ", b_tol, ")"),
               {{"certified_max_error", iv.max_deviation},
                {"stored_bound", b_s},
                {"tolerance", b_tol},
                {"beta", iv.beta},
                {"bracket_verified", iv.bracket_verified},
                {"bracket_violations", iv.bracket_violations},
                {"sweeps", iv.sweeps},
                {"final_width", iv.max_width},
                {"rounding_eps", eps}}));
  const double n = static_cast<double>(t.num_nodes());
  const double certified = (t.num_nodes() - iv.undecided) / n;
  // The undecided band: its extent along each axis.
  json band = json::object();
  {
    std::vector<double> lo(grid.dim(), 1e300), hi(grid.dim(), -1e300), x(grid.dim());
    for (std::int64_t i = 0; i < t.num_nodes(); ++i) {
      if (!(iv.L[i] <= 0 && iv.U[i] > 0)) continue;
      grid.Point(i, x.data());
      for (int d = 0; d < grid.dim(); ++d) {
        lo[d] = std::min(lo[d], x[d]);
        hi[d] = std::max(hi[d], x[d]);
      }
    }
    if (iv.undecided > 0 && iv.bracket_verified)
      for (int d = 0; d < grid.dim(); ++d) band[grid.axis(d).name] = {lo[d], hi[d]};
  }
  const double cell = in.model->kind() == Model::Kind::kTabular ? 1.0 : grid.cell_volume();
  rep.Add(Make(
      Tag("certified_fraction", tag), certified >= opt.min_certified,
      Str(t.num_nodes() - iv.undecided, " of ", t.num_nodes(), " nodes (", 100 * certified,
          " %) have a certified sign (L > 0: ", iv.certain_fr, " FR; U <= 0: ", iv.certain_not_fr,
          " not FR, ", iv.certain_infeasible, " of them infeasible; undecided ", iv.undecided,
          "); need >= ", 100 * opt.min_certified, " %"),
      {{"certain_fr", iv.certain_fr},
       {"certain_not_fr", iv.certain_not_fr},
       {"certain_infeasible", iv.certain_infeasible},
       {"undecided", iv.undecided},
       {"undecided_volume", iv.undecided * cell},
       {"undecided_extent", band},
       {"fraction_certified", certified},
       {"tolerance", opt.min_certified}}));
  timer.Lap("interval iteration");

  // region_labels
  {
    std::int64_t label_mismatch = 0, contradictions = 0;
    for (std::int64_t i = 0; i < t.num_nodes(); ++i) {
      const RegionLabel l = Classify(F[i], b_s);
      if (region && static_cast<int>((*region)[i]) != static_cast<int>(l)) ++label_mismatch;
      if (iv.bracket_verified && l == RegionLabel::kFr && iv.U[i] <= 0) ++contradictions;
      if (iv.bracket_verified && l == RegionLabel::kInfeasible && iv.L[i] > 0) ++contradictions;
    }
    rep.Add(Make(Tag("region_labels", tag), label_mismatch == 0 && contradictions == 0,
                 Str(region ? Str(label_mismatch, " stored labels differ from Classify(F, bound)")
                            : std::string("no stored labels"),
                     "; ", contradictions, " labels contradict the certified sign"),
                 {{"label_mismatch", label_mismatch}, {"contradictions", contradictions}}));
  }

  // greedy_policy (a risky-Bellman run's policy is greedy for F; FRPI's need not be)
  const GreedyResult gr = CheckGreedy(t, F, policy, sem);
  rep.Add(Make(Tag("greedy_policy", tag), (gr.not_greedy == 0 || !optimal) && gr.bad_index == 0,
               Str(optimal ? "" : "(policy run: greediness reported, not required) ", gr.not_greedy,
                   " free nodes where Q(x, pi(x)) < max_a Q(x, a) - 2eps, ", gr.bad_index,
                   " invalid actions; max gap ", gr.max_gap),
               {{"not_greedy", gr.not_greedy},
                {"bad_index", gr.bad_index},
                {"max_gap", gr.max_gap},
                {"worst_node", NodeJson(grid, gr.worst_node)}}));
  if (gr.bad_index > 0) return;  // the policy checks below need valid actions

  // self_consistency: F^π by a method other than the solver's (frpi/fr_region_identification.h:
  // the direct sparse LU for the expected semantics on up to kDirectSolveMaxFreeNodes free
  // nodes, beyond which the LU's fill-in on 6-D stencils exhausts memory; otherwise
  // FR-operator iteration in parallel blocks). Sure semantics (small tabular models): Jacobi
  // to 1e-13. Large expected-semantics runs: block Gauss–Seidel to 1e-10 (Jacobi would need
  // ~ln(1e-13)/ln(gamma) sweeps); the tolerance below uses the measured residual r_pi of the
  // result either way.
  EvaluationOptions eo;
  eo.solver.semantics = sem;
  eo.solver.tol = sem == Semantics::kSure ? 1e-13 : 1e-10;
  eo.solver.method = sem == Semantics::kSure ? Method::kJacobi : Method::kGaussSeidel;
  eo.parallel_blocks = true;
  eo.keep_lu_solution = true;
  std::vector<double> Fpi;
  const bool direct = EvaluatePolicy(FrSystem(t, gamma, policy), eo, Fpi).direct;
  std::vector<double> DFpi;
  const double r_pi = ApplyFrOperator(t, gamma, policy, Fpi, DFpi, sem);
  double dist = 0, fpi_abs = 0;
  std::int64_t region_diff = 0;
  for (std::int64_t i = 0; i < t.num_nodes(); ++i) {
    dist = std::max(dist, std::abs(Fpi[i] - F[i]));
    fpi_abs = std::max(fpi_abs, std::abs(Fpi[i]));
    region_diff += Classify(Fpi[i], b_s) != Classify(F[i], b_s);
  }
  const double sc_tol = (rr.residual_upper + 2 * eps + r_pi + eps) / one_minus;
  rep.Add(Make(
      Tag("self_consistency", tag), dist <= sc_tol && fpi_abs <= 1 + 1e-12,
      Str("F^pi of the stored policy (", direct ? "direct LU" : "FR-operator iteration",
          ", residual ", r_pi, "): ||F^pi - F||_inf = ", dist,
          " <= (r + 2eps + r_pi)/(1-gamma) = ", sc_tol, "; ", region_diff, " nodes change region"),
      {{"distance", dist},
       {"tolerance", sc_tol},
       {"fpi_residual", r_pi},
       {"max_abs_fpi", fpi_abs},
       {"region_changes", region_diff}}));
  timer.Lap("self-consistency (F^pi)");

  // contraction
  const ContractionResult cr =
      CheckContraction(t, gamma, F, policy, sem, opt.contraction_pairs, opt.seed);
  rep.Add(
      Make(Tag("contraction", tag), cr.max_excess <= 0,
           Str(cr.pairs, " random pairs: max ||DF1 - DF2|| / ||F1 - F2|| = ", cr.max_ratio_bellman,
               " (risky Bellman), ", cr.max_ratio_policy, " (D^pi); gamma = ", gamma,
               "; max excess over gamma*dist + 2eps: ", cr.max_excess),
           {{"pairs", cr.pairs},
            {"max_ratio_bellman", cr.max_ratio_bellman},
            {"max_ratio_policy", cr.max_ratio_policy},
            {"max_excess", cr.max_excess}}));
  timer.Lap("contraction");

  // forward_invariance of {F^π > 0} under π
  const InvarianceResult inv = CheckInvariance(t, Fpi, policy, sem, b_s);
  rep.Add(Make(Tag("forward_invariance", tag), inv.violations == 0,
               Str(inv.violations, " of ", inv.region_nodes,
                   " nodes of {F^pi > bound} have Q(x, pi(x)) <= eps (min Q ", inv.min_q, "); ",
                   inv.support_leaks, " have some successor stencil node outside the region ",
                   "(invariance in expectation, not surely)"),
               {{"region_nodes", inv.region_nodes},
                {"violations", inv.violations},
                {"support_leaks", inv.support_leaks},
                {"min_q", inv.min_q},
                {"worst_node", NodeJson(grid, inv.worst_node)}}));

  sum["semantics"] = ToString(sem);
  sum["recomputed_residual"] = rr.residual;
  sum["certified_fraction"] = certified;
  sum["undecided"] = iv.undecided;
  if (Fpi_out) *Fpi_out = std::move(Fpi);
  (void)full;
}

void VerifyAcc(const VerifyInputs& in, const VerifyOptions& opt, const std::vector<double>& F,
               double b_s, const SimulationResult* sim, Report& rep, json& summary) {
  const Grid& grid = *in.grid;
  const ParamSet& P = in.model->params();
  AccParams p;
  p.u_max = P.Double("u_max");
  p.ds_max = P.Double("ds_max");
  p.dt = P.Double("dt");
  p.goal_ds = P.Double("goal_ds");
  p.goal_dv = P.Double("goal_dv");
  p.num_actions = static_cast<int>(P.Int("num_actions"));
  const double gamma = in.model->gamma();
  const double h_ds = grid.axis(0).spacing(), h_dv = grid.axis(1).spacing();
  const double cell = grid.cell_volume();
  std::int64_t unsafe = 0, conservative = 0, cont_unsafe = 0, cont_conservative = 0,
               outside_band = 0;
  double worst_cells = 0;
  json worst = nullptr;
  std::vector<double> x(2);
  for (std::int64_t i = 0; i < grid.size(); ++i) {
    grid.Point(i, x.data());
    const bool fr = F[i] > b_s;
    const bool exact = AccFeasibleDiscrete(x[0], x[1], p);
    const bool cont = AccFeasibleContinuous(x[0], x[1], p);
    cont_unsafe += fr && !cont;
    cont_conservative += !fr && cont;
    if (fr == exact) continue;
    (fr ? unsafe : conservative)++;
    // Distance to the exact boundary in cells: the braking margin m(x) changes by at most
    // h_ds + |Δv| h_dv / u_max (+ h_dv²/2u) per cell, so |m| / that is a cell count.
    const double margin = std::abs(x[0]) > p.ds_max ? std::abs(x[0]) - p.ds_max
                                                    : std::abs(AccBrakingMargin(x[0], x[1], p));
    const double per_cell = h_ds + std::abs(x[1]) * h_dv / p.u_max + h_dv * h_dv / (2 * p.u_max);
    const double cells = margin / per_cell;
    if (cells > opt.band_cells) ++outside_band;
    if (cells > worst_cells) {
      worst_cells = cells;
      worst = NodeJson(grid, i);
      worst["F"] = F[i];
      worst["cells_from_boundary"] = cells;
    }
  }
  rep.Add(
      Make("acc_braking", outside_band == 0,
           Str("grid FR vs discrete-time braking condition: ", unsafe, " nodes FR but infeasible (",
               unsafe * cell, " m^2/s), ", conservative, " feasible but not FR (",
               conservative * cell, " m^2/s); ", outside_band, " disagreements farther than ",
               opt.band_cells, " cells from the boundary (worst ", worst_cells, " cells)"),
           {{"unsafe_nodes", unsafe},
            {"unsafe_area", unsafe * cell},
            {"conservative_nodes", conservative},
            {"conservative_area", conservative * cell},
            {"disagreement_area", (unsafe + conservative) * cell},
            {"continuous_condition",
             {{"unsafe_nodes", cont_unsafe},
              {"conservative_nodes", cont_conservative},
              {"disagreement_area", (cont_unsafe + cont_conservative) * cell}}},
            {"band_cells", opt.band_cells},
            {"outside_band", outside_band},
            {"worst", worst},
            {"area_unit", "m^2/s"}}));

  // Level sets {F ≥ γ^N} against exact minimum step counts N_min (a lower bound on the true
  // count, since the constraint is ignored along the way): the true F* ≤ γ^{N_min}.
  // Slack: in N steps the grid's interpolation can shift a value by one cell per step in
  // the worst case, but the claim "F ≥ γ^N" with N_min > N + slack is an optimistic error.
  // The default slack is the number of steps the fastest braking needs to cross one cell
  // of Δv plus one cell of Δs: h_dv/(u_max dt) + 1 (derived from the grid and the action bound).
  const double slack =
      opt.level_slack_steps > 0 ? opt.level_slack_steps : std::ceil(h_dv / (p.u_max * p.dt)) + 1;
  json levels = json::array();
  std::int64_t optimistic_total = 0;
  const std::vector<double> lv = in.model->default_levels();
  std::vector<std::int64_t> grid_only(lv.size(), 0), exact_only(lv.size(), 0),
      grid_count(lv.size(), 0), exact_count(lv.size(), 0), optimistic(lv.size(), 0);
  double sum_err = 0, max_fast = 0, max_slow = 0;
  std::int64_t compared = 0;
  const int k_max = 5000;
  for (std::int64_t i = 0; i < grid.size(); ++i) {
    grid.Point(i, x.data());
    const int nmin = AccMinSteps(x[0], x[1], p, k_max);
    if (F[i] > b_s && nmin >= 0 && in.table->kind(i) == NodeKind::kFree) {
      const double ngrid = std::log(F[i]) / std::log(gamma);
      sum_err += ngrid - nmin;
      max_fast = std::max(max_fast, nmin - ngrid);
      max_slow = std::max(max_slow, ngrid - nmin);
      ++compared;
    }
    for (size_t k = 0; k < lv.size(); ++k) {
      const double N = std::log(lv[k]) / std::log(gamma);  // {F ≥ ℓ} = {steps ≤ N}
      const bool g = F[i] >= lv[k];
      const bool e = nmin >= 0 && nmin <= N && AccFeasibleDiscrete(x[0], x[1], p);
      grid_count[k] += g;
      exact_count[k] += e;
      grid_only[k] += g && !e;
      exact_only[k] += e && !g;
      if (g && !(nmin >= 0 && nmin <= N + slack)) ++optimistic[k];
    }
  }
  for (size_t k = 0; k < lv.size(); ++k) {
    optimistic_total += optimistic[k];
    levels.push_back({{"level", lv[k]},
                      {"N", std::log(lv[k]) / std::log(gamma)},
                      {"grid_nodes", grid_count[k]},
                      {"exact_lower_bound_nodes", exact_count[k]},
                      {"grid_only_area", grid_only[k] * cell},
                      {"exact_only_area", exact_only[k] * cell},
                      {"optimistic_beyond_slack", optimistic[k]}});
  }
  rep.Add(
      Make("acc_level_sets", optimistic_total == 0,
           Str("{F >= gamma^N} vs exact minimum steps (integer reachability, constraint-free "
               "lower bound): ",
               optimistic_total, " level-set nodes claim N steps where more than N + ", slack,
               " are needed; grid steps - exact steps: mean ", compared ? sum_err / compared : 0.0,
               ", grid faster by up to ", max_fast, ", slower by up to ", max_slow),
           {{"levels", levels},
            {"slack_steps", slack},
            {"compared_nodes", compared},
            {"mean_step_error", compared ? sum_err / compared : 0.0},
            {"max_grid_faster_steps", max_fast},
            {"max_grid_slower_steps", max_slow}}));
  summary["acc"] = {{"unsafe_area", unsafe * cell}, {"conservative_area", conservative * cell}};

  // The simulation against the exact condition: no action sequence saves a start that
  // violates the discrete-time braking condition, so a simulated success from such a start
  // would be a bug in the simulation (or in the condition).
  if (sim) {
    std::int64_t impossible = 0, successes = 0, infeasible_starts = 0;
    for (const ClassResult* c : {&sim->claimed_fr, &sim->claimed_infeasible, &sim->boundary})
      for (const Trajectory& tr : c->runs) {
        const bool exact = AccFeasibleDiscrete(tr.x0[0], tr.x0[1], p);
        infeasible_starts += !exact;
        if (tr.outcome != Outcome::kGoal) continue;
        ++successes;
        impossible += !exact;
      }
    rep.Add(Make("acc_simulation_consistency", impossible == 0,
                 Str(impossible, " of ", successes,
                     " simulated successes start outside the exact discrete-time feasible set (",
                     infeasible_starts, " simulated starts are outside it)"),
                 {{"impossible_successes", impossible},
                  {"successes", successes},
                  {"exactly_infeasible_starts", infeasible_starts}}));
  }
}

// A claimed-infeasible sample is disproved by a safe goal-reaching trajectory: the
// closed-loop simulation's own, or one the witness search finds from the rest.
void VerifyWitnesses(const ContinuousModel& model, const Grid& grid, const std::vector<double>& F,
                     const ClassResult& inf, const VerifyOptions& opt,
                     const std::vector<std::string>& names, Report& rep, json& summary) {
  std::vector<std::vector<double>> starts;
  for (const Trajectory& t : inf.runs)
    if (t.outcome != Outcome::kGoal) starts.push_back(t.x0);
  WitnessOptions wo = opt.witness_search;
  wo.seed = opt.seed;
  wo.integrator = opt.simulation.integrator;
  const WitnessSearch ws = SearchWitnesses(model, grid, F, starts, wo);
  const std::int64_t n = static_cast<std::int64_t>(inf.runs.size());
  const std::int64_t with = inf.reached + ws.found;
  const Interval ci = WilsonInterval(with, n);
  const double fraction = n ? double(with) / double(n) : 0;
  json d = ws.ToJson(names, opt.simulation.worst);
  d["samples"] = n;
  d["by_simulation"] = inf.reached;
  d["by_search"] = ws.found;
  d["fraction_with_witness"] = fraction;
  d["wilson95"] = {ci.lo, ci.hi};
  d["tolerance"] = opt.max_witness;
  d["beam"] = wo.beam;
  d["horizon_steps"] = wo.horizon;
  d["budget_integrations"] = wo.budget;
  rep.Add(
      Make("witness_infeasible", n > 0 && fraction <= opt.max_witness,
           Str(with, " of ", n, " claimed-infeasible samples (", 100 * fraction,
               " %, Wilson 95 % [", 100 * ci.lo, ", ", 100 * ci.hi,
               "]) have a witness: a safe trajectory to the goal (", inf.reached,
               " from the simulation, ", ws.found, " found by the witness search, beam ", wo.beam,
               ", ", wo.budget, " integrations per sample); need <= ", 100 * opt.max_witness, " %"),
           d));
  summary["witness"] = {{"infeasible_fraction", fraction}, {"seconds", ws.seconds}};
}

SimulationResult VerifySimulation(const VerifyInputs& in, const VerifyOptions& opt,
                                  const std::vector<double>& F, double b_s, Report& rep,
                                  json& summary) {
  const auto* cm = dynamic_cast<const ContinuousModel*>(in.model);
  SimulationOptions so = opt.simulation;
  so.seed = opt.seed;
  const SimulationResult s = SimulateClosedLoop(*cm, *in.grid, F, in.policy, b_s, so);
  std::vector<std::string> names;
  for (const Axis& a : in.grid->axes()) names.push_back(a.name);
  const auto& fr = s.claimed_fr;
  const auto& inf = s.claimed_infeasible;
  json common = {
      {"policy", ToString(s.policy)},
      {"integrations", s.integrations},
      {"seconds", s.seconds},
      {"seed", opt.seed},
      {"constraint_semantics", "g and c at the sample times k*dt (as the grid problem)"}};
  json d1 = fr.ToJson(names, so.worst, true);
  d1.update(common);
  d1["tolerance"] = opt.min_success;
  rep.Add(Make("simulation_fr", !fr.runs.empty() && fr.fraction() >= opt.min_success,
               Str(fr.reached, " of ", fr.runs.size(), " claimed-FR samples (", 100 * fr.fraction(),
                   " %, Wilson 95 % [", 100 * fr.ci.lo, ", ", 100 * fr.ci.hi, "]) reach the goal ",
                   "without violation within ", fr.horizon, " steps (", ToString(s.policy),
                   " policy); ", fr.violated, " violate, ", fr.left_box, " leave the box, ",
                   fr.timed_out, " time out; need >= ", 100 * opt.min_success, " %"),
               d1));
  json d2 = inf.ToJson(names, so.worst, false);
  d2.update(common);
  d2["tolerance"] = 1 - opt.min_success;
  rep.Add(
      Make("simulation_infeasible", !inf.runs.empty() && inf.fraction() <= 1 - opt.min_success,
           Str(inf.reached, " of ", inf.runs.size(), " claimed-infeasible samples (",
               100 * inf.fraction(), " %, Wilson 95 % [", 100 * inf.ci.lo, ", ", 100 * inf.ci.hi,
               "]) nevertheless reach the goal; need <= ", 100 * (1 - opt.min_success), " %"),
           d2));
  if (opt.witness) VerifyWitnesses(*cm, *in.grid, F, inf, opt, names, rep, summary);
  json d3 = s.boundary.ToJson(names, so.worst, true);
  std::int64_t agree = 0, pos = 0, pos_ok = 0;
  for (const Trajectory& t : s.boundary.runs) {
    const bool claim = t.claimed_F > b_s;
    const bool ok = t.outcome == Outcome::kGoal;
    agree += claim == ok;
    pos += claim;
    pos_ok += claim && ok;
  }
  d3["claim_agrees"] = agree;
  d3["claimed_fr"] = pos;
  d3["claimed_fr_reached"] = pos_ok;
  rep.Add({"simulation_boundary", "info",
           Str(s.boundary.runs.size(),
               " samples in cells straddling the FR boundary: ", s.boundary.reached,
               " reach the goal; the sign of the interpolated F agrees with the outcome for ",
               agree, " (", pos_ok, " of ", pos, " claimed FR reach it)"),
           d3});
  summary["simulation"] = {{"fr_fraction", fr.fraction()},
                           {"fr_wilson95", {fr.ci.lo, fr.ci.hi}},
                           {"seconds", s.seconds}};
  return s;
}

void VerifyExact(const VerifyInputs& in, const VerifyOptions& opt, const std::vector<double>& F,
                 const std::vector<double>& Fpi, double b_s, Report& rep, json& summary) {
  (void)opt;
  const SuccessorTable& t = *in.table;
  const double gamma = in.model->gamma();
  const ExactResult ex = SolveExact(t, gamma, in.policy);
  double diff = 0, diff_pi = 0;
  std::int64_t worst = -1;
  for (std::int64_t i = 0; i < t.num_nodes(); ++i) {
    const double d = std::abs(F[i] - ex.F[i]);
    if (d > diff) {
      diff = d;
      worst = i;
    }
    diff_pi = std::max(diff_pi, std::abs(Fpi[i] - ex.F[i]));
  }
  // Converting the exact value to double rounds by ≤ u, and the model's probabilities were
  // converted to rationals within max_probability_conversion each (K of them per row).
  const double tol =
      b_s + (RoundingEpsilon(t.stencil_size()) + t.stencil_size() * ex.max_probability_conversion) /
                (1 - gamma);
  json sample = json::object();
  for (std::int64_t i = 0; i < std::min<std::int64_t>(t.num_nodes(), 5); ++i)
    sample[std::to_string(i)] = ex.F_text[i];
  rep.Add(Make(
      "exact_rational", diff <= tol,
      Str("exact F* (GMP rationals, gamma = ", ex.gamma_rational,
          ", exact policy iteration: ", ex.iterations, " evaluations, start policy non-optimal at ",
          ex.initial_not_greedy, " states): max |F - F*| = ", diff, " <= bound + eps = ", tol,
          "; the float policy's F^pi (direct LU) is within ", diff_pi, " of F*"),
      {{"max_abs_difference", diff},
       {"tolerance", tol},
       {"worst_state", worst},
       {"fpi_direct_difference", diff_pi},
       {"initial_policy_not_optimal", ex.initial_not_greedy},
       {"evaluations", ex.iterations},
       {"gamma_rational", ex.gamma_rational},
       {"max_probability_conversion", ex.max_probability_conversion},
       {"exact_values_first_states", sample},
       {"seconds", ex.seconds}}));
  summary["exact_rational"] = {{"max_abs_difference", diff}, {"fpi_direct_difference", diff_pi}};
}

void VerifyExpansion(const VerifyInputs& in, Report& rep) {
  if (in.trace.is_null() || !in.trace.contains("iterations")) {
    rep.Add({"region_expansion", "not_applicable",
             "no trace.json with 'iterations' in the run (not an `frdp frpi` run)",
             json::object()});
    return;
  }
  std::vector<std::int64_t> counts;
  std::string key;
  for (const json& it : in.trace.at("iterations")) {
    // Accept the FR count as fr_count, fr (number or {count}), or sets.fr.count.
    std::int64_t c = -1;
    if (it.contains("fr_count") && it["fr_count"].is_number()) {
      c = it["fr_count"].get<std::int64_t>();
      key = "fr_count";
    } else if (it.contains("fr") && it["fr"].is_number()) {
      c = it["fr"].get<std::int64_t>();
      key = "fr";
    } else if (it.contains("fr") && it["fr"].is_object() && it["fr"].contains("count")) {
      c = it["fr"]["count"].get<std::int64_t>();
      key = "fr.count";
    } else if (it.contains("sets") && it["sets"].contains("fr")) {
      c = it["sets"]["fr"]["count"].get<std::int64_t>();
      key = "sets.fr.count";
    }
    FRDP_THROW_UNLESS(c >= 0,
                      "trace.json: an 'iterations' entry has no FR count (fr_count, fr "
                      "or sets.fr.count)");
    counts.push_back(c);
  }
  std::int64_t shrinks = 0;
  for (size_t k = 1; k < counts.size(); ++k) shrinks += counts[k] < counts[k - 1];
  rep.Add(Make("region_expansion", shrinks == 0,
               Str("FRPI FR region sizes per iteration (", key, "): ", shrinks,
                   " iterations shrank it (Theorem 5.5: never)"),
               {{"counts", counts}, {"shrinks", shrinks}}));
}

}  // namespace

Report VerifySolution(const VerifyInputs& in, const VerifyOptions& opt, json* summary) {
  FRDP_ASSERT(in.model && in.grid && in.table);
  const SuccessorTable& t = *in.table;
  FRDP_THROW_UNLESS(static_cast<std::int64_t>(in.F.size()) == t.num_nodes(),
                    Str("F has ", in.F.size(), " values, the grid ", t.num_nodes(), " nodes"));
  FRDP_THROW_UNLESS(
      static_cast<std::int64_t>(in.policy.size()) == t.num_nodes(),
      Str("policy has ", in.policy.size(), " values, the grid ", t.num_nodes(), " nodes"));
  Report rep;
  json sum = json::object();
  auto with_sinks = [&](const std::vector<double>& f) {
    std::vector<double> v = f;
    v.push_back(1.0);
    v.push_back(-1.0);
    return v;
  };
  const json& solver = in.result.at("solver");
  const Semantics sem = ParseEnum<Semantics>(solver.at("semantics").get<std::string>());
  const std::vector<double> F = with_sinks(in.F);
  std::vector<double> Fpi;
  VerifyArray(in, opt, "", sem, F, in.policy, solver, in.region.empty() ? nullptr : &in.region,
              true, rep, sum, &Fpi);
  const double b_s = solver.value("bound", 0.0);
  if (!in.F_secondary.empty()) {
    const Semantics other = sem == Semantics::kSure ? Semantics::kExpected : Semantics::kSure;
    const std::string key = "semantics_" + ToString(other);
    FRDP_THROW_UNLESS(in.result.contains(key), "result.json has no '" + key + "' section");
    VerifyArray(in, opt, ToString(other), other, with_sinks(in.F_secondary), in.policy_secondary,
                in.result.at(key).at("solver"), nullptr, false, rep, sum, nullptr);
  }
  VerifyExpansion(in, rep);
  std::unique_ptr<SimulationResult> sim;
  if (in.model->kind() == Model::Kind::kContinuous) {
    if (opt.simulate) {
      sim = std::make_unique<SimulationResult>(VerifySimulation(in, opt, F, b_s, rep, sum));
    } else {
      rep.Add({"simulation_fr", "not_applicable", "simulation disabled (--no-simulate)",
               json::object()});
    }
  } else {
    rep.Add({"simulation_fr", "not_applicable", "tabular model: no continuous-time dynamics",
             json::object()});
  }
  // Closed-form checks belong to the model's type: a model file named "acc" declares none.
  const auto* cont = dynamic_cast<const ContinuousModel*>(in.model);
  if (cont && cont->exact_reference() == ExactReference::kAccBraking)
    VerifyAcc(in, opt, F, b_s, sim.get(), rep, sum);
  if (in.model->kind() == Model::Kind::kTabular) {
    if (sem == Semantics::kExpected && !Fpi.empty()) {
      VerifyExact(in, opt, F, Fpi, b_s, rep, sum);
    } else {
      rep.Add({"exact_rational", "not_applicable",
               "exact rational solve covers the expected semantics only", json::object()});
    }
  }
  if (summary) *summary = std::move(sum);
  return rep;
}

}  // namespace frdp::verify
