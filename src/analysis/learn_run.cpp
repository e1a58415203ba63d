#include "analysis/learn_run.h"

#include <algorithm>
#include <limits>

#include "analysis/run_arrays.h"
#include "common/error.h"
#include "frpi/fr_region_identification.h"
#include "regions/regions.h"

namespace frdp::analysis {


LearnReport RunLearnAnalysis(const Problem& p, const LearnOptions& o) {
  LearnReport r;
  r.start = std::chrono::steady_clock::now();
  const TabularModel* m = p.tabular();
  FRDP_THROW_UNLESS(
      m, Str("frdp learn needs a tabular model (frozen-lake), got '", p.model->name(), "'"));
  std::string why;
  FRDP_THROW_UNLESS(o.IsValid(&why), "learner options: " + why);
  FRDP_THROW_UNLESS(o.episodes * o.max_steps < std::numeric_limits<std::int32_t>::max(),
                    Str("--episodes x --max-steps must stay below 2^31 (visit counts are int32)"));
  RunDir::ValidateTarget(p.out);
  r.options = o;
  Progress quiet(false);
  r.table = BuildTable(p, quiet);
  const SuccessorTable& t = r.table;
  r.result = Learn(*m, o);
  const std::int64_t S = t.num_nodes();
  // The exact F of the learned greedy policy: what its region really is.
  std::vector<std::int32_t> pol = r.result.policy;
  for (auto& x : pol) x = std::max(x, 0);
  EvaluationOptions direct;
  direct.evaluation = Evaluation::kDirect;
  std::vector<double> Fpi;
  EvaluatePolicy(FrSystem(t, m->gamma(), pol), direct, Fpi);
  const FrSolution star = SolveRiskyBellman(t, m->gamma(), p.solver, quiet);
  r.region = r.result.region;
  r.policy_region.resize(S);
  for (std::int64_t i = 0; i < S; ++i) {
    r.policy_region[i] = static_cast<std::int8_t>(Classify(Fpi[i], 1e-12));
    if (o.learner == Learner::kPenalty && t.kind(i) == NodeKind::kFree)
      r.region[i] = r.policy_region[i] == 1 ? 1 : -1;
  }
  std::vector<bool> learned(S), truth(S);
  for (std::int64_t i = 0; i < S; ++i) {
    learned[i] = r.region[i] == 1;
    truth[i] = star.F[i] > star.summary.bound;
  }
  r.region_vs_maximum_fr = CompareSets(learned, truth);
  return r;
}

std::string WriteLearnRun(const Problem& p, const LearnReport& r) {
  const SuccessorTable& t = r.table;
  const LearnOptions& o = r.options;
  const LearnResult& res = r.result;
  const std::int64_t S = t.num_nodes();
  const int A = t.num_actions();
  const auto shape = NodeShape(p.grid);
  auto shape_a = shape;
  shape_a.push_back(A);
  RunDir dir(p.out);
  nlohmann::json j = DescribeRun(p, t);
  j["command"] = "learn";
  j["learner"] = {{"name", ToString(o.learner)}, {"episodes", o.episodes}, {"seed", o.seed},
                  {"rng", "std::mt19937_64"},    {"alpha", o.alpha},       {"epsilon", o.epsilon},
                  {"max_steps", o.max_steps},    {"penalty", o.penalty},   {"rho", o.rho}};
  j["episodes"] = {{"goal", res.successes}, {"hole", res.failures}, {"timeout", res.timeouts}};
  j["region_vs_maximum_fr_region"] = r.region_vs_maximum_fr.ToJson();
  RunArrays arrays(dir);
  arrays.Write("Q", shape_a, res.Q, o.learner == Learner::kFrpi ? "Q_V (value Q)" : "reward Q");
  if (!res.Qc.empty()) {
    const bool fpi = o.learner == Learner::kFpi;
    arrays.Write(fpi ? "Q_G" : "Q_F", shape_a, res.Qc,
                 fpi ? "constraint decay Q" : "FR Q (risky Bellman target)");
  }
  std::vector<std::int32_t> visits(S * A);
  for (std::int64_t k = 0; k < S * A; ++k) visits[k] = static_cast<std::int32_t>(res.visits[k]);
  arrays.Write("visits", shape_a, visits, "updates of each (state, action)");
  arrays.Write("policy", shape, res.policy, "greedy action; -1 on terminal states");
  arrays.Write("region", shape, r.region,
               "the learner's region (penalty: {F^pi > 0} of its greedy policy; "
               "fpi: {min Q_G <= rho}; frpi: {max Q_F > 0}): 1 in, -1 out");
  arrays.Write("policy_region", shape, r.policy_region,
               "exact labels of F^pi of the greedy policy (1/0/-1)");
  std::string csv = "episode,return\n";
  for (std::size_t k = 0; k < res.episode_return.size(); ++k)
    csv += Str(k, ",", res.episode_return[k], "\n");
  WriteFileAtomic(dir.Path("episodes.csv"), csv);
  j["arrays"] = arrays.info();
  j["timings"] = {{"total_s", SecondsSince(r.start)}};
  WriteModelArrays(dir, *p.model, j);
  WriteResultJson(dir, j);
  dir.Commit();
  return dir.final_path();
}

}  // namespace frdp::analysis
