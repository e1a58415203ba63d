#include <algorithm>
#include <cmath>

#include "common/error.h"
#include "frpi/fr_region_identification.h"
#include "regions/regions.h"
#include "solve/solver.h"
#include "verify/check_parts.h"

namespace frdp::verify::parts {

json NodeJson(const Grid& grid, std::int64_t i) {
  if (i < 0 || i >= grid.size()) return nullptr;
  std::vector<double> x(grid.dim());
  grid.Point(i, x.data());
  json j = {{"index", i}};
  for (int d = 0; d < grid.dim(); ++d) j[grid.axis(d).name] = x[d];
  return j;
}

// The self-consistency check factorises D^π directly up to this many free nodes.
constexpr std::int64_t kSelfConsistencyDirectMaxFreeNodes = 20000;

// The checks that apply to any value array with its greedy policy.
void VerifyArray(const VerifyInputs& in, const VerifyOptions& opt, const std::string& tag,
                 Semantics sem, const std::vector<double>& F,
                 const std::vector<std::int32_t>& policy, const json& solver,
                 const std::vector<std::int8_t>* region, bool full, Report& rep, json& summary,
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
  json& secs = sum["seconds"];
  secs["residual"] = timer.Lap("residual");

  // bound and intervals
  IntervalResult iv = CertifyIntervals(t, gamma, F, sem, opt.intervals, op_policy);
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
  const bool tabular = in.model->kind() == Model::Kind::kTabular;
  double undecided_volume = 0;  // node volumes (Grid::NodeVolume); cells count 1 if tabular
  {
    std::vector<double> lo(grid.dim(), 1e300), hi(grid.dim(), -1e300), x(grid.dim());
    for (std::int64_t i = 0; i < t.num_nodes(); ++i) {
      if (!(iv.L[i] <= 0 && iv.U[i] > 0)) continue;
      undecided_volume += tabular ? 1.0 : grid.NodeVolume(i);
      grid.Point(i, x.data());
      for (int d = 0; d < grid.dim(); ++d) {
        lo[d] = std::min(lo[d], x[d]);
        hi[d] = std::max(hi[d], x[d]);
      }
    }
    if (iv.undecided > 0 && iv.bracket_verified)
      for (int d = 0; d < grid.dim(); ++d) band[grid.axis(d).name] = {lo[d], hi[d]};
  }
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
       {"undecided_volume", tabular || !grid.uniform() ? undecided_volume
                                                        : iv.undecided * grid.cell_volume()},
       {"undecided_extent", band},
       {"fraction_certified", certified},
       {"tolerance", opt.min_certified}}));
  secs["interval_iteration"] = timer.Lap("interval iteration");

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
  // The bracket's arrays are not read below: free them for the policy checks' arrays.
  std::vector<double>().swap(iv.L);
  std::vector<double>().swap(iv.U);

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
  // the direct sparse LU for the expected semantics on up to
  // kSelfConsistencyDirectMaxFreeNodes free nodes; otherwise the FR operator D^π iterated
  // in parallel blocks). Sure semantics (small tabular models): Jacobi to 1e-13. Larger
  // expected-semantics runs: block Gauss–Seidel on D^π from F (the LU's fill-in
  // on 3-D stencils made it 10x slower there than this, and beyond 200,000 free nodes on
  // 6-D ones it exhausts memory); the tolerance below uses the measured residual r_pi of
  // the result either way, so the start changes the time, not what is certified. The
  // iteration stops at a tenth of F's recomputed residual r (or 1e-13): r_pi then adds at
  // most a tenth to the tolerance (r + 2eps + r_pi + eps)/(1 - gamma), where iterating on to
  // 1e-13 from F's r ~ 1e-9 took 4x the sweeps (732 s of a 208 M-node verify's 1413 s).
  EvaluationOptions eo;
  eo.solver.semantics = sem;
  eo.solver.tol = sem == Semantics::kSure ? 1e-13 : 1e-10;
  eo.solver.method = sem == Semantics::kSure ? Method::kJacobi : Method::kGaussSeidel;
  eo.parallel_blocks = true;
  eo.keep_lu_solution = true;
  std::vector<double> Fpi;
  if (sem == Semantics::kExpected &&
      static_cast<std::int64_t>(t.free_nodes().size()) > kSelfConsistencyDirectMaxFreeNodes) {
    eo.evaluation = Evaluation::kIterative;
    eo.solver.tol = std::max(1e-13, 0.1 * rr.residual_upper);
    eo.solver.max_sweeps = 100000;
    Fpi = F;  // a warm start: the bound below holds from any start
  }
  const bool direct = EvaluatePolicy(FrSystem(t, gamma, policy), eo, Fpi).direct;
  double r_pi;
  {
    std::vector<double> DFpi;
    r_pi = ApplyFrOperator(t, gamma, policy, Fpi, DFpi, sem);
  }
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
  secs["self_consistency"] = timer.Lap("self-consistency (F^pi)");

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

  secs["forward_invariance"] = timer.Lap("forward invariance");

  // F^π is not read below unless the caller keeps it: free it for the contraction pairs.
  if (!Fpi_out) std::vector<double>().swap(Fpi);

  // stencils: every successor a distribution, so that both operators contract
  const StencilCheck sc = CheckStencils(t);
  rep.Add(
      Make(Tag("stencils", tag), sc.bad_index == 0 && sc.bad_weight == 0 && sc.bad_sum == 0,
           Str(sc.pairs, " (free node, action) pairs: ", sc.bad_index,
               " name an index outside the values, ", sc.bad_weight,
               " have a negative or non-finite weight, ", sc.bad_sum,
               " have weights not summing to 1 within 4K eps (max |sum - 1| = ", sc.max_sum_error,
               "); need 0, 0, 0: a distribution per successor makes D* ",
               "and D^pi gamma-contractions in the sup norm"),
           {{"pairs", sc.pairs},
            {"bad_index", sc.bad_index},
            {"bad_weight", sc.bad_weight},
            {"bad_sum", sc.bad_sum},
            {"max_sum_error", sc.max_sum_error},
            {"worst_node", sc.worst_node < 0 ? json(nullptr) : NodeJson(grid, sc.worst_node)}}));
  secs["stencils"] = timer.Lap("stencils");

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
            {"max_excess", cr.max_excess},
            {"bellman_kernel", cr.kernel}}));
  secs["contraction"] = timer.Lap("contraction");

  sum["semantics"] = ToString(sem);
  sum["recomputed_residual"] = rr.residual;
  sum["certified_fraction"] = certified;
  sum["undecided"] = iv.undecided;
  if (Fpi_out) *Fpi_out = std::move(Fpi);
  (void)full;
}

}  // namespace frdp::verify::parts
