#include "verify/simulate.h"

#include <omp.h>

#include <algorithm>
#include <array>
#include <chrono>
#include <cmath>
#include <random>

#include "common/error.h"
#include "common/progress.h"
#include "grid/cells.h"

namespace frdp::verify {

nlohmann::json ClassResult::ToJson(const std::vector<std::string>& axis_names, int worst,
                                   bool fr_claim) const {
  nlohmann::json j = {{"samples", runs.size()},    {"draws", draws},
                      {"horizon_steps", horizon},  {"reached_goal", reached},
                      {"violated", violated},      {"left_box", left_box},
                      {"timed_out", timed_out},    {"fraction_reached", fraction()},
                      {"wilson95", {ci.lo, ci.hi}}};
  if (between) j["violated_between_samples"] = violated_between;
  // Counterexamples: claims that the simulation contradicts, most confident claim first.
  std::vector<const Trajectory*> bad;
  for (const Trajectory& r : runs)
    if ((r.outcome == Outcome::kGoal) != fr_claim) bad.push_back(&r);
  std::sort(bad.begin(), bad.end(), [&](const Trajectory* a, const Trajectory* b) {
    return fr_claim ? a->claimed_F > b->claimed_F : a->claimed_F < b->claimed_F;
  });
  nlohmann::json ce = nlohmann::json::array();
  for (int k = 0; k < std::min<int>(worst, bad.size()); ++k) {
    nlohmann::json x0, xe;
    for (size_t d = 0; d < axis_names.size(); ++d) {
      x0[axis_names[d]] = bad[k]->x0[d];
      xe[axis_names[d]] = bad[k]->x_end[d];
    }
    ce.push_back({{"x0", x0},
                  {"claimed_F", bad[k]->claimed_F},
                  {"outcome", ToString(bad[k]->outcome)},
                  {"steps", bad[k]->steps},
                  {"x_end", xe}});
  }
  j["counterexamples"] = ce;
  j["counterexamples_total"] = bad.size();
  // Where the counterexamples lie: the samples split into four equal-count bins along each
  // axis (and along the claimed F), with the counterexamples in each.
  std::vector<std::string> keys = axis_names;
  keys.push_back("claimed_F");
  nlohmann::json by = nlohmann::json::object();
  for (std::size_t d = 0; d < keys.size() && !runs.empty(); ++d) {
    auto value = [&](const Trajectory& r) { return d < axis_names.size() ? r.x0[d] : r.claimed_F; };
    std::vector<std::size_t> order(runs.size());
    for (std::size_t i = 0; i < order.size(); ++i) order[i] = i;
    std::stable_sort(order.begin(), order.end(), [&](std::size_t a, std::size_t b) {
      return value(runs[a]) < value(runs[b]);
    });
    nlohmann::json bins = nlohmann::json::array();
    const std::size_t n = order.size(), parts = std::min<std::size_t>(4, n);
    for (std::size_t q = 0; q < parts; ++q) {
      const std::size_t lo = q * n / parts, hi = (q + 1) * n / parts;
      std::int64_t against = 0;
      for (std::size_t i = lo; i < hi; ++i)
        against += (runs[order[i]].outcome == Outcome::kGoal) != fr_claim;
      bins.push_back({{"from", value(runs[order[lo]])},
                      {"to", value(runs[order[hi - 1]])},
                      {"samples", hi - lo},
                      {"counterexamples", against},
                      {"fraction", double(against) / double(hi - lo)}});
    }
    by[keys[d]] = bins;
  }
  j["counterexamples_by_quartile"] = by;
  return j;
}

namespace {

enum class SampleClass { kClaimedFr, kClaimedInfeasible, kBoundary };

// One closed-loop trajectory from x0 under `controller`, until the first terminal
// successor or `horizon` steps.
Trajectory Simulate(control::Controller& controller, int n, const double* x0, double claimed,
                    int horizon) {
  Trajectory tr;
  tr.x0.assign(x0, x0 + n);
  tr.claimed_F = claimed;
  std::vector<double> x(x0, x0 + n), next(n);
  for (int step = 0; step < horizon; ++step) {
    const control::ControlStep s = controller.Act(x.data(), next.data());
    x.swap(next);
    tr.steps = step + 1;
    if (s.terminal != control::kNotTerminal) {
      tr.outcome = s.terminal;
      break;
    }
  }
  tr.x_end = x;
  return tr;
}

}  // namespace

SimulationResult SimulateClosedLoop(const ContinuousModel& model, const Grid& grid,
                                    const std::vector<double>& F,
                                    const std::vector<std::int32_t>& policy, double zero_tol,
                                    const SimulationOptions& opt) {
  const auto start = std::chrono::steady_clock::now();
  FRDP_THROW_UNLESS(opt.samples >= 1, Str("simulation samples must be >= 1, got ", opt.samples));
  FRDP_THROW_UNLESS(opt.horizon_factor > 0,
                    Str("horizon factor must be > 0, got ", opt.horizon_factor));
  FRDP_THROW_UNLESS(static_cast<std::int64_t>(F.size()) >= grid.size() &&
                        static_cast<std::int64_t>(policy.size()) == grid.size(),
                    "simulation: F or policy does not match the grid");
  const int n = grid.dim(), K = grid.stencil_size();
  const double gamma = model.gamma();
  SimulationResult res;
  res.policy = opt.policy;
  res.claimed_fr.name = "claimed_fr";
  res.claimed_infeasible.name = "claimed_infeasible";
  res.boundary.name = "boundary_band";

  // Seeded rejection sampling, uniform in the box, per class.
  std::mt19937_64 rng(opt.seed);
  std::vector<std::uniform_real_distribution<double>> coord;
  for (int d = 0; d < n; ++d) {
    const Axis& a = grid.axis(d);
    coord.emplace_back(a.lo, a.hi);
  }
  std::vector<std::int32_t> idx(K);
  std::vector<double> w(K), x(n);
  struct Pending {
    std::vector<double> x;
    double f;
    int side;  // CellSideAt of x, FR corners (claimed FR and claimed infeasible samples)
  };
  std::vector<Pending> pending[3];
  const auto is_fr = [&](std::int64_t i) { return F[i] > zero_tol; };
  const int want[3] = {opt.samples, std::max(1, opt.samples / 2), std::max(1, opt.samples / 2)};
  ClassResult* classes[3] = {&res.claimed_fr, &res.claimed_infeasible, &res.boundary};
  std::int64_t draws = 0;
  auto full = [&]() {
    for (int c = 0; c < 3; ++c)
      if (static_cast<int>(pending[c].size()) < want[c]) return false;
    return true;
  };
  const std::unique_ptr<ModelWorkspace> ws = model.NewWorkspace();
  while (!full() && draws < opt.max_draws) {
    ++draws;
    for (int d = 0; d < n; ++d) x[d] = coord[d](rng);
    if (model.Violates(x.data(), ws.get()) || model.InGoal(x.data(), ws.get())) continue;
    grid.Stencil(x.data(), idx.data(), w.data());
    double f = 0;
    bool any_fr = false, any_not = false;
    for (int k = 0; k < K; ++k) {
      f += w[k] * F[idx[k]];
      if (w[k] <= 0) continue;
      (F[idx[k]] > zero_tol ? any_fr : any_not) = true;
    }
    auto add = [&](int c) {
      if (static_cast<int>(pending[c].size()) < want[c])
        pending[c].push_back({x, f, c < 2 ? CellSideAt(grid, x.data(), is_fr) : 0});
      if (classes[c]->draws == 0 && static_cast<int>(pending[c].size()) == want[c])
        classes[c]->draws = draws;
    };
    if (f > zero_tol) add(0);
    if (f < -zero_tol) add(1);
    if (any_fr && any_not) add(2);
  }
  for (int c = 0; c < 3; ++c)
    if (classes[c]->draws == 0) classes[c]->draws = draws;

  // Horizons from the smallest positive claim (claimed-infeasible: the FR class's horizon).
  auto horizon_of = [&](const std::vector<Pending>& v) {
    double fmin = 1;
    for (const Pending& p : v)
      if (p.f > zero_tol) fmin = std::min(fmin, p.f);
    const double steps = opt.horizon_factor * std::log(fmin) / std::log(gamma);
    return static_cast<int>(std::min<double>(opt.max_steps, std::ceil(steps) + 1));
  };
  res.claimed_fr.horizon = horizon_of(pending[0]);
  res.claimed_infeasible.horizon = res.claimed_fr.horizon;
  res.boundary.horizon = horizon_of(pending[2]);

  Progress progress(false);
  std::int64_t integrations = 0;
  for (int c = 0; c < 3; ++c) {
    ClassResult& cr = *classes[c];
    const std::vector<Pending>& P = pending[c];
    cr.runs.resize(P.size());
    cr.between = opt.integrator.between.on && model.num_constraints() > 0;
#pragma omp parallel reduction(+ : integrations)
    {
      control::Controller controller(model, grid, F.data(), policy.data(), opt.policy,
                                     opt.integrator);
#pragma omp for schedule(dynamic, 1)
      for (std::int64_t s = 0; s < static_cast<std::int64_t>(P.size()); ++s) {
        cr.runs[s] = Simulate(controller, n, P[s].x.data(), P[s].f, cr.horizon);
        cr.runs[s].cell_side = P[s].side;
      }
      integrations += controller.integrations();
    }
    for (const Trajectory& t : cr.runs) {
      cr.reached += t.outcome == Outcome::kGoal;
      cr.violated += t.outcome == Outcome::kViolation || t.outcome == Outcome::kViolationBetween;
      cr.violated_between += t.outcome == Outcome::kViolationBetween;
      cr.left_box += t.outcome == Outcome::kLeftBox;
      cr.timed_out += t.outcome == Outcome::kTimeout;
    }
    cr.ci = WilsonInterval(cr.reached, static_cast<std::int64_t>(cr.runs.size()));
  }
  res.integrations = integrations;
  res.seconds = SecondsSince(start);
  return res;
}

}  // namespace frdp::verify
