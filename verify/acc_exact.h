// Exact answers for the ACC model (paper D.1), to compare a grid solution with.
//
// Dynamics d(Δs)/dt = Δv, d(Δv)/dt = -u, |u| ≤ u_max, constraint |Δs| ≤ ds_max.
//
// Continuous-time feasible set: full braking u = u_max·sign(Δv) brings Δv to 0 after
// |Δv|/u_max seconds, having moved Δv|Δv|/(2 u_max), so x is feasible iff
//   |Δs| ≤ ds_max  and  |Δs + Δv|Δv| / (2 u_max)| ≤ ds_max.
//
// Discrete-time feasible set (the grid's problem: u held over dt, constraint checked at
// the sample times k·dt, actions u_a = u_max (2a - (A-1))/(A-1), so ±u_max are actions).
// For Δv > 0, Δs_k = Δs + Δv·k dt - dt² Σ_{j<k} (k - j - 1/2) u_j, and every coefficient is
// positive, so full braking minimises every Δs_k at once and is optimal for the upper
// constraint. Under it Δs_k = Δs + Δv t_k - u_max t_k²/2 (t_k = k dt), a concave parabola
// with its apex at t* = Δv/u_max, so the sampled maximum is at the sample times next to t*:
//   max_k Δs_k = Δs + Δv²/(2 u_max) - u_max δ²/2,  δ = distance from t* to dt·ℤ≥0.
// x is discrete-time feasible iff |Δs| ≤ ds_max and that maximum (mirrored for Δv < 0) is
// ≤ ds_max. Afterwards |Δv| < u_max dt and the goal can be approached slowly, so (for goals
// inside the constraint) feasible = FR; leaving the Δv range of the box is impossible
// under braking.
//
// Minimum step counts to the goal box |Δs| ≤ a, |Δv| ≤ b (ignoring the constraint along
// the way, so a lower bound on the true count): with u_j = q m_j, q = u_max/(A-1),
// m_j = -(A-1) + 2 n_j, n_j ∈ {0..A-1},
//   Δv_k = Δv - dt q (2T - k(A-1)),                      T = Σ n_j,
//   Δs_k = Δs + k dt Δv - dt² q (-(A-1) k²/2 + 2 S),     S = Σ_j (k - j - 1/2) n_j.
// For fixed T, S takes every value in steps of 1 between the greedy minimum (units on the
// smallest coefficients) and maximum (on the largest): moving one unit between
// neighbouring steps changes S by exactly 1. So reachability after k steps is a small
// integer search over T, done exactly (up to a 1e-9 relative slack at ties).
#pragma once

#include <cstdint>
#include <vector>

namespace frdp::verify {

struct AccParams {
  double u_max = 1, ds_max = 10, dt = 0.1, goal_ds = 0.1, goal_dv = 0.1;
  int num_actions = 21;
};

/// |Δs| ≤ ds_max and |Δs + Δv|Δv|/(2 u_max)| ≤ ds_max.
bool AccFeasibleContinuous(double ds, double dv, const AccParams& p);
/// The sampled (discrete-time) braking condition above.
bool AccFeasibleDiscrete(double ds, double dv, const AccParams& p);
/// Signed braking margin ds_max - |Δs + Δv|Δv|/(2 u_max)| (≥ 0 ⇔ continuous-feasible when
/// |Δs| ≤ ds_max), in metres.
double AccBrakingMargin(double ds, double dv, const AccParams& p);
/// The smallest k ≤ k_max such that some action sequence puts x in the goal box at step k
/// (the constraint is not checked along the way); -1 if none. 0 if x is in the goal.
int AccMinSteps(double ds, double dv, const AccParams& p, int k_max);

}  // namespace frdp::verify
