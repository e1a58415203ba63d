#include <algorithm>
#include <cmath>
#include <cstdio>

#include "common/error.h"
#include "verify/check_parts.h"

namespace frdp::verify::parts {

namespace {

// The samples of a class with a safe goal-reaching trajectory: the closed-loop simulation's
// own, or one the witness search finds from the samples the simulation did not take to the
// goal. Such a trajectory disproves a claim "not FR" and confirms a claim "FR" (that some
// policy reaches the goal, not that frdp's one-step lookahead does).
struct WithWitness {
  WitnessOptions wo;
  WitnessSearch ws;
  std::int64_t samples = 0, with = 0;
  Interval ci{0, 1};
  double fraction = 0;
  json details;
};

WithWitness SearchFromFailures(const ContinuousModel& model, const Grid& grid,
                               const std::vector<double>& F, const ClassResult& cls,
                               const VerifyOptions& opt, const std::vector<std::string>& names,
                               double tolerance) {
  std::vector<std::vector<double>> starts;
  for (const Trajectory& t : cls.runs)
    if (t.outcome != Outcome::kGoal) starts.push_back(t.x0);
  WithWitness r;
  r.wo = opt.witness_search;
  r.wo.seed = opt.seed;
  r.wo.integrator = opt.simulation.integrator;
  r.ws = SearchWitnesses(model, grid, F, starts, r.wo);
  r.samples = static_cast<std::int64_t>(cls.runs.size());
  r.with = cls.reached + r.ws.found;
  r.ci = WilsonInterval(r.with, r.samples);
  r.fraction = r.samples ? double(r.with) / double(r.samples) : 0;
  json& d = r.details = r.ws.ToJson(names, opt.simulation.worst);
  d["samples"] = r.samples;
  d["by_simulation"] = cls.reached;
  d["by_search"] = r.ws.found;
  d["without_witness"] = r.samples - r.with;
  d["fraction_with_witness"] = r.fraction;
  d["wilson95"] = {r.ci.lo, r.ci.hi};
  d["tolerance"] = tolerance;
  r.wo.Describe(d);
  return r;
}

// Per sample of `cls`, the steps of its safe goal-reaching trajectory, -1 where it has none:
// the simulation's, or (given `ws`) the witness the search made from it. The search ran from
// the samples the simulation did not take to the goal, in their order.
std::vector<int> StepsToGoal(const ClassResult& cls, const WitnessSearch* ws) {
  std::vector<int> steps(cls.runs.size(), -1);
  std::size_t k = 0;
  for (std::size_t i = 0; i < cls.runs.size(); ++i) {
    const Trajectory& t = cls.runs[i];
    if (t.outcome == Outcome::kGoal) {
      steps[i] = t.steps;
    } else if (ws && k < ws->witnesses.size()) {
      const Witness& w = ws->witnesses[k++];
      if (w.found) steps[i] = static_cast<int>(w.actions.size());
    }
  }
  return steps;
}

// claims_by_cell (info): the claimed-FR samples split by whether their grid cell is wholly
// FR (the region's interior at the grid's resolution) or straddles the boundary, and the
// claimed-infeasible ones by whether their cell has no FR corner, each with the share that
// has a safe trajectory to the goal (confirmed / a witness).
Check ClaimsByCell(const ClassResult& fr, const std::vector<int>& fr_steps, const ClassResult& inf,
                   const std::vector<int>& inf_steps, bool witness) {
  struct Part {
    std::int64_t samples = 0, reached = 0;
  };
  auto split = [](const ClassResult& cls, const std::vector<int>& steps, int side) {
    Part one, mixed;
    for (std::size_t i = 0; i < cls.runs.size(); ++i) {
      Part& p = cls.runs[i].cell_side == side ? one : mixed;
      ++p.samples;
      p.reached += steps[i] >= 0;
    }
    return std::pair{one, mixed};
  };
  auto part_json = [](const Part& p) {
    const Interval c = WilsonInterval(p.reached, p.samples);
    return json{{"samples", p.samples},
                {"with_trajectory_to_goal", p.reached},
                {"fraction", p.samples ? double(p.reached) / double(p.samples) : 0.0},
                {"wilson95", {c.lo, c.hi}}};
  };
  auto pct = [](const Part& p) {
    if (p.samples == 0) return std::string("none");
    const Interval c = WilsonInterval(p.reached, p.samples);
    char b[96];
    std::snprintf(b, sizeof b, "%.2f %% [%.1f, %.1f]", 100.0 * p.reached / p.samples, 100 * c.lo,
                  100 * c.hi);
    return std::string(b);
  };
  const auto [interior, fr_mixed] = split(fr, fr_steps, 1);
  const auto [exterior, inf_mixed] = split(inf, inf_steps, -1);
  const Interval share = WilsonInterval(interior.samples, interior.samples + fr_mixed.samples);
  const double n_fr = std::max<double>(1, static_cast<double>(fr.runs.size()));
  json d = {
      {"claimed_fr",
       {{"cell_wholly_fr", part_json(interior)}, {"cell_straddles", part_json(fr_mixed)}}},
      {"claimed_infeasible",
       {{"cell_without_fr_corner", part_json(exterior)}, {"cell_straddles", part_json(inf_mixed)}}},
      {"interior_share_of_claims", interior.samples / n_fr},
      {"interior_share_wilson95", {share.lo, share.hi}},
      {"confirmed_by",
       witness ? "closed-loop simulation or witness search" : "closed-loop simulation"}};
  return {"claims_by_cell", "info",
          Str("claims by grid cell (confirmed by ",
              witness ? "the simulation or the witness search" : "the simulation",
              "): claimed-FR samples in cells with every corner FR (the region's interior at "
              "this resolution, ",
              interior.samples, " of ", fr.runs.size(), "): ", pct(interior),
              " reach the goal safely; in cells straddling the FR boundary (", fr_mixed.samples,
              "): ", pct(fr_mixed), "; claimed-infeasible samples in cells without an FR corner (",
              exterior.samples, " of ", inf.runs.size(), "): ", pct(exterior),
              " have a trajectory to the goal; in straddling cells (", inf_mixed.samples,
              "): ", pct(inf_mixed)),
          d};
}

WitnessSearch VerifyWitnesses(const ContinuousModel& model, const Grid& grid,
                              const std::vector<double>& F, const ClassResult& inf,
                              const VerifyOptions& opt, const std::vector<std::string>& names,
                              Report& rep, json& summary) {
  const WithWitness w = SearchFromFailures(model, grid, F, inf, opt, names, opt.max_witness);
  rep.Add(Make("witness_infeasible", w.samples > 0 && w.fraction <= opt.max_witness,
               Str(w.with, " of ", w.samples, " claimed-infeasible samples (", 100 * w.fraction,
                   " %, Wilson 95 % [", 100 * w.ci.lo, ", ", 100 * w.ci.hi,
                   "]) have a witness: a safe trajectory to the goal (", inf.reached,
                   " from the simulation, ", w.ws.found, " found by the witness search, beam ",
                   w.wo.beam, ", ", w.wo.budget, " integrations per sample); need <= ",
                   100 * opt.max_witness, " %"),
               w.details));
  summary["witness"]["infeasible_fraction"] = w.fraction;
  summary["witness"]["seconds"] = w.ws.seconds;
  return w.ws;
}

WitnessSearch VerifyFrWitnesses(const ContinuousModel& model, const Grid& grid,
                                const std::vector<double>& F, const ClassResult& fr,
                                const VerifyOptions& opt, const std::vector<std::string>& names,
                                Report& rep, json& summary) {
  const WithWitness w = SearchFromFailures(model, grid, F, fr, opt, names, opt.min_success);
  const json levels = FrClaimsByLevel(model, fr, w.ws);
  const int held = opt.simulation.integrator.samples;  // held actions: samples per step
  std::string by;
  for (const json& l : levels) {
    if (l["samples"].get<std::int64_t>() == 0) continue;
    const double n = l["samples"].get<double>();
    char line[160];
    std::snprintf(
        line, sizeof line, "F >= %g (%lld samples): %.1f %% confirmed, %.1f %% within %d steps",
        l["level"].get<double>(), static_cast<long long>(n), 100 * l["confirmed"].get<double>() / n,
        100 * l["confirmed_within_steps"].get<double>() / n, l["steps"].get<int>());
    by += Str(by.empty() ? "" : "; ", line);
  }
  Check by_level{
      "witness_fr_by_level",
      "info",
      Str("claimed-FR samples by claimed level (a claim F >= gamma^N is one of reaching the "
          "goal within N steps",
          held > 1 ? Str(" of the run's dt, each holding its action over ", held, " samples")
                   : std::string(),
          "): ", by.empty() ? std::string("none") : by),
      {{"levels", levels}, {"samples_per_step", held}}};
  rep.Add(Make("witness_fr", w.samples > 0 && w.fraction >= opt.min_success,
               Str(w.with, " of ", w.samples, " claimed-FR samples (", 100 * w.fraction,
                   " %, Wilson 95 % [", 100 * w.ci.lo, ", ", 100 * w.ci.hi,
                   "]) have a safe trajectory to the goal (", fr.reached,
                   " under the closed-loop policy, ", w.ws.found,
                   " more found by the witness search from the ", w.ws.witnesses.size(),
                   " it did not take there); need >= ", 100 * opt.min_success, " %"),
               w.details));
  rep.Add(std::move(by_level));
  summary["witness"]["fr_fraction"] = w.fraction;
  summary["witness"]["fr_wilson95"] = {w.ci.lo, w.ci.hi};
  summary["witness"]["fr_seconds"] = w.ws.seconds;
  return w.ws;
}

}  // namespace

// A claim F(x) ≥ γ^N says that some policy reaches the goal safely within N steps (the true
// F of a deterministic system is γ^{N*}): the N-step FR region of SPEC §1. The steps
// counted are the policy's or the witness's, so "within N" is a lower bound of the claim's
// truth where neither is the fastest.
json FrClaimsByLevel(const ContinuousModel& model, const ClassResult& fr, const WitnessSearch& ws) {
  std::vector<double> levels = model.default_levels();
  for (double l : {0.25, 0.5, 0.75}) levels.push_back(l);
  std::sort(levels.begin(), levels.end());
  levels.erase(std::unique(levels.begin(), levels.end()), levels.end());
  const std::vector<int> steps = StepsToGoal(fr, &ws);  // -1: neither policy nor search
  json out = json::array();
  const double gamma = model.gamma();
  for (double l : levels) {
    if (!(l > 0 && l < 1)) continue;
    const double steps_at = std::log(l) / std::log(gamma);  // γ < 1 (the operators contract)
    const int N = steps_at < 1e9 ? static_cast<int>(std::floor(steps_at)) : 1000000000;
    std::int64_t n = 0, confirmed = 0, within = 0;
    for (std::size_t i = 0; i < fr.runs.size(); ++i) {
      if (fr.runs[i].claimed_F < l) continue;
      ++n;
      confirmed += steps[i] >= 0;
      within += steps[i] >= 0 && steps[i] <= N;
    }
    const Interval c = WilsonInterval(confirmed, n), cw = WilsonInterval(within, n);
    out.push_back({{"level", l},
                   {"steps", N},
                   {"samples", n},
                   {"confirmed", confirmed},
                   {"confirmed_wilson95", {c.lo, c.hi}},
                   {"confirmed_within_steps", within},
                   {"within_steps_wilson95", {cw.lo, cw.hi}}});
  }
  return out;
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
      {"constraint_semantics",
       fr.between ? Str("g at the sample times k*dt, c over each whole step (internal steps <= "
                        "dt/",
                        so.integrator.between.substeps, ", SUNDIALS root finding on h)")
                  : "g and c at the sample times k*dt (as the grid problem)"}};
  json d1 = fr.ToJson(names, so.worst, true);
  d1.update(common);
  d1["tolerance"] = opt.min_success;
  // With the witness search on, witness_fr decides the claim and this check reports the
  // policy's own success ("info"); without it, this is the claim's only test.
  Check sim_fr = Make(
      "simulation_fr", !fr.runs.empty() && fr.fraction() >= opt.min_success,
      Str(fr.reached, " of ", fr.runs.size(), " claimed-FR samples (", 100 * fr.fraction(),
          " %, Wilson 95 % [", 100 * fr.ci.lo, ", ", 100 * fr.ci.hi, "]) reach the goal ",
          "without violation within ", fr.horizon, " steps (", ToString(s.policy), " policy); ",
          fr.violated, " violate",
          fr.between ? Str(" (", fr.violated_between, " between samples)") : "", ", ", fr.left_box,
          " leave the box, ", fr.timed_out, " time out; ",
          opt.witness ? std::string("reported, not a gate: witness_fr decides the claim")
                      : Str("need >= ", 100 * opt.min_success, " %")),
      d1);
  if (opt.witness) sim_fr.status = "info";
  rep.Add(std::move(sim_fr));
  json d2 = inf.ToJson(names, so.worst, false);
  d2.update(common);
  d2["tolerance"] = 1 - opt.min_success;
  rep.Add(
      Make("simulation_infeasible", !inf.runs.empty() && inf.fraction() <= 1 - opt.min_success,
           Str(inf.reached, " of ", inf.runs.size(), " claimed-infeasible samples (",
               100 * inf.fraction(), " %, Wilson 95 % [", 100 * inf.ci.lo, ", ", 100 * inf.ci.hi,
               "]) nevertheless reach the goal; need <= ", 100 * (1 - opt.min_success), " %"),
           d2));
  WitnessSearch inf_ws, fr_ws;
  if (opt.witness) {
    inf_ws = VerifyWitnesses(*cm, *in.grid, F, inf, opt, names, rep, summary);
    fr_ws = VerifyFrWitnesses(*cm, *in.grid, F, fr, opt, names, rep, summary);
  }
  rep.Add(ClaimsByCell(fr, StepsToGoal(fr, opt.witness ? &fr_ws : nullptr), inf,
                       StepsToGoal(inf, opt.witness ? &inf_ws : nullptr), opt.witness));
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

}  // namespace frdp::verify::parts
