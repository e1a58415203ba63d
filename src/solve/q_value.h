// Q(x, u) on a successor table (SPEC §1), the quantity both FR operators are built from:
//
//   Q(x, u) = E[F(x') | x, u] = Σ_k w_k F[idx_k]       (expected semantics), or
//   Q(x, u) = min_{k : w_k > 0} F[idx_k]               (sure semantics: worst successor);
//
// F has num_nodes + 2 entries (sinks last). The FR operator of a policy (eq. 4) is in
// solve/fr_operator.h, the risky Bellman operator (eq. 9) in solve/risky_bellman.h.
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
  static constexpr EnumName<Semantics> kTable[] = {{Semantics::kExpected, "expected"},
                                                   {Semantics::kSure, "sure"}};
};

namespace internal {
template <int K, typename Reader>
inline double Dot(const std::int32_t* idx, const double* w, std::int64_t base, const Reader& F) {
  double q = 0;
  for (int k = 0; k < K; ++k) q += w[k] * F(static_cast<std::int32_t>(base + idx[k]));
  return q;
}

// Q of a pair of class kWraps (invariant storage): its stencil crosses the seam of a
// periodic drift-free axis, so the absolute indices are computed first. Not inlined, to
// keep the common path of QOf (and its stack frame) small.
template <typename Reader>
[[gnu::noinline]] double WrappedQ(const SuccessorTable& t, const Reader& F, std::int64_t i,
                                  std::int64_t sub, int a, Semantics sem) {
  std::int32_t idx[kMaxStencil];
  t.WrappedIndices(i, sub, a, idx);
  const double* w = t.SubStencil(sub, a).w;
  double q = sem == Semantics::kExpected ? 0.0 : 1.0;
  for (int k = 0; k < t.stencil_size(); ++k) {
    const double f = F(idx[k]);
    if (sem == Semantics::kExpected) {
      q += w[k] * f;
    } else if (w[k] > 0 && f < q) {
      q = f;
    }
  }
  return q;
}

// Q of (i, a) with the sub-node `sub` = t.SubNode(i) already computed.
template <typename Reader>
inline double QOf(const SuccessorTable& t, const Reader& F, std::int64_t i, std::int64_t sub, int a,
                  Semantics sem) {
  const StencilView v = t.View(i, sub, a);
  if (v.cls != PairClass::kStencil) {
    if (v.cls == PairClass::kWraps) return WrappedQ(t, F, i, sub, a, sem);
    return F(v.cls == PairClass::kGoal ? t.goal_sink() : t.violation_sink());
  }
  const std::int32_t* idx = v.idx;
  const double* w = v.w;
  const std::int64_t base = v.base;
  const int K = t.stencil_size();
  if (sem == Semantics::kExpected) {
    // Fixed-size loops for the common stencil sizes, so the compiler unrolls them.
    switch (K) {
      case 1:
        return Dot<1>(idx, w, base, F);
      case 3:
        return Dot<3>(idx, w, base, F);
      case 4:
        return Dot<4>(idx, w, base, F);
      case 7:
        return Dot<7>(idx, w, base, F);
      case 8:
        return Dot<8>(idx, w, base, F);
      default: {
        double q = 0;
        for (int k = 0; k < K; ++k) q += w[k] * F(static_cast<std::int32_t>(base + idx[k]));
        return q;
      }
    }
  }
  double q = 1.0;
  for (int k = 0; k < K; ++k) {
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
  return internal::QOf(t, F, i, t.SubNode(i), a, sem);
}

/// max_u Q(x, u) over actions, and the first maximising action.
template <typename Reader>
inline double MaxQRead(const SuccessorTable& t, const Reader& F, std::int64_t i, Semantics sem,
                       int* best) {
  const std::int64_t sub = t.SubNode(i);
  double q = internal::QOf(t, F, i, sub, 0, sem);
  int b = 0;
  for (int a = 1; a < t.num_actions(); ++a) {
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
  return QValueRead(
      t, [F](std::int32_t j) { return F[j]; }, i, a, sem);
}

/// max_u Q(x, u) over actions, and the first maximising action.
inline double MaxQ(const SuccessorTable& t, const double* F, std::int64_t i, Semantics sem,
                   int* best) {
  return MaxQRead(
      t, [F](std::int32_t j) { return F[j]; }, i, sem, best);
}

/// out = X with every free node i replaced by update(X.data(), i), in parallel (a Jacobi
/// application); returns max |out[i] - X[i]| over the free nodes.
template <typename Update>
double ApplyOnFreeNodes(const SuccessorTable& t, const std::vector<double>& X,
                        std::vector<double>& out, const Update& update) {
  out = X;
  double change = 0;
  const FreeNodes& free = t.free_nodes();
#pragma omp parallel for schedule(static) reduction(max : change)
  for (std::int64_t w = 0; w < free.words(); ++w)
    free.ForEachInWord(w, [&](std::int64_t i) {
      const double v = update(X.data(), i);
      out[i] = v;
      change = std::max(change, std::abs(v - X[i]));
    });
  return change;
}

}  // namespace frdp
