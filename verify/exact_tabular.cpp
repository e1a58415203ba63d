#include "verify/exact_tabular.h"

#include <gmpxx.h>

#include <chrono>
#include <cmath>
#include <map>

#include "common/error.h"
#include "common/progress.h"

namespace frdp::verify {

namespace {

mpq_class Rational(double x, double rel) {
  FRDP_THROW_UNLESS(std::isfinite(x), Str("cannot convert ", x, " to a rational"));
  // Continued fraction of |x| computed exactly on the double's rational value.
  mpq_class exact(x);
  const bool neg = exact < 0;
  if (neg) exact = -exact;
  mpz_class h0 = 0, h1 = 1, k0 = 1, k1 = 0;  // convergents h/k
  mpq_class r = exact;
  for (int it = 0; it < 200; ++it) {
    mpz_class a = r.get_num() / r.get_den();  // floor for positive r
    mpz_class h2 = a * h1 + h0, k2 = a * k1 + k0;
    h0 = h1;
    h1 = h2;
    k0 = k1;
    k1 = k2;
    mpq_class conv(h1, k1);
    conv.canonicalize();
    mpq_class err = abs(conv - exact);
    if (err <= mpq_class(rel) * exact || exact == 0) return neg ? mpq_class(-conv) : conv;
    mpq_class frac = r - mpq_class(a);
    if (frac == 0) return neg ? mpq_class(-conv) : conv;
    r = 1 / frac;
  }
  return neg ? mpq_class(-exact) : exact;
}

}  // namespace

std::string SimplestRational(double x, double rel) { return Rational(x, rel).get_str(); }

ExactResult SolveExact(const SuccessorTable& t, double gamma,
                       const std::vector<std::int32_t>& start_policy, int max_iterations) {
  const auto start = std::chrono::steady_clock::now();
  FRDP_THROW_UNLESS(
      static_cast<std::int64_t>(start_policy.size()) == t.num_nodes(),
      Str("exact solve: policy has ", start_policy.size(), " entries, expected ", t.num_nodes()));
  FRDP_THROW_UNLESS(t.free_nodes().size() <= 20000,
                    Str("exact solve: ", t.free_nodes().size(),
                        " free states is too many for rational elimination (limit 20000)"));
  ExactResult res;
  const mpq_class g = Rational(gamma, 1e-15);
  res.gamma_rational = g.get_str();
  // Rational probabilities, per stencil entry (pair (i, a), entry k at (i · A + a) · K + k).
  FRDP_ASSERT(!t.invariant());
  const int NA = t.num_actions(), K = t.stencil_size();
  std::map<double, mpq_class> conv;
  std::vector<mpq_class> w(t.num_nodes() * NA * K);
  for (std::int64_t i = 0; i < t.num_nodes(); ++i) {
    for (int a = 0; a < NA; ++a) {
      const double* tw = t.View(i, a).w;
      for (int k = 0; k < K; ++k) {
        auto it = conv.find(tw[k]);
        if (it == conv.end()) it = conv.emplace(tw[k], Rational(tw[k], 1e-15)).first;
        w[(i * NA + a) * K + k] = it->second;
        res.max_probability_conversion =
            std::max(res.max_probability_conversion, std::abs(tw[k] - it->second.get_d()));
      }
    }
  }
  const std::int64_t nf = static_cast<std::int64_t>(t.free_nodes().size());
  std::vector<std::int64_t> pos(t.num_nodes(), -1);
  for (std::int64_t k = 0; k < nf; ++k) pos[t.free_nodes()[k]] = k;
  // Values of terminal nodes and sinks (exact ±1).
  auto known = [&](std::int32_t j) -> mpq_class {
    if (j == t.goal_sink()) return 1;
    if (j == t.violation_sink()) return -1;
    return t.kind(j) == NodeKind::kGoal ? 1 : t.kind(j) == NodeKind::kViolation ? -1 : 0;
  };
  std::vector<std::int32_t> pi(t.num_nodes(), -1);
  for (std::int64_t i : t.free_nodes())
    pi[i] = (start_policy[i] >= 0 && start_policy[i] < t.num_actions()) ? start_policy[i] : 0;

  std::vector<mpq_class> F(t.num_nodes() + 2);
  for (std::int64_t i = 0; i < t.num_nodes(); ++i) F[i] = known(static_cast<std::int32_t>(i));
  F[t.goal_sink()] = 1;
  F[t.violation_sink()] = -1;
  auto q_value = [&](std::int64_t i, int a) {
    mpq_class q = 0;
    const StencilView v = t.View(i, a);
    const std::int64_t e = (i * NA + a) * K;
    for (int k = 0; k < K; ++k)
      if (v.w[k] != 0) q += w[e + k] * F[v.idx[k]];
    return q;
  };

  for (res.iterations = 0; res.iterations < max_iterations;) {
    // Evaluate π exactly: rows x_i - γ Σ_{free j} w_ij x_j = γ Σ_{terminal j} w_ij F_j.
    // Sparse rows as maps; elimination in free-state order (banded for grid maps).
    std::vector<std::map<std::int64_t, mpq_class>> A(nf);
    std::vector<mpq_class> rhs(nf);
    for (std::int64_t r = 0; r < nf; ++r) {
      const std::int64_t i = t.free_nodes()[r];
      A[r][r] += 1;
      const StencilView v = t.View(i, pi[i]);
      const std::int64_t e = (i * NA + pi[i]) * K;
      for (int k = 0; k < K; ++k) {
        if (v.w[k] == 0) continue;
        const std::int32_t j = v.idx[k];
        if (j < t.num_nodes() && pos[j] >= 0) {
          A[r][pos[j]] -= g * w[e + k];
        } else {
          rhs[r] += g * w[e + k] * known(j);
        }
      }
    }
    for (std::int64_t p = 0; p < nf; ++p) {
      const mpq_class piv = A[p][p];
      FRDP_ASSERT(piv != 0);
      for (std::int64_t r = p + 1; r < nf; ++r) {
        auto it = A[r].find(p);
        if (it == A[r].end() || it->second == 0) continue;
        const mpq_class f = it->second / piv;
        for (const auto& [c, v] : A[p])
          if (c >= p) A[r][c] -= f * v;
        rhs[r] -= f * rhs[p];
        A[r].erase(p);
      }
    }
    std::vector<mpq_class> x(nf);
    for (std::int64_t p = nf - 1; p >= 0; --p) {
      mpq_class s = rhs[p];
      for (const auto& [c, v] : A[p])
        if (c > p) s -= v * x[c];
      x[p] = s / A[p][p];
    }
    for (std::int64_t r = 0; r < nf; ++r) F[t.free_nodes()[r]] = x[r];
    ++res.iterations;
    // Exact greedy improvement; ties keep the current action.
    std::int64_t changed = 0;
    for (std::int64_t i : t.free_nodes()) {
      mpq_class best = q_value(i, pi[i]);
      int b = pi[i];
      for (int a = 0; a < t.num_actions(); ++a) {
        const mpq_class q = q_value(i, a);
        if (q > best) {
          best = q;
          b = a;
        }
      }
      if (b != pi[i]) {
        ++changed;
        pi[i] = b;
      }
    }
    if (res.iterations == 1) res.initial_not_greedy = changed;
    if (changed == 0) break;
  }
  res.F.resize(t.num_nodes() + 2);
  res.F_text.resize(t.num_nodes());
  for (std::int64_t i = 0; i < t.num_nodes() + 2; ++i) res.F[i] = F[i].get_d();
  for (std::int64_t i = 0; i < t.num_nodes(); ++i) res.F_text[i] = F[i].get_str();
  res.policy = pi;
  res.seconds = SecondsSince(start);
  return res;
}

}  // namespace frdp::verify
