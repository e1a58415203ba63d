// frdp learn: the FrozenLake tabular learners (paper Fig. 5). The pipeline is
// analysis/learn_run.h; this file parses the flags and prints.
#include <cstdio>
#include <memory>

#include "analysis/learn_run.h"
#include "cli/commands.h"
#include "cli/problem_options.h"
#include "common/error.h"

namespace frdp::cli {
namespace {

struct LearnArgs {
  analysis::ProblemArgs problem;
  LearnOptions learn;  // the flags below write into it; unset ones keep its defaults
  std::string learner = ToString(LearnOptions{}.learner);
  long long seed = static_cast<long long>(LearnOptions{}.seed);
};

int RunLearn(const LearnArgs& a) {
  const analysis::Problem p = analysis::ResolveProblem(a.problem);
  FRDP_THROW_UNLESS(a.seed >= 0, Str("--seed must be >= 0, got ", a.seed));
  LearnOptions o = a.learn;
  o.learner = ParseEnum<Learner>(a.learner);
  o.seed = static_cast<std::uint64_t>(a.seed);
  const analysis::LearnReport r = analysis::RunLearnAnalysis(p, o);
  const std::string dir = analysis::WriteLearnRun(p, r);
  const LearnResult& res = r.result;
  auto ll = [](std::int64_t v) { return static_cast<long long>(v); };
  std::printf(
      "%s learner, %lld episodes, seed %lld: goal %lld, hole %lld, timeout %lld; region %lld "
      "states (maximum FR region %lld)\n",
      ToString(o.learner).c_str(), ll(o.episodes), a.seed, ll(res.successes), ll(res.failures),
      ll(res.timeouts), ll(r.region_vs_maximum_fr.count),
      ll(r.region_vs_maximum_fr.reference_count));
  std::printf("  wrote %s\n", dir.c_str());
  return 0;
}

}  // namespace

void AddLearnCommand(CLI::App& app, int* exit_code) {
  auto a = std::make_shared<LearnArgs>();
  const LearnOptions d;
  CLI::App* learn = app.add_subcommand(
      "learn",
      "tabular learners on FrozenLake (paper Fig. 5): Q-learning with a penalty, with FPI's "
      "certificate, or with FRPI's; writes Q.npy, Q_G.npy/Q_F.npy, visits.npy, policy.npy, "
      "region.npy, policy_region.npy, episodes.csv, result.json");
  AddProblemOptions(learn, &a->problem);
  learn->add_option("--learner", a->learner,
                    Str("penalty, fpi or frpi (default ", ToString(d.learner), ")"));
  learn->add_option("--episodes", a->learn.episodes,
                    Str("episodes, >= 1 (default ", d.episodes, ")"));
  learn->add_option("--seed", a->seed, Str("seed of the std::mt19937_64 (default ", d.seed, ")"));
  learn->add_option("--alpha", a->learn.alpha,
                    Str("learning rate in (0, 1] (default ", d.alpha, ")"));
  learn->add_option("--epsilon", a->learn.epsilon,
                    Str("exploration probability in [0, 1] (default ", d.epsilon, ")"));
  learn->add_option("--max-steps", a->learn.max_steps,
                    Str("steps per episode, >= 1 (default ", d.max_steps, ")"));
  learn->add_option(
      "--penalty", a->learn.penalty,
      Str("penalty learner: reward -penalty on entering a hole, finite >= 0 (default ", d.penalty,
          ")"));
  learn->add_option("--rho", a->learn.rho,
                    Str("fpi learner: feasibility threshold in (0, 1) (default ", d.rho, ")"));
  learn->footer("Exit codes: 0 done, 2 bad input (nothing written).");
  learn->callback([a, exit_code]() { *exit_code = RunLearn(*a); });
}

}  // namespace frdp::cli
