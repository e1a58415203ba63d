// The FR operators on a successor table (SPEC §1, paper eqs. 4 and 9). On a free node x
// (neither goal nor violating, so g + c = 0 and (1-g)(1+c) = 1):
//
//   FR operator of π     (D^π F)(x) = γ Q(x, π(x)),
//   risky Bellman        (D*  F)(x) = γ max_u Q(x, u),
//   Q(x, u) = E[F(x') | x, u] = Σ_k w_k F[idx_k]       (expected semantics), or
//   Q(x, u) = min_{k : w_k > 0} F[idx_k]               (sure semantics: worst successor);
//
// goal nodes keep F = 1 and violating nodes F = -1 (g + c). Both operators are
// γ-contractions in the sup norm.
#pragma once

#include <algorithm>
#include <cmath>
#include <cstdint>
#include <string>
#include <vector>

#include "common/enum_names.h"
#include "dynamics/successors.h"

namespace frdp {

enum class Semantics { kExpected, kSure };
template <>
struct EnumNames<Semantics> {
  static constexpr std::string_view kWhat = "semantics";
  static constexpr EnumName<Semantics> kTable[] = {
      {Semantics::kExpected, "expected"},
      {Semantics::kSure, "sure"}};
};

namespace internal {
template <int K, typename Reader>
inline double Dot(const std::int32_t* idx, const double* w, std::int64_t base, const Reader& F) {
  double q = 0;
  for (int k = 0; k < K; ++k) q += w[k] * F(static_cast<std::int32_t>(base + idx[k]));
  return q;
}

// Q of a pair of class kPairWraps (invariant storage): its stencil crosses the seam of a
// periodic drift-free axis, so the absolute indices are computed first. Not inlined, to
// keep the common path of QOf (and its stack frame) as it was.
template <typename Reader>
[[gnu::noinline]] double WrappedQ(const SuccessorTable& t, const Reader& F, std::int64_t i, std::int64_t sub,
                int a, Semantics sem) {
  std::int32_t idx[1 << 10];
  t.WrappedIndices(i, sub, a, idx);
  const double* w = &t.w[t.SubEntry(sub, a)];
  double q = sem == Semantics::kExpected ? 0.0 : 1.0;
  for (int k = 0; k < t.K; ++k) {
    const double f = F(idx[k]);
    if (sem == Semantics::kExpected) {
      q += w[k] * f;
    } else if (w[k] > 0 && f < q) {
      q = f;
    }
  }
  return q;
}

// Q of (i, a) with the sub-node `sub` of i already computed (invariant storage).
template <typename Reader>
inline double QOf(const SuccessorTable& t, const Reader& F, std::int64_t i, std::int64_t sub,
                  int a, Semantics sem) {
  const std::int32_t* idx;
  const double* w;
  std::int64_t base = 0;
  if (t.invariant) {
    const std::uint8_t c = t.pair_class[i * t.num_actions + a];
    if (c != kPairStencil) {
      if (c == kPairWraps) return WrappedQ(t, F, i, sub, a, sem);
      return F(c == kPairGoal ? t.goal_sink() : t.violation_sink());
    }
    const std::int64_t e = t.SubEntry(sub, a);
    idx = &t.idx[e];
    w = &t.w[e];
    base = i;
  } else {
    const std::int64_t e = t.Entry(i, a);
    idx = &t.idx[e];
    w = &t.w[e];
  }
  if (sem == Semantics::kExpected) {
    // Fixed-size loops for the common stencil sizes, so the compiler unrolls them.
    switch (t.K) {
      case 1: return Dot<1>(idx, w, base, F);
      case 3: return Dot<3>(idx, w, base, F);
      case 4: return Dot<4>(idx, w, base, F);
      case 7: return Dot<7>(idx, w, base, F);
      case 8: return Dot<8>(idx, w, base, F);
      default: {
        double q = 0;
        for (int k = 0; k < t.K; ++k) q += w[k] * F(static_cast<std::int32_t>(base + idx[k]));
        return q;
      }
    }
  }
  double q = 1.0;
  for (int k = 0; k < t.K; ++k) {
    const double f = F(static_cast<std::int32_t>(base + idx[k]));
    if (w[k] > 0 && f < q) q = f;
  }
  return q;
}
}  // namespace internal

/// Q(x, u) for node `i`, action `a`, reading values through `F(j)` (j a node or sink index).
template <typename Reader>
inline double QValueRead(const SuccessorTable& t, const Reader& F, std::int64_t i, int a,
                         Semantics sem) {
  return internal::QOf(t, F, i, t.invariant ? t.SubNode(i) : 0, a, sem);
}

/// max_u Q(x, u) over actions, and the first maximising action.
template <typename Reader>
inline double MaxQRead(const SuccessorTable& t, const Reader& F, std::int64_t i, Semantics sem,
                       int* best) {
  const std::int64_t sub = t.invariant ? t.SubNode(i) : 0;
  double q = internal::QOf(t, F, i, sub, 0, sem);
  int b = 0;
  for (int a = 1; a < t.num_actions; ++a) {
    const double qa = internal::QOf(t, F, i, sub, a, sem);
    if (qa > q) {
      q = qa;
      b = a;
    }
  }
  if (best) *best = b;
  return q;
}

/// Q(x, u) for node `i`, action `a`; F has num_nodes + 2 entries (sinks last).
inline double QValue(const SuccessorTable& t, const double* F, std::int64_t i, int a,
                     Semantics sem) {
  return QValueRead(t, [F](std::int32_t j) { return F[j]; }, i, a, sem);
}

/// max_u Q(x, u) over actions, and the first maximising action.
inline double MaxQ(const SuccessorTable& t, const double* F, std::int64_t i, Semantics sem,
                   int* best) {
  return MaxQRead(t, [F](std::int32_t j) { return F[j]; }, i, sem, best);
}

/// out = D* F (Jacobi application) on every node, sinks copied; returns ‖out - F‖∞.
/// `policy` (optional, num_nodes entries) receives the greedy action (-1 on terminal nodes).
double ApplyRiskyBellman(const SuccessorTable& t, double gamma, const std::vector<double>& F,
                         std::vector<double>& out, Semantics sem,
                         std::vector<std::int32_t>* policy = nullptr);
/// out = D^π F; returns ‖out - F‖∞. `policy` has num_nodes entries (ignored on terminal nodes).
double ApplyFrOperator(const SuccessorTable& t, double gamma, const std::vector<std::int32_t>& policy,
                       const std::vector<double>& F, std::vector<double>& out, Semantics sem);

/// out = X with every free node i replaced by update(X.data(), i), in parallel (a Jacobi
/// application); returns max |out[i] - X[i]| over the free nodes.
template <typename Update>
double ApplyOnFreeNodes(const SuccessorTable& t, const std::vector<double>& X,
                        std::vector<double>& out, const Update& update) {
  out = X;
  double change = 0;
  const std::int64_t nf = static_cast<std::int64_t>(t.free_nodes.size());
#pragma omp parallel for schedule(static) reduction(max : change)
  for (std::int64_t k = 0; k < nf; ++k) {
    const std::int64_t i = t.free_nodes[k];
    const double v = update(X.data(), i);
    out[i] = v;
    change = std::max(change, std::abs(v - X[i]));
  }
  return change;
}

}  // namespace frdp
