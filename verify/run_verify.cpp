#include "verify/run_verify.h"

#include <algorithm>
#include <cmath>
#include <memory>

#include "common/error.h"
#include "solve/solver.h"
#include "verify/check_parts.h"
#include "verify/exact_tabular.h"

namespace frdp::verify {
namespace {

using nlohmann::json;
using parts::Make;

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

std::vector<double> WithSinks(const std::vector<double>& f) {
  std::vector<double> v;
  v.reserve(f.size() + 2);
  v.assign(f.begin(), f.end());
  v.push_back(1.0);
  v.push_back(-1.0);
  return v;
}

Report VerifySolution(const VerifyInputs& in, const VerifyOptions& opt, json* summary) {
  FRDP_ASSERT(in.model && in.grid && in.table);
  const SuccessorTable& t = *in.table;
  const std::int64_t nodes = t.num_nodes();
  const bool sinks = static_cast<std::int64_t>(in.F.size()) == nodes + 2;
  FRDP_THROW_UNLESS(static_cast<std::int64_t>(in.F.size()) == nodes ||
                        (sinks && in.F[nodes] == 1.0 && in.F[nodes + 1] == -1.0),
                    Str("F has ", in.F.size(), " values, the grid ", nodes,
                        " nodes (or + 2 with the sinks +1, -1 last)"));
  FRDP_THROW_UNLESS(
      static_cast<std::int64_t>(in.policy.size()) == t.num_nodes(),
      Str("policy has ", in.policy.size(), " values, the grid ", t.num_nodes(), " nodes"));
  Report rep;
  json sum = json::object();
  const json& solver = in.result.at("solver");
  const Semantics sem = ParseEnum<Semantics>(solver.at("semantics").get<std::string>());
  // F with the sinks: the input itself if it has them, else a copy (one node array more).
  std::vector<double> own;
  if (!sinks) own = WithSinks(in.F);
  const std::vector<double>& F = sinks ? in.F : own;
  std::vector<double> Fpi;  // kept for the exact rational check of tabular models only
  const bool tabular = in.model->kind() == Model::Kind::kTabular;
  parts::VerifyArray(in, opt, "", sem, F, in.policy, solver,
                     in.region.empty() ? nullptr : &in.region, true, rep, sum,
                     tabular ? &Fpi : nullptr);
  const double b_s = solver.value("bound", 0.0);
  if (!in.F_secondary.empty()) {
    const Semantics other = sem == Semantics::kSure ? Semantics::kExpected : Semantics::kSure;
    const std::string key = "semantics_" + ToString(other);
    FRDP_THROW_UNLESS(in.result.contains(key), "result.json has no '" + key + "' section");
    parts::VerifyArray(in, opt, ToString(other), other, WithSinks(in.F_secondary),
                       in.policy_secondary, in.result.at(key).at("solver"), nullptr, false, rep,
                       sum, nullptr);
  }
  VerifyExpansion(in, rep);
  std::unique_ptr<SimulationResult> sim;
  if (in.model->kind() == Model::Kind::kContinuous) {
    if (opt.simulate) {
      sim = std::make_unique<SimulationResult>(parts::VerifySimulation(in, opt, F, b_s, rep, sum));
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
  if (cont && cont->exact_reference() == ExactReference::kAccBraking) {
    if (opt.simulation.integrator.samples == 1) {
      parts::VerifyAcc(in, opt, F, b_s, sim.get(), rep, sum);
    } else {  // the closed form is that of single steps
      rep.Add({"acc_exact", "not_applicable",
               "held actions (--hold): the braking closed form is that of single steps",
               json::object()});
    }
  }
  if (!in.inner.empty()) parts::VerifySound(in, opt, rep, sum);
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
