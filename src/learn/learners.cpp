#include "learn/learners.h"

#include <algorithm>
#include <cmath>
#include <limits>
#include <random>

#include "common/error.h"

namespace frdp {

bool LearnOptions::IsValid(std::string* why) const {
  if (episodes < 1)
    *why = Str("episodes must be >= 1, got ", episodes);
  else if (!(alpha > 0 && alpha <= 1))
    *why = Str("alpha must be in (0, 1], got ", alpha);
  else if (!(epsilon >= 0 && epsilon <= 1))
    *why = Str("epsilon must be in [0, 1], got ", epsilon);
  else if (max_steps < 1)
    *why = Str("max_steps must be >= 1, got ", max_steps);
  else if (!(penalty >= 0 && std::isfinite(penalty)))
    *why = Str("penalty must be a finite number >= 0, got ", penalty);
  else if (!(rho > 0 && rho < 1))
    *why = Str("rho must be in (0, 1), got ", rho);
  else
    return true;
  return false;
}

namespace {

class Rng {
 public:
  explicit Rng(std::uint64_t seed) : g_(seed) {}
  double Uniform() { return static_cast<double>(g_() >> 11) * 0x1.0p-53; }  // [0, 1)
  int Below(int n) { return static_cast<int>(g_() % static_cast<std::uint64_t>(n)); }

 private:
  std::mt19937_64 g_;
};

// The maximiser of score(a) over the actions with allowed(a), exact ties broken uniformly;
// -1 if no action is allowed.
template <typename Score, typename Allowed>
int ArgMax(int A, Rng& rng, Score score, Allowed allowed) {
  double best = -std::numeric_limits<double>::infinity();
  int ties = 0, choice = -1;
  for (int a = 0; a < A; ++a) {
    if (!allowed(a)) continue;
    const double s = score(a);
    if (s > best) {
      best = s;
      choice = a;
      ties = 1;
    } else if (s == best && rng.Below(++ties) == 0) {
      choice = a;
    }
  }
  return choice;
}

}  // namespace

LearnResult Learn(const TabularModel& model, const LearnOptions& o) {
  std::string why;
  FRDP_THROW_UNLESS(o.IsValid(&why), "learner options: " + why);
  const std::vector<std::int64_t> starts = model.initial_states();
  FRDP_THROW_UNLESS(!starts.empty(),
                    Str("model '", model.name(), "' has no start state to learn from"));
  const std::int64_t S = model.num_states();
  const int A = model.num_actions();
  const double gamma = model.gamma();
  const double rho = o.rho;
  LearnResult res;
  res.num_actions = A;
  res.Q.assign(S * A, 0.0);
  if (o.learner != Learner::kPenalty) res.Qc.assign(S * A, 0.0);
  res.visits.assign(S * A, 0);
  std::vector<std::uint8_t> kind(S);  // 0 free, 1 goal, 2 hole (violation wins)
  for (std::int64_t s = 0; s < S; ++s) kind[s] = model.Violates(s) ? 2 : model.InGoal(s) ? 1 : 0;
  // Transition tables, cached.
  std::vector<std::vector<TabularModel::Outcome>> P(S * A);
  for (std::int64_t s = 0; s < S; ++s)
    if (kind[s] == 0)
      for (int a = 0; a < A; ++a) P[s * A + a] = model.Transitions(s, a);
  double* Q = res.Q.data();
  double* C = res.Qc.empty() ? nullptr : res.Qc.data();
  Rng rng(o.seed);

  auto allowed_all = [](int) { return true; };
  // The behaviour (and greedy) action of each learner at free state s.
  auto greedy = [&](std::int64_t s) -> int {
    const double* q = Q + s * A;
    const double* c = C ? C + s * A : nullptr;
    switch (o.learner) {
      case Learner::kPenalty:
        return ArgMax(
            A, rng, [&](int a) { return q[a]; }, allowed_all);
      case Learner::kFpi: {
        const int a = ArgMax(
            A, rng, [&](int b) { return q[b]; }, [&](int b) { return c[b] <= rho; });
        return a >= 0 ? a
                      : ArgMax(
                            A, rng, [&](int b) { return -c[b]; }, allowed_all);
      }
      case Learner::kFrpi: {
        const int a = ArgMax(
            A, rng, [&](int b) { return q[b]; }, [&](int b) { return c[b] > 0; });
        return a >= 0 ? a
                      : ArgMax(
                            A, rng, [&](int b) { return c[b]; }, allowed_all);
      }
    }
    return 0;
  };

  res.episode_return.reserve(o.episodes);
  for (std::int64_t ep = 0; ep < o.episodes; ++ep) {
    std::int64_t s = starts[starts.size() == 1 ? 0 : rng.Below(static_cast<int>(starts.size()))];
    double ret = 0;
    int outcome = 0;  // 0 timeout, 1 goal, 2 hole
    for (std::int64_t step = 0; step < o.max_steps && kind[s] == 0; ++step) {
      const int a = rng.Uniform() < o.epsilon ? rng.Below(A) : greedy(s);
      // Sample s' ~ P(·|s, a).
      const auto& out = P[s * A + a];
      double u = rng.Uniform(), acc = 0;
      std::size_t k = 0;
      for (; k + 1 < out.size(); ++k) {
        acc += out[k].p;
        if (u < acc) break;
      }
      const std::int64_t s1 = out[k].next;
      double r = out[k].reward;
      ret += r;
      const std::int64_t e = s * A + a;
      ++res.visits[e];
      const double* q1 = Q + s1 * A;
      const double* c1 = C ? C + s1 * A : nullptr;
      switch (o.learner) {
        case Learner::kPenalty: {
          if (kind[s1] == 2) r -= o.penalty;
          const double next = kind[s1] ? 0.0 : *std::max_element(q1, q1 + A);
          Q[e] += o.alpha * (r + gamma * next - Q[e]);
          break;
        }
        case Learner::kFpi: {
          const double g1 = kind[s1] == 2   ? 1.0
                            : kind[s1] == 1 ? 0.0
                                            : *std::min_element(c1, c1 + A);
          C[e] += o.alpha * (gamma * g1 - C[e]);
          double next = 0;
          if (!kind[s1]) {
            next = -std::numeric_limits<double>::infinity();
            for (int b = 0; b < A; ++b)
              if (c1[b] <= rho) next = std::max(next, q1[b]);
            if (!std::isfinite(next)) next = *std::max_element(q1, q1 + A);
          }
          Q[e] += o.alpha * (r + gamma * next - Q[e]);
          break;
        }
        case Learner::kFrpi: {
          const double f1 = kind[s1] == 2   ? -1.0
                            : kind[s1] == 1 ? 1.0
                                            : *std::max_element(c1, c1 + A);
          C[e] += o.alpha * (gamma * f1 - C[e]);
          double next = 0;
          if (!kind[s1]) {
            next = -std::numeric_limits<double>::infinity();
            for (int b = 0; b < A; ++b)
              if (c1[b] > 0) next = std::max(next, q1[b]);
            if (!std::isfinite(next)) next = *std::max_element(q1, q1 + A);
          }
          Q[e] += o.alpha * (r + gamma * next - Q[e]);
          break;
        }
      }
      s = s1;
      if (kind[s] == 1) outcome = 1;
      if (kind[s] == 2) outcome = 2;
    }
    res.episode_return.push_back(ret);
    if (outcome == 1)
      ++res.successes;
    else if (outcome == 2)
      ++res.failures;
    else
      ++res.timeouts;
  }

  // Greedy policy (first maximiser, no randomness) and the learner's region.
  res.policy.assign(S, -1);
  res.region.assign(S, -1);
  for (std::int64_t s = 0; s < S; ++s) {
    if (kind[s] == 1) res.region[s] = 1;
    if (kind[s] != 0) continue;
    const double* q = Q + s * A;
    const double* c = C ? C + s * A : nullptr;
    int best = -1;
    auto pick = [&](auto allowed, auto score) {
      for (int a = 0; a < A; ++a)
        if (allowed(a) && (best < 0 || score(a) > score(best))) best = a;
    };
    switch (o.learner) {
      case Learner::kPenalty:
        pick(allowed_all, [&](int a) { return q[a]; });
        res.region[s] = 0;  // the command fills it from F^{π_Q}
        break;
      case Learner::kFpi:
        pick([&](int a) { return c[a] <= rho; }, [&](int a) { return q[a]; });
        if (best < 0) pick(allowed_all, [&](int a) { return -c[a]; });
        res.region[s] = *std::min_element(c, c + A) <= rho ? 1 : -1;
        break;
      case Learner::kFrpi:
        pick([&](int a) { return c[a] > 0; }, [&](int a) { return q[a]; });
        if (best < 0) pick(allowed_all, [&](int a) { return c[a]; });
        res.region[s] = *std::max_element(c, c + A) > 0 ? 1 : -1;
        break;
    }
    res.policy[s] = best;
  }
  return res;
}

}  // namespace frdp
