// The checks of a `--semantics sound` run's bracket (sound/bracket.h): run_verify.h's list
// from sound_bracket to sound_outer_steps (sound_acc_exact is in acc_checks.cpp).
#include <omp.h>

#include <algorithm>
#include <chrono>
#include <cmath>
#include <limits>
#include <memory>
#include <random>

#include "common/error.h"
#include "sound/cell_image.h"
#include "verify/check_parts.h"

namespace frdp::verify::parts {
namespace {

// Seeded uniform samples of a union of cells (sound/cell_image.h's boxes): a cell with
// probability proportional to its clipped volume, then a uniform point of it.
class CellSampler {
 public:
  CellSampler(const Grid& grid, std::vector<std::int64_t> cells)
      : grid_(grid), cells_(std::move(cells)), lo_(grid.dim()), hi_(grid.dim()) {
    double sum = 0;
    for (std::int64_t c : cells_) {
      sum += sound::CellVolume(grid, c);
      cumulative_.push_back(sum);
    }
  }
  bool empty() const { return cells_.empty(); }
  std::int64_t cells() const { return static_cast<std::int64_t>(cells_.size()); }
  double volume() const { return cumulative_.empty() ? 0 : cumulative_.back(); }
  /// A point into x; returns its cell.
  std::int64_t Draw(std::mt19937_64& rng, double* x) {
    std::uniform_real_distribution<double> U(0, 1);
    const double v = U(rng) * volume();
    const std::size_t k = std::min<std::size_t>(
        std::upper_bound(cumulative_.begin(), cumulative_.end(), v) - cumulative_.begin(),
        cells_.size() - 1);
    sound::CellBox(grid_, cells_[k], lo_.data(), hi_.data());
    for (int d = 0; d < grid_.dim(); ++d) x[d] = lo_[d] + (hi_[d] - lo_[d]) * U(rng);
    return cells_[k];
  }

 private:
  const Grid& grid_;
  std::vector<std::int64_t> cells_;
  std::vector<double> cumulative_, lo_, hi_;
};

// The inner cell holding x with the least N (a point on a face lies in several cells), or
// −1 if none does; x inside the box (periodic axes wrapped).
std::int64_t InnerCellOf(const Grid& g, const std::vector<std::int32_t>& inner, const double* x) {
  const int n = g.dim();
  std::vector<sound::CellRange> r(n);
  std::int64_t total = 1;
  for (int d = 0; d < n; ++d) {
    r[d] = sound::CellsMet(g.axis(d), x[d], x[d]);
    if (r[d].count(g.axis(d)) == 0) return -1;
    total *= r[d].count(g.axis(d));
  }
  std::int64_t best = -1;
  for (std::int64_t t = 0; t < total; ++t) {
    std::int64_t c = 0, rest = t;
    for (int d = n - 1; d >= 0; --d) {
      const int cnt = r[d].count(g.axis(d)), an = g.axis(d).n;
      c += ((r[d].j0 + rest % cnt) % an + an) % an * g.stride(d);
      rest /= cnt;
    }
    if (inner[c] >= 0 && (best < 0 || inner[c] < inner[best])) best = c;
  }
  return best;
}

// How a closed loop under the inner controller ended.
enum class InnerEnd { kGoal, kViolation, kViolationBetween, kLeftBox, kLeftInner, kLate };
constexpr const char* kInnerEndName[] = {
    "goal",     "violation",         "violation_between_samples",
    "left_box", "left_inner_region", "over_step_bound"};

struct InnerRun {
  std::vector<double> x0, x_end;
  std::int64_t cell = -1;  // the start's cell
  int bound = 0, steps = 0;
  InnerEnd end = InnerEnd::kGoal;
};

// From x0 in inner cell `start`: while not in the goal, play the action of the least-N inner
// cell holding the state for its hold count, each step as `substeps` sub-steps with the
// constraints watched by root finding (flow's between-sample check) and the box checked at
// every sub-step end, g and the goal at every sample. The claim is the goal within N(start)
// steps with no violation.
InnerRun RunInner(const ContinuousModel& m, const Grid& g, const VerifyInputs& in, const double* x0,
                  std::int64_t start, int substeps, FlowIntegrator& flow, ModelWorkspace* ws) {
  const int n = g.dim();
  InnerRun r;
  r.x0.assign(x0, x0 + n);
  r.cell = start;
  r.bound = in.inner[start];
  std::vector<double> x(r.x0), y(n);
  const double h = m.dt() / substeps;
  auto finish = [&](InnerEnd e) {
    r.end = e;
    r.x_end = x;
    return r;
  };
  if (m.Violates(x.data(), ws)) return finish(InnerEnd::kViolation);
  if (m.InGoal(x.data(), ws)) return finish(InnerEnd::kGoal);
  for (;;) {
    const std::int64_t c = InnerCellOf(g, in.inner, x.data());
    if (c < 0 || in.inner_policy[c] < 0) return finish(InnerEnd::kLeftInner);
    const double* u = m.actions()[in.inner_policy[c]].data();
    for (int k = 0; k < in.inner_hold[c]; ++k) {
      for (int s = 0; s < substeps; ++s) {
        double t_hit = h;
        const bool met = flow.StepChecked(x.data(), u, h, y.data(), &t_hit);
        x.swap(y);
        if (met) return finish(InnerEnd::kViolationBetween);
        if (g.OutsideFace(x.data()) >= 0) return finish(InnerEnd::kLeftBox);
        g.Wrap(x.data());
      }
      ++r.steps;
      if (m.Violates(x.data(), ws)) return finish(InnerEnd::kViolation);
      if (m.InGoal(x.data(), ws)) return finish(InnerEnd::kGoal);
      if (r.steps >= r.bound) return finish(InnerEnd::kLate);
    }
  }
}

json PointJson(const std::vector<std::string>& names, const std::vector<double>& x) {
  json j;
  for (std::size_t d = 0; d < names.size(); ++d) j[names[d]] = x[d];
  return j;
}

// sound_bracket: the arrays' own invariants and result.json's counts.
void VerifyBracketArrays(const VerifyInputs& in, Report& rep) {
  const std::int64_t cells = in.grid->size();
  const int A = in.model->num_actions();
  std::int64_t inner = 0, outer = 0, not_in_outer = 0, m_above_n = 0, bad_policy = 0, bad_hold = 0,
               bad_value = 0, first = -1;
  for (std::int64_t c = 0; c < cells; ++c) {
    const int N = in.inner[c], M = in.outer[c], a = in.inner_policy[c], k = in.inner_hold[c];
    const std::int64_t before = not_in_outer + m_above_n + bad_policy + bad_hold + bad_value;
    inner += N >= 0;
    outer += M >= 0;
    bad_value += N < -1 || M < -1;
    if (N >= 0) {
      not_in_outer += M < 0;
      m_above_n += M > N;
    }
    // The controller: an action on every inner cell outside the goal (N > 0), none elsewhere.
    bad_policy += N > 0 ? (a < 0 || a >= A) : a != -1;
    bad_hold += a >= 0 ? (k < 1 || k > N) : k != 0;
    if (first < 0 && not_in_outer + m_above_n + bad_policy + bad_hold + bad_value > before)
      first = c;
  }
  const json& snd = in.result.at("sound");
  const std::int64_t stated_inner = snd.at("inner").at("cells").get<std::int64_t>(),
                     stated_outer = snd.at("outer").at("cells").get<std::int64_t>();
  const bool ok = not_in_outer + m_above_n + bad_policy + bad_hold + bad_value == 0 &&
                  inner == stated_inner && outer == stated_outer;
  rep.Add(
      Make("sound_bracket", ok,
           Str("inner.npy: ", inner, " cells (result.json: ", stated_inner, "), outer.npy: ", outer,
               " (", stated_outer, "); ", not_in_outer, " inner cells outside the outer region, ",
               m_above_n, " with M > N (need F <= gamma^M and F >= gamma^N), ", bad_policy,
               " with a wrong inner_policy entry, ", bad_hold, " with a wrong inner_hold entry, ",
               bad_value, " values below -1"),
           {{"inner_cells", inner},
            {"outer_cells", outer},
            {"stated_inner_cells", stated_inner},
            {"stated_outer_cells", stated_outer},
            {"inner_outside_outer", not_in_outer},
            {"outer_steps_above_inner_steps", m_above_n},
            {"bad_inner_policy", bad_policy},
            {"bad_inner_hold", bad_hold},
            {"bad_values", bad_value},
            {"first_bad_cell", NodeJson(*in.grid, first)}}));
}

// sound_inner_simulation.
void VerifyInnerSimulation(const VerifyInputs& in, const VerifyOptions& opt,
                           const std::vector<std::string>& names, Report& rep, json& summary) {
  const auto start = std::chrono::steady_clock::now();
  const auto& m = dynamic_cast<const ContinuousModel&>(*in.model);
  const Grid& g = *in.grid;
  std::vector<std::int64_t> cells;
  for (std::int64_t c = 0; c < g.size(); ++c)
    if (in.inner[c] > 0) cells.push_back(c);
  CellSampler sampler(g, cells);
  if (sampler.empty()) {
    rep.Add({"sound_inner_simulation", "not_applicable",
             "no inner cell outside the goal (N > 0) to sample", json::object()});
    return;
  }
  // Starts already in the goal prove nothing and are drawn again (counted).
  std::mt19937_64 rng(opt.seed);
  std::vector<std::vector<double>> x0;
  std::vector<std::int64_t> start_cell;
  std::int64_t draws = 0, in_goal = 0;
  {
    const std::unique_ptr<ModelWorkspace> ws = m.NewWorkspace();
    std::vector<double> x(g.dim());
    const std::int64_t cap =
        std::min<std::int64_t>(opt.simulation.max_draws, 1000LL * (opt.simulation.samples + 1));
    while (static_cast<int>(x0.size()) < opt.simulation.samples && draws < cap) {
      ++draws;
      const std::int64_t c = sampler.Draw(rng, x.data());
      if (m.InGoal(x.data(), ws.get()) && !m.Violates(x.data(), ws.get())) {
        ++in_goal;
        continue;
      }
      x0.push_back(x);
      start_cell.push_back(c);
    }
  }
  const int samples = static_cast<int>(x0.size());
  if (samples == 0) {
    rep.Add({"sound_inner_simulation",
             "not_applicable",
             Str("every one of ", draws, " states drawn in inner cells (N > 0) is in the goal"),
             {{"draws", draws}, {"started_in_goal", in_goal}}});
    return;
  }
  // The inner claim is tube safety: the constraints over the whole of every step.
  IntegratorOptions io = opt.simulation.integrator;
  const int substeps = io.between.substeps;
  io.between.on = true;
  io.between.substeps = 1;  // each sub-step of dt/substeps is one internal step at most
  std::vector<InnerRun> runs(samples);
  std::int64_t internal_steps = 0;
#pragma omp parallel reduction(+ : internal_steps)
  {
    FlowIntegrator flow(m, io);
    const std::unique_ptr<ModelWorkspace> ws = m.NewWorkspace();
#pragma omp for schedule(dynamic, 4)
    for (int s = 0; s < samples; ++s)
      runs[s] = RunInner(m, g, in, x0[s].data(), start_cell[s], substeps, flow, ws.get());
    internal_steps += flow.steps();
  }
  std::int64_t ends[6] = {0, 0, 0, 0, 0, 0};
  double max_ratio = 0;
  json bad = json::array();
  for (const InnerRun& r : runs) {
    ++ends[static_cast<int>(r.end)];
    if (r.end == InnerEnd::kGoal) {
      if (r.bound > 0) max_ratio = std::max(max_ratio, double(r.steps) / r.bound);
      continue;
    }
    if (static_cast<int>(bad.size()) < opt.simulation.worst)
      bad.push_back({{"x0", PointJson(names, r.x0)},
                     {"cell", NodeJson(g, r.cell)},
                     {"inner_steps_N", r.bound},
                     {"outcome", kInnerEndName[static_cast<int>(r.end)]},
                     {"steps", r.steps},
                     {"x_end", PointJson(names, r.x_end)}});
  }
  const std::int64_t reached = ends[0];
  const Interval ci = WilsonInterval(reached, samples);
  json outcomes = json::object();
  for (int e = 0; e < 6; ++e) outcomes[kInnerEndName[e]] = ends[e];
  const double seconds = SecondsSince(start);
  rep.Add(Make(
      "sound_inner_simulation", reached == samples,
      Str(reached, " of ", samples,
          " states sampled uniformly in inner cells (N > 0) outside the goal (", in_goal,
          " drawn in it were drawn again) reach the goal within their cell's N steps under "
          "the inner controller, constraints watched between samples (Wilson 95 % [",
          100 * ci.lo, ", ", 100 * ci.hi, "] %); ", samples - reached,
          " counterexamples; need all"),
      {{"samples", samples},
       {"draws", draws},
       {"drawn_in_goal", in_goal},
       {"inner_cells_sampled", sampler.cells()},
       {"inner_volume_sampled", sampler.volume()},
       {"reached_goal", reached},
       {"fraction_reached", double(reached) / samples},
       {"wilson95", {ci.lo, ci.hi}},
       {"outcomes", outcomes},
       {"max_steps_over_N", max_ratio},
       {"counterexamples", bad},
       {"controller",
        "the action of the least-N inner cell holding the state (inner_policy.npy), held for "
        "its inner_hold.npy steps"},
       {"constraint_semantics",
        Str("g and the goal at the sample times; h over each whole step (SUNDIALS root finding, "
            "internal steps <= dt/",
            substeps, "); the box at every dt/", substeps)},
       {"rtol", io.rtol},
       {"atol", io.atol},
       {"internal_steps", internal_steps},
       {"seed", opt.seed},
       {"seconds", seconds}}));
  summary["sound_inner_simulation"] = {{"fraction_reached", double(reached) / samples},
                                       {"wilson95", {ci.lo, ci.hi}},
                                       {"seconds", seconds}};
}

// Per cell outside the outer region (outer < 0): whether some test point of it is safe (the
// centre, the corners up to 4-D, kTestPoints seeded interior points), by the model's own
// pointwise constraints: cells wholly inside an obstacle are trivially not FR and are not
// sampled.
constexpr int kTestPoints = 8;
std::vector<char> SafeTestPoint(const ContinuousModel& m, const Grid& g,
                                const std::vector<std::int32_t>& outer, std::uint64_t seed) {
  const int n = g.dim();
  const int corners = n <= 4 ? 1 << n : 0;
  std::vector<char> safe(g.size(), 0);
#pragma omp parallel
  {
    const std::unique_ptr<ModelWorkspace> ws = m.NewWorkspace();
    std::vector<double> lo(n), hi(n), x(n);
    std::uniform_real_distribution<double> U(0, 1);
#pragma omp for schedule(dynamic, 256)
    for (std::int64_t c = 0; c < g.size(); ++c) {
      if (outer[c] >= 0) continue;
      sound::CellBox(g, c, lo.data(), hi.data());
      std::mt19937_64 rng(seed + static_cast<std::uint64_t>(c));
      for (int k = 0; k < 1 + corners + kTestPoints && !safe[c]; ++k) {
        for (int d = 0; d < n; ++d) {
          if (k == 0) {
            x[d] = 0.5 * (lo[d] + hi[d]);
          } else if (k <= corners) {
            x[d] = ((k - 1) >> d & 1) ? hi[d] : lo[d];
          } else {
            x[d] = lo[d] + (hi[d] - lo[d]) * U(rng);
          }
        }
        safe[c] = !m.Violates(x.data(), ws.get());
      }
    }
  }
  return safe;
}

// The witness search as the outer claims read: the sample semantics (the weaker claim, which
// the outer region must hold for), guided by their optimistic side, γ^M on outer cells and
// −1 outside.
WitnessOptions OuterSearchOptions(const VerifyOptions& opt) {
  WitnessOptions wo = opt.witness_search;
  wo.seed = opt.seed;
  wo.integrator = opt.simulation.integrator;
  wo.integrator.between.on = false;
  return wo;
}
std::vector<double> OuterGuide(const VerifyInputs& in) {
  std::vector<double> guide(in.grid->size());
  for (std::size_t c = 0; c < guide.size(); ++c)
    guide[c] = in.outer[c] >= 0 ? std::pow(in.model->gamma(), in.outer[c]) : -1.0;
  return guide;
}
void AddSearchOptions(const WitnessOptions& wo, json& d) {
  d["guide"] = "gamma^M on outer cells (outer.npy), -1 outside";
  d["constraint_semantics"] = "g at the sample times only (the outer claim's reading)";
  wo.Describe(d);
}

// sound_outer_witness.
void VerifyOuterWitness(const VerifyInputs& in, const VerifyOptions& opt,
                        const std::vector<std::string>& names, Report& rep, json& summary) {
  const auto start = std::chrono::steady_clock::now();
  const auto& m = dynamic_cast<const ContinuousModel&>(*in.model);
  const Grid& g = *in.grid;
  const int n = g.dim();
  // Outside the outer region (cells with a safe test point), and the band of those cells
  // with a face neighbour in it.
  const std::vector<char> safe = SafeTestPoint(m, g, in.outer, opt.seed);
  std::vector<std::int64_t> outside, band;
  std::int64_t unsafe_cells = 0;
  for (std::int64_t c = 0; c < g.size(); ++c) {
    if (in.outer[c] >= 0) continue;
    if (!safe[c]) {
      ++unsafe_cells;
      continue;
    }
    outside.push_back(c);
    bool next_to = false;
    for (int d = 0; d < n && !next_to; ++d) {
      const Axis& ax = g.axis(d);
      const int j = static_cast<int>(c / g.stride(d) % ax.n);
      for (int step : {-1, 1}) {
        int k = j + step;
        if (ax.periodic) k = (k + ax.n) % ax.n;
        if (k < 0 || k >= ax.n) continue;
        if (in.outer[c + (k - j) * g.stride(d)] >= 0) next_to = true;
      }
    }
    if (next_to) band.push_back(c);
  }
  if (outside.empty()) {
    rep.Add({"sound_outer_witness",
             "not_applicable",
             Str("no cell outside the outer region has a safe test point (", unsafe_cells,
                 " cells outside it, all unsafe at their centre, corners and ", kTestPoints,
                 " seeded points): nothing to disprove"),
             {{"cells_outside_unsafe", unsafe_cells}}});
    return;
  }
  CellSampler uniform(g, outside), near(g, band);
  const int total = std::max(1, opt.simulation.samples / 2);
  const int want_band = near.empty() ? 0 : total / 2, want_uniform = total - want_band;
  std::mt19937_64 rng(opt.seed + 1);
  const std::unique_ptr<ModelWorkspace> ws = m.NewWorkspace();
  std::vector<std::vector<double>> starts;
  std::vector<int> from_band;
  int got_class[2] = {0, 0};
  std::int64_t draws = 0, violating = 0, in_goal = 0;
  json goal_list = json::array();
  std::vector<double> x(n);
  for (int cls = 0; cls < 2; ++cls) {
    CellSampler& s = cls == 0 ? uniform : near;
    const int want = cls == 0 ? want_uniform : want_band;
    int& got = got_class[cls];
    const std::int64_t cap = std::min<std::int64_t>(opt.simulation.max_draws, 1000LL * (want + 1));
    for (std::int64_t tried = 0; got < want && tried < cap; ++tried) {
      ++draws;
      const std::int64_t c = s.Draw(rng, x.data());
      if (m.Violates(x.data(), ws.get())) {
        ++violating;
        continue;
      }
      ++got;
      if (m.InGoal(x.data(), ws.get())) {  // a safe goal state: F = 1 where the claim is F <= 0
        ++in_goal;
        if (static_cast<int>(goal_list.size()) < opt.simulation.worst)
          goal_list.push_back({{"x0", PointJson(names, x)}, {"cell", NodeJson(g, c)}});
        continue;
      }
      starts.push_back(x);
      from_band.push_back(cls);
    }
  }
  const WitnessOptions wo = OuterSearchOptions(opt);
  const WitnessSearch ws_result = SearchWitnesses(m, g, OuterGuide(in), starts, wo);
  std::int64_t found_band = 0;
  for (std::size_t i = 0; i < starts.size(); ++i)
    found_band += from_band[i] == 1 && ws_result.witnesses[i].found;
  const std::int64_t sampled = static_cast<std::int64_t>(starts.size()) + in_goal;
  const std::int64_t counter = ws_result.found + in_goal;
  const Interval ci = WilsonInterval(counter, sampled);
  json d = ws_result.ToJson(names, opt.simulation.worst);
  d["samples"] = sampled;
  d["samples_uniform_outside"] = got_class[0];
  d["samples_next_to_outer_region"] = got_class[1];
  d["cells_outside"] = uniform.cells();
  d["cells_outside_unsafe"] = unsafe_cells;
  d["cells_next_to_outer_region"] = near.cells();
  d["draws"] = draws;
  d["rejected_violating"] = violating;
  d["safe_in_goal"] = in_goal;
  d["safe_in_goal_states"] = goal_list;
  d["witnesses_found"] = ws_result.found;
  d["witnesses_found_next_to_outer_region"] = found_band;
  d["counterexamples"] = counter;
  d["wilson95"] = {ci.lo, ci.hi};
  AddSearchOptions(wo, d);
  d["seconds_total"] = SecondsSince(start);
  const bool ok = sampled > 0 && counter == 0;
  rep.Add(Make(
      "sound_outer_witness", ok,
      Str(counter, " of ", sampled, " safe states sampled outside the outer region (", got_class[0],
          " uniformly, ", got_class[1], " in its neighbouring cells) are FR: ", ws_result.found,
          " witnesses found (beam ", wo.beam, ", ", wo.horizon, " steps, ", wo.budget,
          " integrations per sample), ", in_goal, " in the goal (Wilson 95 % [", 100 * ci.lo, ", ",
          100 * ci.hi, "] %); need 0"),
      d));
  summary["sound_outer_witness"] = {
      {"counterexamples", counter}, {"samples", sampled}, {"seconds", SecondsSince(start)}};
}

// sound_outer_steps: F <= γ^M on an outer cell says no state of it reaches the goal in fewer
// than M steps. Safe states sampled in outer cells with M >= 1 (a cell by volume, a uniform
// point in it); a witness shorter than the start cell's M, or a start already in the goal,
// disproves the bound.
void VerifyOuterSteps(const VerifyInputs& in, const VerifyOptions& opt,
                      const std::vector<std::string>& names, Report& rep, json& summary) {
  const auto start = std::chrono::steady_clock::now();
  const auto& m = dynamic_cast<const ContinuousModel&>(*in.model);
  const Grid& g = *in.grid;
  std::vector<std::int64_t> cells;
  for (std::int64_t c = 0; c < g.size(); ++c)
    if (in.outer[c] >= 1) cells.push_back(c);
  CellSampler sampler(g, cells);
  if (sampler.empty()) {
    rep.Add({"sound_outer_steps", "not_applicable", "no outer cell with M >= 1 to sample",
             json::object()});
    return;
  }
  const int want = std::max(1, opt.simulation.samples / 4);
  std::mt19937_64 rng(opt.seed + 2);
  const std::unique_ptr<ModelWorkspace> ws = m.NewWorkspace();
  std::vector<std::vector<double>> starts;
  std::vector<std::int64_t> start_cell;
  std::int64_t draws = 0, violating = 0, in_goal = 0;
  std::vector<double> x(g.dim());
  const std::int64_t cap = std::min<std::int64_t>(opt.simulation.max_draws, 1000LL * (want + 1));
  while (static_cast<int>(starts.size()) + in_goal < want && draws < cap) {
    ++draws;
    const std::int64_t c = sampler.Draw(rng, x.data());
    if (m.Violates(x.data(), ws.get())) {
      ++violating;
    } else if (m.InGoal(x.data(), ws.get())) {
      ++in_goal;  // F = 1 > γ^M
    } else {
      starts.push_back(x);
      start_cell.push_back(c);
    }
  }
  const WitnessOptions wo = OuterSearchOptions(opt);
  const WitnessSearch found = SearchWitnesses(m, g, OuterGuide(in), starts, wo);
  std::int64_t shorter = 0;
  int least_margin = std::numeric_limits<int>::max();
  json bad = json::array();
  for (std::size_t i = 0; i < starts.size(); ++i) {
    const Witness& w = found.witnesses[i];
    if (!w.found) continue;
    const int M = in.outer[start_cell[i]], steps = static_cast<int>(w.actions.size());
    least_margin = std::min(least_margin, steps - M);
    if (steps >= M) continue;
    ++shorter;
    if (static_cast<int>(bad.size()) < opt.simulation.worst)
      bad.push_back({{"x0", PointJson(names, w.x0)},
                     {"cell", NodeJson(g, start_cell[i])},
                     {"outer_steps_M", M},
                     {"witness_steps", steps},
                     {"actions", w.actions}});
  }
  const std::int64_t sampled = static_cast<std::int64_t>(starts.size()) + in_goal;
  const std::int64_t counter = shorter + in_goal;
  json d = found.ToJson(names, 0);
  d["samples"] = sampled;
  d["outer_cells_sampled"] = sampler.cells();
  d["draws"] = draws;
  d["rejected_violating"] = violating;
  d["safe_in_goal"] = in_goal;
  d["witnesses_found"] = found.found;
  d["witnesses_shorter_than_M"] = shorter;
  d["least_steps_minus_M"] = found.found ? json(least_margin) : json(nullptr);
  d["counterexamples"] = bad;
  AddSearchOptions(wo, d);
  d["seconds_total"] = SecondsSince(start);
  rep.Add(
      Make("sound_outer_steps", sampled > 0 && counter == 0,
           Str(counter, " of ", sampled,
               " safe states sampled in outer cells with M >= 1 reach the goal in fewer than "
               "M steps (F <= gamma^M): ",
               found.found, " witnesses found, ", shorter, " shorter than M, ", in_goal,
               " already in the goal",
               found.found ? Str("; least witness steps - M = ", least_margin) : "", "; need 0"),
           d));
  summary["sound_outer_steps"] = {{"counterexamples", counter}, {"samples", sampled}};
}

}  // namespace

void VerifySound(const VerifyInputs& in, const VerifyOptions& opt, Report& rep, json& summary) {
  const std::int64_t cells = in.grid->size();
  for (const auto* a : {&in.inner, &in.outer, &in.inner_policy, &in.inner_hold})
    FRDP_THROW_UNLESS(
        static_cast<std::int64_t>(a->size()) == cells,
        Str("a sound run's bracket array has ", a->size(), " entries, the grid ", cells, " cells"));
  VerifyBracketArrays(in, rep);
  const auto* cont = dynamic_cast<const ContinuousModel*>(in.model);
  FRDP_ASSERT(cont != nullptr);
  std::vector<std::string> names;
  for (const Axis& a : in.grid->axes()) names.push_back(a.name);
  if (opt.simulate) {
    VerifyInnerSimulation(in, opt, names, rep, summary);
  } else {
    rep.Add({"sound_inner_simulation", "not_applicable", "simulation disabled (--no-simulate)",
             json::object()});
  }
  if (opt.simulate && opt.witness) {
    VerifyOuterWitness(in, opt, names, rep, summary);
    VerifyOuterSteps(in, opt, names, rep, summary);
  } else {
    const char* why =
        opt.simulate ? "witness search disabled" : "simulation disabled (--no-simulate)";
    for (const char* name : {"sound_outer_witness", "sound_outer_steps"})
      rep.Add({name, "not_applicable", why, json::object()});
  }
  if (cont->exact_reference() == ExactReference::kAccBraking)
    VerifyAccBracket(in, opt, rep, summary);  // acc_checks.cpp
}

}  // namespace frdp::verify::parts
