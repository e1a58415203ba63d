#include "verify/acc_exact.h"

#include <algorithm>
#include <cmath>

namespace frdp::verify {

bool AccFeasibleContinuous(double ds, double dv, const AccParams& p) {
  return std::abs(ds) <= p.ds_max && std::abs(ds + dv * std::abs(dv) / (2 * p.u_max)) <= p.ds_max;
}

double AccBrakingMargin(double ds, double dv, const AccParams& p) {
  return p.ds_max - std::abs(ds + dv * std::abs(dv) / (2 * p.u_max));
}

bool AccFeasibleDiscrete(double ds, double dv, const AccParams& p) {
  if (std::abs(ds) > p.ds_max) return false;
  // Mirror Δv < 0 onto Δv > 0 (the problem is symmetric under x → -x).
  if (dv < 0) {
    ds = -ds;
    dv = -dv;
  }
  const double tstar = dv / p.u_max;  // apex of Δs(t) = Δs + Δv t - u_max t²/2
  const double k0 = std::floor(tstar / p.dt);
  double peak = ds;  // k = 0
  for (double k : {k0, k0 + 1}) {
    if (k < 0) continue;
    const double t = k * p.dt;
    peak = std::max(peak, ds + dv * t - p.u_max * t * t / 2);
  }
  return peak <= p.ds_max;
}

int AccMinSteps(double ds, double dv, const AccParams& p, int k_max) {
  const double a = p.goal_ds, b = p.goal_dv;
  if (std::abs(ds) <= a && std::abs(dv) <= b) return 0;
  const int M = p.num_actions - 1;
  const double q = p.u_max / M, dt = p.dt;
  const double slack = 1e-9;
  for (int k = 1; k <= k_max; ++k) {
    // T range from |Δv_k| ≤ b: Δv - dt q (2T - kM) ∈ [-b, b].
    const double c = 2 * dt * q;
    const double t_lo = std::ceil((dv - b + dt * q * k * M) / c - slack);
    const double t_hi = std::floor((dv + b + dt * q * k * M) / c + slack);
    const double T_min = std::max(0.0, t_lo), T_max = std::min(double(k) * M, t_hi);
    for (double T = T_min; T <= T_max; T += 1) {
      // Greedy extremes of S = Σ (k - j - 1/2) n_j with Σ n_j = T, 0 ≤ n_j ≤ M:
      // the largest puts full blocks on j = 0, 1, ..., the smallest on j = k-1, k-2, ....
      const double full = std::floor(T / M), rest = T - full * M;
      // Σ_{j<f} (k - j - 1/2) = f k - f²/2 ; coefficient of block j is k - j - 1/2.
      const double s_max = M * (full * k - full * full / 2) + rest * (k - full - 0.5);
      const double s_min = M * (full * full / 2) + rest * (full + 0.5);
      // |Δs_k| ≤ a: Δs + k dt Δv + dt² q M k²/2 - 2 dt² q S ∈ [-a, a].
      const double base = ds + k * dt * dv + dt * dt * q * M * k * k / 2.0;
      const double d = 2 * dt * dt * q;
      const double s_lo = (base - a) / d, s_hi = (base + a) / d;
      // S ∈ s_min + ℤ within [s_min, s_max] ∩ [s_lo, s_hi].
      const double lo = std::max(s_min, s_min + std::ceil(s_lo - s_min - slack));
      const double hi = std::min(s_max, s_hi + slack * std::max(1.0, std::abs(s_hi)));
      if (lo <= hi) return k;
    }
  }
  return -1;
}

}  // namespace frdp::verify
