// Tabular learners on a TabularModel (FrozenLake, paper Fig. 5), each ε-greedy Q-learning
// with learning rate α, run for a number of episodes from the model's start states:
//
//   penalty: Q(s,a) ← Q + α (r - P·1[s' hole] + γ max_a' Q(s',a') - Q)      (0 after s'
//            terminal); its region is that of its greedy policy, {F^{π_Q} > 0} exactly.
//   fpi:     the constraint decay Q_G(s,a) ← Q_G + α (γ G(s') - Q_G), G = 1 on holes, 0 at the
//            goal, min_a' Q_G(s',a') otherwise; reward Q with max over {a' : Q_G(s',a') ≤ ρ};
//            behaviour greedy in Q over {a : Q_G(s,a) ≤ ρ} (argmin Q_G if empty);
//            region {min_a Q_G(s,a) ≤ ρ} (FPI's feasible region).
//   frpi:    Q_F(s,a) ← Q_F + α (γ F(s') - Q_F), F = 1 at the goal, -1 on holes,
//            max_a' Q_F(s',a') otherwise (risky Bellman target, paper eq. 9); Q_V with the
//            target max over {a' : Q_F(s',a') > 0} (eq. 8); behaviour region-wise as Alg. 2:
//            in-region (max_a Q_F > 0) greedy in Q_V over {Q_F > 0}, else greedy in Q_F;
//            region {max_a Q_F(s,a) > 0}.
// Exploration picks a uniform action with probability ε; exact ties are broken uniformly.
// Randomness: one std::mt19937_64 seeded with `seed`, drawn through integer arithmetic only
// (no std::*_distribution, whose output differs between standard libraries), so a seed
// gives the same tables on every platform.
//
//   LearnOptions o; o.learner = Learner::kFrpi; o.episodes = 20000; o.seed = 1;
//   LearnResult r = Learn(model, o);
#pragma once

#include <cstdint>
#include <string>
#include <vector>

#include "common/enum_names.h"
#include "model/model.h"

namespace frdp {

enum class Learner { kPenalty, kFpi, kFrpi };
template <>
struct EnumNames<Learner> {
  static constexpr std::string_view kWhat = "learner";
  static constexpr EnumName<Learner> kTable[] = {
      {Learner::kPenalty, "penalty"},
      {Learner::kFpi, "fpi"},
      {Learner::kFrpi, "frpi"}};
};

struct LearnOptions {
  Learner learner = Learner::kFrpi;
  std::int64_t episodes = 10000;
  std::uint64_t seed = 0;
  double alpha = 0.1;            // learning rate, (0, 1]
  double epsilon = 0.1;          // exploration probability, [0, 1]
  std::int64_t max_steps = 500;  // steps per episode before it is cut off
  double penalty = 1.0;          // penalty learner: reward -penalty on entering a hole
  double rho = 0.05;             // fpi learner: feasibility threshold on Q_G
  bool IsValid(std::string* why) const;
};

struct LearnResult {
  int num_actions = 0;
  std::vector<double> Q;             // num_states × A: reward Q (penalty, fpi) or Q_V (frpi)
  std::vector<double> Qc;            // num_states × A: Q_G (fpi) or Q_F (frpi); empty for penalty
  std::vector<std::int64_t> visits;  // num_states × A updates of (s, a)
  std::vector<std::int32_t> policy;  // greedy action of the learned tables (-1 terminal)
  std::vector<std::int8_t> region;   // the learner's own region: 1 inside, -1 outside
  std::int64_t successes = 0, failures = 0, timeouts = 0;  // episode outcomes
  std::vector<double> episode_return;                      // undiscounted return per episode
};

LearnResult Learn(const TabularModel& model, const LearnOptions& options);

}  // namespace frdp
