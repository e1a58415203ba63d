#include <algorithm>
#include <cfloat>
#include <cmath>
#include <optional>
#include <random>

#include "common/error.h"
#include "solve/column_sweep.h"
#include "solve/fr_operator.h"
#include "solve/risky_bellman.h"
#include "verify/verify.h"

namespace frdp::verify {

double RoundingEpsilon(int K) { return (K + 2) * DBL_EPSILON; }

bool Report::Failed() const {
  for (const Check& c : checks)
    if (c.status == "fail") return true;
  return false;
}

std::vector<std::string> Report::FailedNames() const {
  std::vector<std::string> names;
  for (const Check& c : checks)
    if (c.status == "fail") names.push_back(c.name);
  return names;
}

nlohmann::json Report::ToJson() const {
  nlohmann::json j = nlohmann::json::array();
  for (const Check& c : checks)
    j.push_back(
        {{"name", c.name}, {"status", c.status}, {"message", c.message}, {"details", c.details}});
  return j;
}

namespace {

// The operator at free node i (SPEC §1; free nodes have g + c = 0 and (1-g)(1+c) = 1):
// risky Bellman γ·max_a Q(x, a), or D^π's γ·Q(x, π(x)) when `policy` is given. Both are
// monotone γ-contractions, which is all the interval argument needs.
inline double Bellman(const SuccessorTable& t, double gamma, const double* F, std::int64_t i,
                      Semantics sem, const std::vector<std::int32_t>* policy) {
  if (policy) return gamma * QValue(t, F, i, (*policy)[i], sem);
  return gamma * MaxQ(t, F, i, sem, nullptr);
}

void RequireValues(const SuccessorTable& t, const std::vector<double>& F, const char* what) {
  FRDP_THROW_UNLESS(static_cast<std::int64_t>(F.size()) == t.num_nodes() + 2,
                    Str(what, ": value array has ", F.size(), " entries, expected ",
                        t.num_nodes() + 2, " (nodes + 2 sinks)"));
}

}  // namespace

ResidualResult RecomputeResidual(const SuccessorTable& t, double gamma,
                                 const std::vector<double>& F, Semantics sem,
                                 const std::vector<std::int32_t>* policy) {
  RequireValues(t, F, "residual");
  ResidualResult r;
  const double eps = RoundingEpsilon(t.stencil_size());
  for (std::int64_t i = 0; i < t.num_nodes(); ++i) {
    r.max_abs = std::max(r.max_abs, std::abs(F[i]));
    if (t.kind(i) == NodeKind::kGoal && F[i] != 1.0) ++r.terminal_mismatch;
    if (t.kind(i) == NodeKind::kViolation && F[i] != -1.0) ++r.terminal_mismatch;
  }
  const FreeNodes& free = t.free_nodes();
  double res = 0;
  std::int64_t worst = -1;
#pragma omp parallel
  {
    double my = 0;
    std::int64_t my_worst = -1;
#pragma omp for schedule(static) nowait
    for (std::int64_t w = 0; w < free.words(); ++w) {
      free.ForEachInWord(w, [&](std::int64_t i) {
        const double d = std::abs(Bellman(t, gamma, F.data(), i, sem, policy) - F[i]);
        if (d > my || my_worst < 0) {
          my = std::max(my, d);
          my_worst = i;
        }
      });
    }
    // The largest residual, ties to the smallest node index: the same node for any thread
    // count and schedule.
#pragma omp critical
    if (my_worst >= 0 && (worst < 0 || my > res || (my == res && my_worst < worst))) {
      res = my;
      worst = my_worst;
    }
  }
  r.residual = res;
  r.worst_node = worst;
  // |fl(D F) - F| computed ≥ |D F - F| exact - ε - (rounding of the difference, ≤ u·2).
  r.residual_upper = res + eps + 2 * DBL_EPSILON;
  r.bound = r.residual_upper / (1 - gamma);
  return r;
}

IntervalResult CertifyIntervals(const SuccessorTable& t, double gamma, const std::vector<double>& F,
                                Semantics sem, const IntervalOptions& opt,
                                const std::vector<std::int32_t>* policy) {
  RequireValues(t, F, "interval iteration");
  FRDP_THROW_UNLESS(gamma > 0 && gamma < 1, Str("gamma must be in (0, 1), got ", gamma));
  IntervalResult iv;
  const double eps = RoundingEpsilon(t.stencil_size());
  const ResidualResult rr = RecomputeResidual(t, gamma, F, sem, policy);
  // β = (r⁺ + 3ε)/(1-γ) with r⁺ ≥ the exact residual: then D*L_0 - L_0 ≥ (1-γ)β - r ≥ 3ε, so
  // the numerical test fl(D*L_0) - ε ≥ L_0 below has a margin of ε (relative 1e-12 extra
  // covers the rounding of β itself).
  iv.beta = (rr.residual_upper + 3 * eps) / (1 - gamma) * (1 + 1e-12);
  iv.L = t.InitialValues();
  iv.U = iv.L;
  for (std::int64_t i : t.free_nodes()) {
    iv.L[i] = std::max(-1.0, F[i] - iv.beta);
    iv.U[i] = std::min(1.0, F[i] + iv.beta);
  }
  // Clipping to [-1, 1] is sound: F* ∈ [-1, 1]. Verify D*L_0 ≥ L_0 and D*U_0 ≤ U_0 soundly:
  // fl(D*L_0) - ε ≥ L_0 and fl(D*U_0) + ε ≤ U_0.
  const std::int64_t nf = static_cast<std::int64_t>(t.free_nodes().size());
  std::int64_t bad = 0;
  const FreeNodes& free = t.free_nodes();
#pragma omp parallel for schedule(static) reduction(+ : bad)
  for (std::int64_t w = 0; w < free.words(); ++w) {
    free.ForEachInWord(w, [&](std::int64_t i) {
      if (Bellman(t, gamma, iv.L.data(), i, sem, policy) - eps < iv.L[i]) ++bad;
      if (Bellman(t, gamma, iv.U.data(), i, sem, policy) + eps > iv.U[i]) ++bad;
    });
  }
  iv.bracket_violations = bad;
  iv.bracket_verified = bad == 0;
  // Tightening sweeps (Jacobi). Sound whether or not the bracket check held only if it held;
  // if not, the initial bracket is not known to contain F*, and neither are later ones,
  // so we do not sweep (the check reports the failure).
  // The sweeps' fixed point has U - L = 2ε/(1-γ) (each sweep adds ε per side and contracts by γ).
  const double target = opt.target_width > 0 ? opt.target_width : 4 * eps / (1 - gamma);
  // A Jacobi sweep's new values, one per free node (terminal values never change).
  std::vector<double> L2(nf), U2(nf);
  auto width = [&]() {
    double w = 0;
    for (std::int64_t i : t.free_nodes()) w = std::max(w, iv.U[i] - iv.L[i]);
    return w;
  };
  iv.max_width = width();
  if (iv.bracket_verified) {
    std::int64_t last_open = -1;  // undecided free nodes after the previous sweep
    for (int s = 0; s < opt.max_sweeps && iv.max_width > target; ++s) {
      double w = 0;
      std::int64_t open = 0;  // free nodes whose sign is still undecided
#pragma omp parallel for schedule(static) reduction(max : w) reduction(+ : open)
      for (std::int64_t word = 0; word < free.words(); ++word) {
        free.ForEachInWordRanked(word, [&](std::int64_t k, std::int64_t i) {
          L2[k] = std::max(iv.L[i], Bellman(t, gamma, iv.L.data(), i, sem, policy) - eps);
          U2[k] = std::min(iv.U[i], Bellman(t, gamma, iv.U.data(), i, sem, policy) + eps);
          w = std::max(w, U2[k] - L2[k]);
          open += L2[k] <= 0 && U2[k] > 0;
        });
      }
#pragma omp parallel for schedule(static)
      for (std::int64_t word = 0; word < free.words(); ++word) {
        free.ForEachInWordRanked(word, [&](std::int64_t k, std::int64_t i) {
          iv.L[i] = L2[k];
          iv.U[i] = U2[k];
        });
      }
      ++iv.sweeps;
      const double prev = iv.max_width;
      iv.max_width = w;
      if (w > prev * (1 - 1e-3)) break;  // at the rounding floor: no more progress
      // Once a sweep decides no further sign (none left, or only nodes such as unreachable
      // ones, F* = 0, that no sweep decides), later sweeps only tighten the error.
      if (opt.until_decided && (open == 0 || open == last_open)) break;
      last_open = open;
    }
  }
  for (std::int64_t i = 0; i < t.num_nodes(); ++i) {
    if (iv.L[i] > 0) {
      ++iv.certain_fr;
    } else if (iv.U[i] <= 0) {
      ++iv.certain_not_fr;
      if (iv.U[i] < 0) ++iv.certain_infeasible;
    } else {
      ++iv.undecided;
    }
    iv.max_deviation = std::max({iv.max_deviation, F[i] - iv.L[i], iv.U[i] - F[i]});
  }
  if (!iv.bracket_verified) {
    // Nothing is certified.
    iv.undecided = t.num_nodes();
    iv.certain_fr = iv.certain_not_fr = iv.certain_infeasible = 0;
  }
  return iv;
}

StencilCheck CheckStencils(const SuccessorTable& t) {
  const int K = t.stencil_size(), A = t.num_actions();
  const std::int64_t values = t.num_nodes() + 2;
  const double tol = 4.0 * K * DBL_EPSILON;
  const FreeNodes& free = t.free_nodes();
  StencilCheck c;
  std::int64_t pairs = 0, bad_index = 0, bad_weight = 0, bad_sum = 0, worst = -1;
  double max_err = 0;
#pragma omp parallel reduction(+ : pairs, bad_index, bad_weight, bad_sum) reduction(max : max_err)
  {
    std::vector<std::int32_t> idx(K);
    std::vector<double> w(K);
#pragma omp for schedule(dynamic, 256)
    for (std::int64_t word = 0; word < free.words(); ++word)
      free.ForEachInWord(word, [&](std::int64_t i) {
        for (int a = 0; a < A; ++a) {
          t.PairStencil(i, a, idx.data(), w.data());
          ++pairs;
          bool index_ok = true, weight_ok = true;
          double sum = 0;
          for (int k = 0; k < K; ++k) {
            index_ok = index_ok && idx[k] >= 0 && idx[k] < values;
            weight_ok = weight_ok && std::isfinite(w[k]) && w[k] >= 0;
            sum += w[k];
          }
          const double err = std::abs(sum - 1);
          max_err = std::max(max_err, std::isfinite(err) ? err : 1.0);
          const bool sum_ok = err <= tol;
          bad_index += !index_ok;
          bad_weight += !weight_ok;
          bad_sum += !sum_ok;
          if (!(index_ok && weight_ok && sum_ok)) {
#pragma omp critical(frdp_stencil_worst)
            if (worst < 0 || i < worst) worst = i;
          }
        }
      });
  }
  c.pairs = pairs;
  c.bad_index = bad_index;
  c.bad_weight = bad_weight;
  c.bad_sum = bad_sum;
  c.max_sum_error = max_err;
  c.worst_node = worst;
  return c;
}

ContractionResult CheckContraction(const SuccessorTable& t, double gamma,
                                   const std::vector<double>& F,
                                   const std::vector<std::int32_t>& policy, Semantics sem,
                                   int pairs, std::uint64_t seed) {
  RequireValues(t, F, "contraction");
  ContractionResult c;
  std::mt19937_64 rng(seed);
  std::uniform_real_distribution<double> unit(-1.0, 1.0);
  const double eps = RoundingEpsilon(t.stencil_size());
  std::vector<double> F1, F2, D1, D2;
  // D* by the column sweep where the solve's default kernel is it (the operator that made F;
  // on quad-hover-safe-21 the scalar D* took most of this check's 295 s), D^π by the scalar
  // operator. Four node arrays either way: D^π first, then D* with D1, D2 holding the
  // columns of F1 (then F2) and their image, which is written back into F1 (then F2).
  std::optional<ColumnSweep> cs;
  if (ColumnSweep::PreferredByDefault(t)) cs.emplace(t, sem);
  c.kernel = cs ? "columns" : "scalar";
  // ‖D1 - D2‖∞ over the nodes; ratio and excess of one operator.
  auto record = [&](const std::vector<double>& a, const std::vector<double>& b, double dist,
                    double* max_ratio) {
    double dd = 0;
    for (std::int64_t i = 0; i < t.num_nodes(); ++i) dd = std::max(dd, std::abs(a[i] - b[i]));
    *max_ratio = std::max(*max_ratio, dd / dist);
    c.max_excess = std::max(c.max_excess, dd - gamma * dist - 2 * eps);
  };
  for (int p = 0; p < pairs; ++p) {
    F1 = t.InitialValues();
    F2 = F1;
    // Even pairs: independent uniform values; odd pairs: F plus perturbations of size 10^-p.
    const double scale = std::pow(10.0, -(p / 2) - 1);
    for (std::int64_t i : t.free_nodes()) {
      if (p % 2 == 0) {
        F1[i] = unit(rng);
        F2[i] = unit(rng);
      } else {
        F1[i] = std::clamp(F[i] + scale * unit(rng), -1.0, 1.0);
        F2[i] = std::clamp(F[i] + scale * unit(rng), -1.0, 1.0);
      }
    }
    double dist = 0;
    for (std::int64_t i : t.free_nodes()) dist = std::max(dist, std::abs(F1[i] - F2[i]));
    if (dist == 0) continue;
    ApplyFrOperator(t, gamma, policy, F1, D1, sem);
    ApplyFrOperator(t, gamma, policy, F2, D2, sem);
    record(D1, D2, dist, &c.max_ratio_policy);
    if (!cs) {
      ApplyRiskyBellman(t, gamma, F1, D1, sem);
      ApplyRiskyBellman(t, gamma, F2, D2, sem);
      record(D1, D2, dist, &c.max_ratio_bellman);
    } else {
      D1.resize(std::max<std::size_t>(D1.size(), cs->column_values()));
      D2.resize(std::max<std::size_t>(D2.size(), cs->column_values()));
      for (std::vector<double>* Fk : {&F1, &F2}) {  // F1, then F2 replaced by its image
        cs->ToColumns(Fk->data(), D1.data());
        cs->Jacobi(gamma, D1.data(), D2.data());
        cs->FromColumns(D2.data(), Fk->data());
      }
      record(F1, F2, dist, &c.max_ratio_bellman);
    }
    ++c.pairs;
  }
  if (c.pairs == 0) c.max_excess = 0;
  return c;
}

InvarianceResult CheckInvariance(const SuccessorTable& t, const std::vector<double>& Fpi,
                                 const std::vector<std::int32_t>& policy, Semantics sem,
                                 double zero_tol) {
  RequireValues(t, Fpi, "invariance");
  InvarianceResult r;
  const double eps = RoundingEpsilon(t.stencil_size());
  std::vector<std::int32_t> sidx(t.stencil_size());
  std::vector<double> sw(t.stencil_size());
  for (std::int64_t i : t.free_nodes()) {
    if (!(Fpi[i] > zero_tol)) continue;
    ++r.region_nodes;
    const int a = policy[i];
    const double q = QValue(t, Fpi.data(), i, a, sem);
    if (q < r.min_q) {
      r.min_q = q;
      r.worst_node = i;
    }
    if (!(q > eps)) ++r.violations;
    t.PairStencil(i, a, sidx.data(), sw.data());
    for (int k = 0; k < t.stencil_size(); ++k) {
      const std::int32_t j = sidx[k];
      if (sw[k] <= 0) continue;
      const bool inside =
          j == t.goal_sink() ||
          (j < t.num_nodes() && (t.kind(j) == NodeKind::kGoal || Fpi[j] > zero_tol));
      if (!inside) {
        ++r.support_leaks;
        break;
      }
    }
  }
  return r;
}

GreedyResult CheckGreedy(const SuccessorTable& t, const std::vector<double>& F,
                         const std::vector<std::int32_t>& policy, Semantics sem) {
  RequireValues(t, F, "greedy");
  GreedyResult g;
  const double eps = RoundingEpsilon(t.stencil_size());
  for (std::int64_t i : t.free_nodes()) {
    const int a = policy[i];
    if (a < 0 || a >= t.num_actions()) {
      ++g.bad_index;
      continue;
    }
    const double best = MaxQ(t, F.data(), i, sem, nullptr);
    const double gap = best - QValue(t, F.data(), i, a, sem);
    if (gap > g.max_gap) {
      g.max_gap = gap;
      g.worst_node = i;
    }
    if (gap > 2 * eps) ++g.not_greedy;
  }
  return g;
}

Interval WilsonInterval(std::int64_t k, std::int64_t n, double z) {
  if (n <= 0) return {0, 1};
  const double p = static_cast<double>(k) / n, z2 = z * z, nn = static_cast<double>(n);
  const double denom = 1 + z2 / nn;
  const double centre = (p + z2 / (2 * nn)) / denom;
  const double half = z * std::sqrt(p * (1 - p) / nn + z2 / (4 * nn * nn)) / denom;
  // At k = 0 (k = n) the lower (upper) end is exactly 0 (1); do not let rounding move it.
  return {k == 0 ? 0.0 : std::max(0.0, centre - half), k == n ? 1.0 : std::min(1.0, centre + half)};
}

}  // namespace frdp::verify
