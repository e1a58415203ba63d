#include <algorithm>
#include <cmath>

#include "common/error.h"
#include "verify/check_parts.h"

namespace frdp::verify::parts {

namespace {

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
  wo.Describe(d);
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

// A claimed-FR sample is confirmed by a safe goal-reaching trajectory: the closed-loop
// simulation's own, or one the witness search finds from the samples the lookahead policy
// did not take there (the claim is that some policy reaches the goal, not that frdp's
// one-step lookahead does).
void VerifyFrWitnesses(const ContinuousModel& model, const Grid& grid, const std::vector<double>& F,
                       const ClassResult& fr, const VerifyOptions& opt,
                       const std::vector<std::string>& names, Report& rep, json& summary) {
  std::vector<std::vector<double>> starts;
  for (const Trajectory& t : fr.runs)
    if (t.outcome != Outcome::kGoal) starts.push_back(t.x0);
  WitnessOptions wo = opt.witness_search;
  wo.seed = opt.seed;
  wo.integrator = opt.simulation.integrator;
  const WitnessSearch ws = SearchWitnesses(model, grid, F, starts, wo);
  const std::int64_t n = static_cast<std::int64_t>(fr.runs.size());
  const std::int64_t with = fr.reached + ws.found;
  const Interval ci = WilsonInterval(with, n);
  const double fraction = n ? double(with) / double(n) : 0;
  json d = ws.ToJson(names, opt.simulation.worst);
  d["samples"] = n;
  d["by_simulation"] = fr.reached;
  d["by_search"] = ws.found;
  d["without_witness"] = n - with;
  d["fraction_with_witness"] = fraction;
  d["wilson95"] = {ci.lo, ci.hi};
  d["tolerance"] = opt.min_success;
  wo.Describe(d);
  rep.Add(Make("witness_fr", n > 0 && fraction >= opt.min_success,
               Str(with, " of ", n, " claimed-FR samples (", 100 * fraction, " %, Wilson 95 % [",
                   100 * ci.lo, ", ", 100 * ci.hi,
                   "]) have a safe trajectory to the goal (", fr.reached,
                   " under the closed-loop policy, ", ws.found, " more found by the witness search"
                   " from the ", starts.size(), " it did not take there); need >= ",
                   100 * opt.min_success, " %"),
               d));
  summary["witness"]["fr_fraction"] = fraction;
  summary["witness"]["fr_wilson95"] = {ci.lo, ci.hi};
  summary["witness"]["fr_seconds"] = ws.seconds;
}

}  // namespace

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
  if (opt.witness) {
    VerifyWitnesses(*cm, *in.grid, F, inf, opt, names, rep, summary);
    VerifyFrWitnesses(*cm, *in.grid, F, fr, opt, names, rep, summary);
  }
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
