#include "dynamics/successors.h"

#include <omp.h>

#include <algorithm>
#include <array>
#include <chrono>
#include <cmath>
#include <limits>

#include "common/error.h"
#include "common/memory.h"

namespace frdp {

std::vector<double> SuccessorTable::InitialValues() const {
  std::vector<double> v(num_nodes + 2, 0.0);
  for (std::int64_t i = 0; i < num_nodes; ++i) {
    if (kind[i] == NodeKind::kGoal) v[i] = 1.0;
    if (kind[i] == NodeKind::kViolation) v[i] = -1.0;
  }
  v[goal_sink()] = 1.0;
  v[violation_sink()] = -1.0;
  return v;
}

void SuccessorTable::PairStencil(std::int64_t node, int a, std::int32_t* idx_out,
                                 double* w_out) const {
  if (!invariant) {
    const std::int64_t e = Entry(node, a);
    std::copy(&idx[e], &idx[e] + K, idx_out);
    std::copy(&w[e], &w[e] + K, w_out);
    return;
  }
  const std::uint8_t c = pair_class[node * num_actions + a];
  if (c == kPairGoal || c == kPairViolation) {
    std::fill(idx_out, idx_out + K, c == kPairGoal ? goal_sink() : violation_sink());
    std::fill(w_out, w_out + K, 0.0);
    w_out[0] = 1.0;
    return;
  }
  const std::int64_t sub = SubNode(node);
  const std::int64_t e = SubEntry(sub, a);
  if (c == kPairWraps) {
    WrappedIndices(node, sub, a, idx_out);
  } else {
    for (int k = 0; k < K; ++k) idx_out[k] = static_cast<std::int32_t>(node + idx[e + k]);
  }
  std::copy(&w[e], &w[e] + K, w_out);
}

std::int64_t SuccessorTable::SubNodeScattered(std::int64_t node) const {
  std::int64_t s = 0;
  for (const SubAxis& ax : sub_axes) s += (node / ax.stride) % ax.n * ax.sub_stride;
  return s;
}

void SuccessorTable::WrappedIndices(std::int64_t node, std::int64_t sub, int a,
                                    std::int32_t* idx_out) const {
  const int P = static_cast<int>(wrap_axes.size());
  std::array<std::int32_t, 16> m;
  for (int p = 0; p < P; ++p)
    m[p] = static_cast<std::int32_t>(node / wrap_axes[p].stride % wrap_axes[p].n);
  const std::int64_t e = SubEntry(sub, a);
  const std::int32_t* step = &wrap_step[e * P];
  for (int k = 0; k < K; ++k) {
    std::int64_t j = node + idx[e + k];
    for (int p = 0; p < P; ++p)
      if (m[p] + step[k * P + p] >= wrap_axes[p].n) j -= wrap_axes[p].stride * wrap_axes[p].n;
    idx_out[k] = static_cast<std::int32_t>(j);
  }
}

namespace {

// The model's drift-free axes on this grid, sorted.
std::vector<int> DriftFreeAxes(const ContinuousModel& model, const Grid& grid) {
  std::vector<int> d = model.drift_free_axes();
  std::sort(d.begin(), d.end());
  d.erase(std::unique(d.begin(), d.end()), d.end());
  for (int k : d) FRDP_ASSERT(k >= 0 && k < grid.dim());
  return d;
}

}  // namespace

bool InvariantStorageApplies(const ContinuousModel& model, const Grid& grid) {
  return !DriftFreeAxes(model, grid).empty();
}

double EstimateSolveBytes(const Grid& grid, int num_actions, bool invariant,
                          std::int64_t sub_size, bool rewards, int wrap_axes,
                          bool column_plan) {
  const double n = static_cast<double>(grid.size());
  const double pairs = n * num_actions;
  const double entry = grid.stencil_size() * (4.0 + 8.0);  // int32 index, float64 weight
  const double wrap = grid.stencil_size() * 4.0 * wrap_axes;  // int32 step per wrap axis
  const double table = invariant ? pairs * 1.0 + double(sub_size) * num_actions * (entry + wrap)
                                 : pairs * entry;
  const double reward = rewards ? pairs * 8.0 : 0.0;
  // The column sweep's plan (solve/column_sweep.h), where it applies: source column and row
  // per sub-node stencil entry, plus the step along a trailing periodic axis (P nodes) and
  // the runs of wrapped pairs, at most one per P rows of a (sub-node, action), 9 bytes each
  // (the sink runs, a few per sub-node and action, are not counted).
  double plan = 0.0;
  if (invariant && column_plan) {
    plan = double(sub_size) * num_actions * grid.stencil_size() * (8.0 + 4.0 * wrap_axes);
    if (wrap_axes > 0) plan += pairs / grid.axis(grid.dim() - 1).n * 9.0;
  }
  const double nodes = n * (1 + 8 + 3 * 8 + 4);  // kind, free list, F/F_new/scratch, policy
  return table + reward + nodes + plan;
}

double EstimateSolveBytes(const ContinuousModel& model, const Grid& grid,
                          const SuccessorOptions& options, bool* invariant) {
  const std::vector<int> df = DriftFreeAxes(model, grid);
  const bool inv = options.storage != TableStorage::kExplicit && !df.empty();
  std::int64_t sub_size = 1;
  int wrap_axes = 0;
  // The layouts the solver's default kernel plans a column sweep on (ColumnSweep::Applies):
  // drift-free axes 0 .. k-1, none periodic; or those plus the last axis, periodic.
  const int last = grid.dim() - 1;
  const bool trailing = !df.empty() && df.back() == last && grid.axis(last).periodic;
  const int k_lead = static_cast<int>(df.size()) - (trailing ? 1 : 0);
  bool leading = true;  // the drift-free axes other than a trailing periodic one lead
  for (int d = 0; d < grid.dim(); ++d) {
    const bool is_df = std::binary_search(df.begin(), df.end(), d);
    if (!is_df) sub_size *= grid.axis(d).n;
    if (is_df && grid.axis(d).periodic) ++wrap_axes;
    if (is_df && d >= k_lead && !(trailing && d == last)) leading = false;
  }
  if (invariant) *invariant = inv;
  const bool columns =
      leading && (wrap_axes == 0 || (trailing && wrap_axes == 1));
  return EstimateSolveBytes(grid, model.num_actions(), inv, sub_size, options.rewards,
                            wrap_axes, columns);
}

namespace {

void CheckGridMatchesModel(const ContinuousModel& model, const Grid& grid) {
  const auto state = model.state();
  FRDP_THROW_UNLESS(grid.dim() == static_cast<int>(state.size()),
                    Str("grid '", grid.name(), "' has ", grid.dim(), " axes but model '",
                        model.name(), "' has ", state.size(), " states"));
  for (int d = 0; d < grid.dim(); ++d) {
    FRDP_THROW_UNLESS(grid.axis(d).name == state[d].name,
                      Str("grid '", grid.name(), "' axis ", d, " is '", grid.axis(d).name,
                          "' but model '", model.name(), "' expects '", state[d].name, "'"));
  }
}

void RequireIndexable(const Grid& grid) {
  FRDP_THROW_UNLESS(grid.size() + 2 < std::numeric_limits<std::int32_t>::max(),
                    Str("grid '", grid.name(), "' has ", grid.size(),
                        " nodes; frdp stores node indices as int32 (at most 2^31 - 3 nodes)"));
}

}  // namespace

SuccessorTable BuildSuccessors(const ContinuousModel& model, const Grid& grid,
                               const SuccessorOptions& options, Progress& progress) {
  const auto start = std::chrono::steady_clock::now();
  CheckGridMatchesModel(model, grid);
  const int n = grid.dim();
  const int A = model.num_actions();
  FRDP_THROW_UNLESS(A >= 1, Str("model '", model.name(), "' has no actions"));

  // Flow offsets δ(x_O, u) = Φ(x, u) - x over the sub-grid of the axes f depends on (O);
  // drift-free axes are fixed at their first node.
  std::vector<bool> drift_free(n, false);
  for (int d : model.drift_free_axes()) {
    FRDP_ASSERT(d >= 0 && d < n);
    drift_free[d] = true;
  }
  std::vector<int> other;
  for (int d = 0; d < n; ++d)
    if (!drift_free[d]) other.push_back(d);
  std::int64_t sub_size = 1;
  for (int d : other) sub_size *= grid.axis(d).n;
  const std::vector<int> df = DriftFreeAxes(model, grid);  // drift-free axes, sorted
  const int ndf = static_cast<int>(df.size());
  FRDP_THROW_UNLESS(options.storage != TableStorage::kInvariant || ndf > 0,
                    Str("model '", model.name(), "' on grid '", grid.name(),
                        "' does not admit invariant storage (it has no drift-free axes); use "
                        "--table explicit or auto"));
  bool invariant = false;
  const double estimate = EstimateSolveBytes(model, grid, options, &invariant);
  RequireMemory(Str("grid '", grid.name(), "' (", grid.size(), " nodes x ", A, " actions, ",
                    invariant ? "invariant" : "explicit", " table)"),
                estimate, options.memory_limit);
  RequireIndexable(grid);

  SuccessorTable t;
  t.num_nodes = grid.size();
  t.num_actions = A;
  t.K = grid.stencil_size();
  t.kind.resize(t.num_nodes);
  t.out_of_box_face.assign(2 * n, 0);
  t.invariant = invariant;
  t.sub_size = invariant ? sub_size : 0;
  std::vector<int> wrap_of(n, -1);  // axis → index among the periodic drift-free axes
  if (invariant) {
    bool contiguous = true;
    for (size_t k = 1; k < other.size(); ++k) contiguous &= other[k] == other[k - 1] + 1;
    t.sub_div = other.empty() ? 1 : contiguous ? grid.stride(other.back()) : 0;
    if (t.sub_div == 0) {
      std::int64_t ss = 1;
      for (int k = static_cast<int>(other.size()) - 1; k >= 0; --k) {
        t.sub_axes.insert(t.sub_axes.begin(),
                          {grid.stride(other[k]), grid.axis(other[k]).n, ss});
        ss *= grid.axis(other[k]).n;
      }
    }
    for (int d : df) {
      if (!grid.axis(d).periodic) continue;
      wrap_of[d] = static_cast<int>(t.wrap_axes.size());
      t.wrap_axes.push_back({grid.stride(d), grid.axis(d).n});
    }
  }
  const int P = static_cast<int>(t.wrap_axes.size());
  const auto& actions = model.actions();

  // Node kinds, with violation winning over the goal: g := g (1 + c).
#pragma omp parallel
  {
    const std::unique_ptr<ModelWorkspace> ws = model.NewWorkspace();
#pragma omp for schedule(static)
    for (std::int64_t i = 0; i < t.num_nodes; ++i) {
      std::array<double, 16> x;
      grid.Point(i, x.data());
      t.kind[i] = model.Violates(x.data(), ws.get()) ? NodeKind::kViolation
                  : model.InGoal(x.data(), ws.get()) ? NodeKind::kGoal
                                                     : NodeKind::kFree;
    }
  }
  for (std::int64_t i = 0; i < t.num_nodes; ++i)
    if (t.kind[i] == NodeKind::kFree) t.free_nodes.push_back(i);

  std::vector<std::int64_t> sub_stride(n, 0);  // flat node multi-index → sub-grid index
  {
    std::int64_t s = 1;
    for (int k = static_cast<int>(other.size()) - 1; k >= 0; --k) {
      sub_stride[other[k]] = s;
      s *= grid.axis(other[k]).n;
    }
  }
  const std::int64_t num_flows = sub_size * A;
  std::vector<double> offset(num_flows * n);
  progress.Begin("integrating successors", num_flows);
  std::int64_t done = 0;
  const double dt = model.dt();
  auto sub_multi = [&](std::int64_t s, int* multi) {
    for (int d = n - 1; d >= 0; --d) {
      if (drift_free[d]) {
        multi[d] = 0;
      } else {
        multi[d] = static_cast<int>(s % grid.axis(d).n);
        s /= grid.axis(d).n;
      }
    }
  };
#pragma omp parallel
  {
    FlowIntegrator flow(model, options.integrator);
    std::array<double, 16> x, x1;
    std::array<int, 16> multi;
#pragma omp for schedule(dynamic, 64)
    for (std::int64_t f = 0; f < num_flows; ++f) {
      const std::int64_t s = f / A;
      const int a = static_cast<int>(f % A);
      sub_multi(s, multi.data());
      for (int d = 0; d < n; ++d) x[d] = grid.axis(d).node(multi[d]);
      flow.Step(x.data(), actions[a].data(), dt, x1.data());
      for (int d = 0; d < n; ++d) offset[f * n + d] = x1[d] - x[d];
      if (omp_get_thread_num() == 0) {
        std::int64_t dn;
#pragma omp atomic read
        dn = done;
        progress.Update(dn);
      }
#pragma omp atomic
      ++done;
    }
  }
  progress.End();
  t.integrations = num_flows;

  // Invariant storage: the stencil of (s, a) relative to its node. On a drift-free axis k
  // the successor coordinate is node + δ_k, i.e. node index i_k + o_k + f_k with
  // o_k = floor(δ_k / h_k), f_k the remainder (on a periodic axis o_k is reduced mod n_k,
  // a shift by whole periods being the identity); on the other axes the cell of the exact
  // successor coordinate, relative to the sub-node's own index.
  std::vector<int> rel_lo_drift;       // per (s, a) and drift-free axis j (df[j]): o_k
  std::vector<double> rel_frac_drift;  // per (s, a) and drift-free axis j: f_k
  if (invariant) {
    // The stencil buffers here and in WrappedQ (operators.h) hold up to 2^10 entries, as
    // Grid::Stencil's do.
    FRDP_ASSERT(t.K <= (1 << 10));
    t.idx.assign(num_flows * t.K, 0);
    t.w.assign(num_flows * t.K, 0.0);
    t.wrap_step.assign(num_flows * t.K * P, 0);
    rel_lo_drift.assign(num_flows * ndf, 0);
    rel_frac_drift.assign(num_flows * ndf, 0.0);
#pragma omp parallel for schedule(static)
    for (std::int64_t f = 0; f < num_flows; ++f) {
      std::array<int, 16> multi, i0, i1;
      std::array<double, 16> frac, xn;
      std::array<std::int64_t, 1 << 10> off;
      std::array<double, 1 << 10> w;
      sub_multi(f / A, multi.data());
      for (int d = 0, j = 0; d < n; ++d) {
        const Axis& ax = grid.axis(d);
        if (drift_free[d]) {
          const double t_rel = offset[f * n + d] / ax.spacing();
          double o = std::floor(t_rel);
          double fr = t_rel - o;
          // Snap fractions within rounding of a node onto it (a successor that lands on a
          // box face must not get a stencil corner beyond it).
          if (fr > 1 - 1e-10) {
            o += 1;
            fr = 0;
          } else if (fr < 1e-10) {
            fr = 0;
          }
          i0[d] = static_cast<int>(o);
          if (ax.periodic) i0[d] = ((i0[d] % ax.n) + ax.n) % ax.n;
          i1[d] = i0[d] + 1;
          frac[d] = fr;
          rel_lo_drift[f * ndf + j] = i0[d];
          rel_frac_drift[f * ndf + j] = frac[d];
          ++j;
        } else {
          xn[d] = ax.node(multi[d]) + offset[f * n + d];
          double c[1] = {xn[d]};
          if (ax.periodic) {
            const double period = ax.hi - ax.lo;
            double tt = std::fmod(c[0] - ax.lo, period);
            if (tt < 0) tt += period;
            c[0] = ax.lo + tt;
          } else {
            c[0] = std::clamp(c[0], ax.lo, ax.hi);  // out-of-box pairs are classified apart
          }
          grid.AxisCell(d, c[0], &i0[d], &i1[d], &frac[d]);
          i0[d] -= multi[d];
          i1[d] -= multi[d];
        }
      }
      grid.StencilFromCell(i0.data(), i1.data(), frac.data(), off.data(), w.data());
      // Entries of weight 0 may name corners outside the grid at a box face: point them at
      // the heaviest corner, which every in-box successor's stencil contains.
      int heavy = 0;
      for (int k = 1; k < t.K; ++k)
        if (w[k] > w[heavy]) heavy = k;
      for (int k = 0; k < t.K; ++k) {
        t.idx[f * t.K + k] = static_cast<std::int32_t>(w[k] > 0 ? off[k] : off[heavy]);
        t.w[f * t.K + k] = w[k];
      }
      // Each entry's node step along each periodic drift-free axis p: the same cell walk
      // with every other axis held at 0 gives offsets stride_p · step.
      for (int d = 0; d < n; ++d) {
        if (wrap_of[d] < 0) continue;
        std::array<int, 16> j0{}, j1{};
        j0[d] = i0[d];
        j1[d] = i1[d];
        std::array<std::int64_t, 1 << 10> offp;
        std::array<double, 1 << 10> wp;
        grid.StencilFromCell(j0.data(), j1.data(), frac.data(), offp.data(), wp.data());
        for (int k = 0; k < t.K; ++k)
          t.wrap_step[(f * t.K + k) * P + wrap_of[d]] =
              static_cast<std::int32_t>((w[k] > 0 ? offp[k] : offp[heavy]) / grid.stride(d));
      }
    }
    t.pair_class.assign(t.num_nodes * A, 2);
  } else {
    t.idx.assign(t.num_nodes * A * t.K, t.violation_sink());
    t.w.assign(t.num_nodes * A * t.K, 0.0);
  }
  if (options.rewards) t.reward.assign(t.num_nodes * A, 0.0);

  // Classify every pair at its exact successor x' = x + δ.
  const int nfaces = 2 * n;
  std::int64_t to_goal = 0, to_violation = 0, oob = 0, fallbacks = 0, wrapping = 0;
  std::vector<std::int64_t> faces(nfaces, 0);
  progress.Begin("successor stencils", static_cast<long long>(t.free_nodes.size()));
#pragma omp parallel
  {
    const std::unique_ptr<ModelWorkspace> ws = model.NewWorkspace();
    std::array<double, 16> x, xn;
    std::array<int, 16> multi;
    std::vector<std::int64_t> my_faces(nfaces, 0);
    std::int64_t my_goal = 0, my_violation = 0, my_oob = 0, my_fallbacks = 0, my_wrapping = 0;
#pragma omp for schedule(static)
    for (std::size_t k = 0; k < t.free_nodes.size(); ++k) {
      const std::int64_t i = t.free_nodes[k];
      grid.Multi(i, multi.data());
      std::int64_t s = 0;
      for (int d = 0; d < n; ++d) {
        x[d] = grid.axis(d).node(multi[d]);
        s += sub_stride[d] * multi[d];
      }
      if (options.rewards) model.Rewards(x.data(), &t.reward[i * A], ws.get());
      for (int a = 0; a < A; ++a) {
        const double* off = &offset[(s * A + a) * n];
        for (int d = 0; d < n; ++d) xn[d] = x[d] + off[d];
        std::uint8_t cls = 0;
        const int face = grid.OutsideFace(xn.data());
        if (face >= 0) {
          ++my_faces[face];
          ++my_oob;
          cls = 2;
        } else {
          grid.Wrap(xn.data());
          if (model.Violates(xn.data(), ws.get())) {
            cls = 2;
          } else if (model.InGoal(xn.data(), ws.get())) {
            cls = 1;
          }
        }
        if (cls == 1) ++my_goal;
        if (cls == 2) ++my_violation;
        if (invariant) {
          if (cls == 0) {
            // The relative stencil must stay on the grid along the drift-free axes: corner
            // lo = i_k + o_k, and lo + 1 where the fraction is positive. (An in-box
            // successor satisfies this up to rounding at a box face.) Along a periodic one
            // (o_k ≥ 0) a corner beyond the last node wraps: kPairWraps.
            const std::int64_t f = s * A + a;
            bool wraps = false;
            for (int j = 0; j < ndf && cls == 0; ++j) {
              const int d = df[j];
              const int lo = multi[d] + rel_lo_drift[f * ndf + j];
              const int top = lo + (rel_frac_drift[f * ndf + j] > 0 ? 1 : 0);
              if (grid.axis(d).periodic) {
                wraps |= top > grid.axis(d).n - 1;
              } else if (lo < 0 || top > grid.axis(d).n - 1) {
                cls = kPairViolation;
                ++my_fallbacks;
                ++my_violation;
              }
            }
            if (cls == 0 && wraps) {
              cls = kPairWraps;
              ++my_wrapping;
            }
          }
          t.pair_class[i * A + a] = cls;
          continue;
        }
        const std::int64_t e = t.Entry(i, a);
        if (cls == 2) {
          t.w[e] = 1.0;  // idx already the violation sink
        } else if (cls == 1) {
          t.idx[e] = t.goal_sink();
          t.w[e] = 1.0;
        } else {
          grid.Stencil(xn.data(), &t.idx[e], &t.w[e]);
        }
      }
      if (omp_get_thread_num() == 0) progress.Update(static_cast<long long>(k) * omp_get_num_threads());
    }
#pragma omp critical
    {
      to_goal += my_goal;
      to_violation += my_violation;
      oob += my_oob;
      fallbacks += my_fallbacks;
      wrapping += my_wrapping;
      for (int f = 0; f < nfaces; ++f) faces[f] += my_faces[f];
    }
  }
  progress.End();
  t.pairs_to_goal = to_goal;
  t.pairs_to_violation = to_violation;
  t.out_of_box = oob;
  t.out_of_box_face = faces;
  t.invariant_fallbacks = fallbacks;
  t.pairs_wrapping = wrapping;
  t.seconds = SecondsSince(start);
  return t;
}

SuccessorTable BuildSuccessors(const TabularModel& model, const SuccessorOptions& options) {
  const auto start = std::chrono::steady_clock::now();
  const Grid grid = model.grid();
  RequireIndexable(grid);
  const int A = model.num_actions();
  SuccessorTable t;
  t.num_nodes = model.num_states();
  FRDP_ASSERT(t.num_nodes == grid.size());
  t.num_actions = A;
  t.kind.resize(t.num_nodes);
  t.out_of_box_face.assign(2 * grid.dim(), 0);
  for (std::int64_t s = 0; s < t.num_nodes; ++s) {
    t.kind[s] = model.Violates(s) ? NodeKind::kViolation
                : model.InGoal(s) ? NodeKind::kGoal
                                  : NodeKind::kFree;
    if (t.kind[s] == NodeKind::kFree) t.free_nodes.push_back(s);
  }
  std::vector<std::vector<TabularModel::Outcome>> out(t.num_nodes * A);
  int K = 1;
  for (std::int64_t s : t.free_nodes) {
    for (int a = 0; a < A; ++a) {
      auto o = model.Transitions(s, a);
      double total = 0;
      for (const auto& e : o) {
        FRDP_THROW_UNLESS(e.p > 0 && e.next >= 0 && e.next < t.num_nodes,
                          Str("model '", model.name(), "': bad outcome of state ", s,
                              " action ", a, " (next ", e.next, ", p ", e.p, ")"));
        total += e.p;
      }
      FRDP_THROW_UNLESS(std::abs(total - 1.0) <= 1e-12,
                        Str("model '", model.name(), "': probabilities of state ", s,
                            " action ", a, " sum to ", total, ", not 1"));
      K = std::max(K, static_cast<int>(o.size()));
      out[s * A + a] = std::move(o);
    }
  }
  t.K = K;
  RequireMemory(Str("model '", model.name(), "' (", t.num_nodes, " states)"),
                double(t.num_nodes) * A * (K * 12.0 + 8.0), options.memory_limit);
  t.idx.assign(t.num_nodes * A * K, t.violation_sink());
  t.w.assign(t.num_nodes * A * K, 0.0);
  t.reward.assign(t.num_nodes * A, 0.0);
  for (std::int64_t s : t.free_nodes) {
    for (int a = 0; a < A; ++a) {
      const std::int64_t e = t.Entry(s, a);
      int k = 0;
      double r = 0;
      for (const auto& o : out[s * A + a]) {
        const NodeKind nk = t.kind[o.next];
        t.idx[e + k] = nk == NodeKind::kGoal        ? t.goal_sink()
                       : nk == NodeKind::kViolation ? t.violation_sink()
                                                    : static_cast<std::int32_t>(o.next);
        t.w[e + k] = o.p;
        if (nk == NodeKind::kGoal) t.pairs_to_goal++;
        if (nk == NodeKind::kViolation) t.pairs_to_violation++;
        r += o.p * o.reward;
        ++k;
      }
      t.reward[s * A + a] = r;
    }
  }
  t.seconds = SecondsSince(start);
  return t;
}

}  // namespace frdp
