#include <omp.h>

#include <algorithm>
#include <chrono>
#include <cmath>
#include <random>

#include "common/error.h"
#include "sound/cell_image.h"
#include "verify/acc_exact.h"
#include "verify/check_parts.h"

namespace frdp::verify::parts {

AccParams AccParamsOf(const ParamSet& P) {
  AccParams p;
  p.u_max = P.Double("u_max");
  p.ds_max = P.Double("ds_max");
  p.dt = P.Double("dt");
  p.goal_ds = P.Double("goal_ds");
  p.goal_dv = P.Double("goal_dv");
  p.num_actions = static_cast<int>(P.Int("num_actions"));
  return p;
}

void VerifyAcc(const VerifyInputs& in, const VerifyOptions& opt, const std::vector<double>& F,
               double b_s, const SimulationResult* sim, Report& rep, json& summary) {
  const Grid& grid = *in.grid;
  const AccParams p = AccParamsOf(in.model->params());
  const double gamma = in.model->gamma();
  // On a graded grid areas are sums of node volumes (Grid::NodeVolume) and a "cell" is the
  // node's own width; on a uniform one count × cell volume, as always.
  const std::int64_t n_dv = grid.axis(1).n;
  const bool uniform = grid.uniform();
  const double cell = grid.cell_volume();
  double h_dv_max = 0;
  for (int j = 0; j < n_dv; ++j) h_dv_max = std::max(h_dv_max, grid.axis(1).node_width(j));
  auto area = [&](std::int64_t count, double volume_sum) {
    return uniform ? count * cell : volume_sum;
  };
  std::int64_t unsafe = 0, conservative = 0, cont_unsafe = 0, cont_conservative = 0,
               outside_band = 0;
  double unsafe_area = 0, conservative_area = 0, cont_area = 0;
  double worst_cells = 0;
  json worst = nullptr;
  std::vector<double> x(2);
  for (std::int64_t i = 0; i < grid.size(); ++i) {
    grid.Point(i, x.data());
    const bool fr = F[i] > b_s;
    const bool exact = AccFeasibleDiscrete(x[0], x[1], p);
    const bool cont = AccFeasibleContinuous(x[0], x[1], p);
    const double area = grid.NodeVolume(i);
    cont_unsafe += fr && !cont;
    cont_conservative += !fr && cont;
    if (fr != cont) cont_area += area;
    if (fr == exact) continue;
    (fr ? unsafe : conservative)++;
    (fr ? unsafe_area : conservative_area) += area;
    const double h_ds = grid.axis(0).node_width(static_cast<int>(i / n_dv));
    const double h_dv = grid.axis(1).node_width(static_cast<int>(i % n_dv));
    // Distance to the exact boundary in cells: the braking margin m(x) changes by at most
    // h_ds + |Δv| h_dv / u_max (+ h_dv²/2u) per cell, so |m| / that is a cell count.
    const double margin = std::abs(x[0]) > p.ds_max ? std::abs(x[0]) - p.ds_max
                                                    : std::abs(AccBrakingMargin(x[0], x[1], p));
    const double per_cell = h_ds + std::abs(x[1]) * h_dv / p.u_max + h_dv * h_dv / (2 * p.u_max);
    const double cells = margin / per_cell;
    if (cells > opt.band_cells) ++outside_band;
    if (cells > worst_cells) {
      worst_cells = cells;
      worst = NodeJson(grid, i);
      worst["F"] = F[i];
      worst["cells_from_boundary"] = cells;
    }
  }
  rep.Add(
      Make("acc_braking", outside_band == 0,
           Str("grid FR vs discrete-time braking condition: ", unsafe, " nodes FR but infeasible (",
               area(unsafe, unsafe_area), " m^2/s), ", conservative, " feasible but not FR (",
               area(conservative, conservative_area), " m^2/s); ", outside_band, " disagreements farther than ",
               opt.band_cells, " cells from the boundary (worst ", worst_cells, " cells)"),
           {{"unsafe_nodes", unsafe},
            {"unsafe_area", area(unsafe, unsafe_area)},
            {"conservative_nodes", conservative},
            {"conservative_area", area(conservative, conservative_area)},
            {"disagreement_area", area(unsafe + conservative, unsafe_area + conservative_area)},
            {"continuous_condition",
             {{"unsafe_nodes", cont_unsafe},
              {"conservative_nodes", cont_conservative},
              {"disagreement_area", area(cont_unsafe + cont_conservative, cont_area)}}},
            {"band_cells", opt.band_cells},
            {"outside_band", outside_band},
            {"worst", worst},
            {"area_unit", "m^2/s"}}));

  // Level sets {F ≥ γ^N} against exact minimum step counts N_min (a lower bound on the true
  // count, since the constraint is ignored along the way): the true F* ≤ γ^{N_min}.
  // Slack: in N steps the grid's interpolation can shift a value by one cell per step in
  // the worst case, but the claim "F ≥ γ^N" with N_min > N + slack is an optimistic error.
  // The default slack is the number of steps the fastest braking needs to cross one cell
  // of Δv plus one cell of Δs: h_dv/(u_max dt) + 1, h_dv the widest Δv cell (derived from
  // the grid and the action bound).
  const double slack =
      opt.level_slack_steps > 0 ? opt.level_slack_steps : std::ceil(h_dv_max / (p.u_max * p.dt)) + 1;
  json levels = json::array();
  std::int64_t optimistic_total = 0;
  const std::vector<double> lv = in.model->default_levels();
  std::vector<std::int64_t> grid_only(lv.size(), 0), exact_only(lv.size(), 0),
      grid_count(lv.size(), 0), exact_count(lv.size(), 0), optimistic(lv.size(), 0);
  std::vector<double> grid_only_area(lv.size(), 0), exact_only_area(lv.size(), 0);
  double sum_err = 0, max_fast = 0, max_slow = 0;
  std::int64_t compared = 0;
  const int k_max = 5000;
  for (std::int64_t i = 0; i < grid.size(); ++i) {
    grid.Point(i, x.data());
    const int nmin = AccMinSteps(x[0], x[1], p, k_max);
    if (F[i] > b_s && nmin >= 0 && in.table->kind(i) == NodeKind::kFree) {
      const double ngrid = std::log(F[i]) / std::log(gamma);
      sum_err += ngrid - nmin;
      max_fast = std::max(max_fast, nmin - ngrid);
      max_slow = std::max(max_slow, ngrid - nmin);
      ++compared;
    }
    for (size_t k = 0; k < lv.size(); ++k) {
      const double N = std::log(lv[k]) / std::log(gamma);  // {F ≥ ℓ} = {steps ≤ N}
      const bool g = F[i] >= lv[k];
      const bool e = nmin >= 0 && nmin <= N && AccFeasibleDiscrete(x[0], x[1], p);
      grid_count[k] += g;
      exact_count[k] += e;
      grid_only[k] += g && !e;
      exact_only[k] += e && !g;
      if (g != e) (g ? grid_only_area : exact_only_area)[k] += grid.NodeVolume(i);
      if (g && !(nmin >= 0 && nmin <= N + slack)) ++optimistic[k];
    }
  }
  for (size_t k = 0; k < lv.size(); ++k) {
    optimistic_total += optimistic[k];
    levels.push_back({{"level", lv[k]},
                      {"N", std::log(lv[k]) / std::log(gamma)},
                      {"grid_nodes", grid_count[k]},
                      {"exact_lower_bound_nodes", exact_count[k]},
                      {"grid_only_area", area(grid_only[k], grid_only_area[k])},
                      {"exact_only_area", area(exact_only[k], exact_only_area[k])},
                      {"optimistic_beyond_slack", optimistic[k]}});
  }
  rep.Add(
      Make("acc_level_sets", optimistic_total == 0,
           Str("{F >= gamma^N} vs exact minimum steps (integer reachability, constraint-free "
               "lower bound): ",
               optimistic_total, " level-set nodes claim N steps where more than N + ", slack,
               " are needed; grid steps - exact steps: mean ", compared ? sum_err / compared : 0.0,
               ", grid faster by up to ", max_fast, ", slower by up to ", max_slow),
           {{"levels", levels},
            {"slack_steps", slack},
            {"compared_nodes", compared},
            {"mean_step_error", compared ? sum_err / compared : 0.0},
            {"max_grid_faster_steps", max_fast},
            {"max_grid_slower_steps", max_slow}}));
  summary["acc"] = {{"unsafe_area", area(unsafe, unsafe_area)},
                    {"conservative_area", area(conservative, conservative_area)}};

  // The simulation against the exact condition: no action sequence saves a start that
  // violates the discrete-time braking condition, so a simulated success from such a start
  // would be a bug in the simulation (or in the condition).
  if (sim) {
    std::int64_t impossible = 0, successes = 0, infeasible_starts = 0;
    for (const ClassResult* c : {&sim->claimed_fr, &sim->claimed_infeasible, &sim->boundary})
      for (const Trajectory& tr : c->runs) {
        const bool exact = AccFeasibleDiscrete(tr.x0[0], tr.x0[1], p);
        infeasible_starts += !exact;
        if (tr.outcome != Outcome::kGoal) continue;
        ++successes;
        impossible += !exact;
      }
    rep.Add(Make("acc_simulation_consistency", impossible == 0,
                 Str(impossible, " of ", successes,
                     " simulated successes start outside the exact discrete-time feasible set (",
                     infeasible_starts, " simulated starts are outside it)"),
                 {{"impossible_successes", impossible},
                  {"successes", successes},
                  {"exactly_infeasible_starts", infeasible_starts}}));
  }
}

// sound_acc_exact: inner ⊆ the exact discrete braking set ⊆ outer at every cell's corners,
// centre and seeded interior points, and the inner N ≥ the exact minimum step count at the
// centre and the seeded points.
void VerifyAccBracket(const VerifyInputs& in, const VerifyOptions& opt, Report& rep,
                      json& summary) {
  const auto start = std::chrono::steady_clock::now();
  const Grid& g = *in.grid;
  const AccParams p = AccParamsOf(in.model->params());
  constexpr int kRandom = 2;
  std::int64_t in_points = 0, in_steps = 0, out_points = 0, in_infeasible = 0, in_too_fast = 0,
               out_feasible = 0;
  std::int64_t first = -1;
#pragma omp parallel reduction(+ : in_points, in_steps, out_points, in_infeasible, in_too_fast, \
                                   out_feasible)
  {
    std::vector<double> lo(2), hi(2), x(2);
    std::uniform_real_distribution<double> U(0, 1);
#pragma omp for schedule(dynamic, 256)
    for (std::int64_t c = 0; c < g.size(); ++c) {
      const int N = in.inner[c], M = in.outer[c];
      if (N < 0 && M >= 0) continue;  // undecided
      std::mt19937_64 rng(opt.seed + static_cast<std::uint64_t>(c));
      sound::CellBox(g, c, lo.data(), hi.data());
      bool bad = false;
      for (int k = 0; k < 4 + 1 + kRandom; ++k) {
        if (k < 4) {
          x[0] = (k & 1) ? hi[0] : lo[0];
          x[1] = (k & 2) ? hi[1] : lo[1];
        } else if (k == 4) {
          x[0] = 0.5 * (lo[0] + hi[0]);
          x[1] = 0.5 * (lo[1] + hi[1]);
        } else {
          x[0] = lo[0] + (hi[0] - lo[0]) * U(rng);
          x[1] = lo[1] + (hi[1] - lo[1]) * U(rng);
        }
        const bool feasible = AccFeasibleDiscrete(x[0], x[1], p);
        if (N >= 0) {
          ++in_points;
          // The step bound at the centre and the seeded points (its search costs ~N steps).
          const bool steps = feasible && k >= 4;
          const int kmin = steps ? AccMinSteps(x[0], x[1], p, N) : 0;
          in_infeasible += !feasible;
          in_steps += steps;
          in_too_fast += steps && kmin < 0;
          bad = bad || !feasible || kmin < 0;
        } else {
          ++out_points;
          out_feasible += feasible;
          bad = bad || feasible;
        }
      }
      if (bad) {
#pragma omp critical(sound_acc_first)
        if (first < 0 || c < first) first = c;
      }
    }
  }
  const bool ok = in_infeasible + in_too_fast + out_feasible == 0 && in_points > 0;
  rep.Add(Make("sound_acc_exact", ok,
               Str("inner ⊆ exact discrete braking set ⊆ outer at ", in_points,
                   " points of inner cells and ", out_points,
                   " of cells outside the outer region (corners, centre, ", kRandom, " seeded): ",
                   in_infeasible, " inner points infeasible, ", in_too_fast, " of ", in_steps,
                   " (centres and seeded points) that need more than the cell's N steps, ",
                   out_feasible, " feasible points outside the outer region"),
               {{"inner_points", in_points},
                {"inner_points_step_bound_checked", in_steps},
                {"outside_points", out_points},
                {"inner_infeasible", in_infeasible},
                {"inner_beyond_N_steps", in_too_fast},
                {"outside_feasible", out_feasible},
                {"first_bad_cell", NodeJson(g, first)},
                {"seconds", SecondsSince(start)}}));
  summary["sound_acc_exact"] = {{"violations", in_infeasible + in_too_fast + out_feasible}};
}

}  // namespace frdp::verify::parts
