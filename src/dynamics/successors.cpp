#include "dynamics/successors.h"

#include <omp.h>

#include <algorithm>
#include <array>
#include <chrono>
#include <cmath>
#include <exception>
#include <limits>

#include "common/error.h"
#include "common/memory.h"
#include "dynamics/shifted_paths.h"

namespace frdp {

namespace {

void RequireIndexable(const Grid& grid) {
  FRDP_THROW_UNLESS(grid.size() + 2 < std::numeric_limits<std::int32_t>::max(),
                    Str("grid '", grid.name(), "' has ", grid.size(),
                        " nodes; frdp stores node indices as int32 (at most 2^31 - 3 nodes)"));
}

}  // namespace

// The two builders, with write access to the table's storage.
class SuccessorBuilder {
 public:
  static SuccessorTable Continuous(const ContinuousModel& model, const Grid& grid,
                                   const SuccessorOptions& options, Progress& progress);
  static SuccessorTable Tabular(const TabularModel& model, const SuccessorOptions& options);
};

SuccessorTable SuccessorBuilder::Continuous(const ContinuousModel& model, const Grid& grid,
                                            const SuccessorOptions& options, Progress& progress) {
  const auto start = std::chrono::steady_clock::now();
  const TableLayout layout = PlanTableLayout(model, grid, options);
  RequireMemory(DescribeTableRequest(grid, layout), EstimateTableBytes(layout),
                options.memory_limit);
  RequireIndexable(grid);
  const int n = grid.dim();
  const int A = layout.num_actions;
  const bool invariant = layout.invariant();
  const std::vector<int>& df = layout.drift_free_axes;
  const std::vector<int>& other = layout.sub_node_axes;
  const int ndf = static_cast<int>(df.size());
  const std::int64_t sub_size = layout.sub_size;
  std::vector<bool> drift_free(n, false);
  for (int d : df) drift_free[d] = true;

  SuccessorTable t;
  t.layout_ = layout;
  t.kind_.resize(t.num_nodes());
  t.stats_.out_of_box_face.assign(2 * n, 0);
  std::vector<int> wrap_of(n, -1);  // axis → index among the periodic drift-free axes
  int num_wrap = 0;
  for (int d : df)
    if (invariant && grid.axis(d).periodic) wrap_of[d] = num_wrap++;
  const int P = static_cast<int>(layout.wrap_axes.size());
  const int K = layout.K;
  const auto& actions = model.actions();

  // Node kinds, with violation winning over the goal: g := g (1 + c).
#pragma omp parallel
  {
    const std::unique_ptr<ModelWorkspace> ws = model.NewWorkspace();
#pragma omp for schedule(static)
    for (std::int64_t i = 0; i < t.num_nodes(); ++i) {
      std::array<double, kMaxDim> x;
      grid.Point(layout.GridNode(i), x.data());
      t.kind_[i] = model.Violates(x.data(), ws.get()) ? NodeKind::kViolation
                   : !options.goal_nodes_continue && model.InGoal(x.data(), ws.get())
                       ? NodeKind::kGoal
                       : NodeKind::kFree;
    }
  }
  t.ListFreeNodes();

  // A slab (layout.columns) integrates its owned columns only; local sub-node s is the
  // grid's s + col0.
  const std::int64_t col0 = layout.columns.lo;
  const std::int64_t flow_lo = (layout.columns.whole() ? 0 : layout.columns.own_lo - col0) * A;
  const std::int64_t flow_hi =
      (layout.columns.whole() ? sub_size : layout.columns.own_hi - col0) * A;
  // A grid node offset of an entry of a stencil of column s, as a local one: the same row
  // and column steps with the slab's sub_size.
  const std::int64_t grid_sub = layout.grid_sub_size;
  auto local_offset = [&](std::int64_t s, std::int64_t off) {
    if (layout.columns.whole()) return off;
    const std::int64_t j = s + col0 + off;
    const std::int64_t rk = j >= 0 ? j / grid_sub : -((-j + grid_sub - 1) / grid_sub);
    return rk * sub_size + (j - rk * grid_sub - s - col0);
  };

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
  // Held actions (integrator.h): the offsets of the step's samples before its end, per flow
  // K - 1 of them, checked in order at every node before the end point.
  const int K_s = options.integrator.samples;
  FRDP_ASSERT(K_s >= 1 &&
              (K_s == 1 || !(options.integrator.between.on && model.num_constraints() > 0)));
  std::vector<double> sample_offset(num_flows * (K_s - 1) * n);
  // Safety between samples (integrator.h): without drift-free axes every node is its own
  // sub-node and SUNDIALS root finding on h during its integration decides (`flow_met`);
  // with them the flow of a sub-node stands for nodes at other positions, where h differs,
  // so its internal step ends are recorded (`paths`, relative to the start) and the
  // shifted path is checked at every node below, at the same points root finding watches
  // (dynamics/shifted_paths.h, which also prunes the shifts an enclosure proves safe).
  const BetweenSamples& between = options.integrator.between;
  const bool watch = between.on && model.num_constraints() > 0;
  const bool shifted = watch && ndf > 0;
  std::vector<std::uint8_t> flow_met(watch && !shifted ? num_flows : 0, 0);
  ShiftedPaths paths(model, grid, df, shifted ? num_flows : 0, options.prune_shifts);
  progress.Begin("integrating successors", flow_hi - flow_lo);
  std::int64_t done = 0;
  const double dt = model.dt();
  auto sub_multi = [&](std::int64_t s, int* multi) {
    s += col0;
    for (int d = n - 1; d >= 0; --d) {
      if (drift_free[d]) {
        multi[d] = 0;
      } else {
        multi[d] = static_cast<int>(s % grid.axis(d).n);
        s /= grid.axis(d).n;
      }
    }
  };
  // A drift-free axis that is a sub-node axis (non-uniform on this grid) does not enter the
  // offset δ = Φ(x, u) - x: integrate at its node 0 and copy along it.
  std::vector<bool> copied(n, false);
  bool any_copied = false;
  for (int d : model.drift_free_axes())
    if (!drift_free[d]) copied[d] = any_copied = true;
  auto canonical = [&](std::int64_t s) {  // the sub-node with node 0 on the copied axes
    std::int64_t c = 0, stride = 1;
    for (int d = n - 1; d >= 0; --d) {
      if (drift_free[d]) continue;
      const std::int64_t m = s % grid.axis(d).n;
      s /= grid.axis(d).n;
      c += (copied[d] ? 0 : m) * stride;
      stride *= grid.axis(d).n;
    }
    return c;
  };
  std::int64_t integrated = 0;
  std::exception_ptr failure;  // the first integration that failed (a UserError naming it)
  bool failed = false;
#pragma omp parallel reduction(+ : integrated)
  {
    FlowIntegrator flow(model, options.integrator);
    std::array<double, kMaxDim> x, x1;
    std::array<int, kMaxDim> multi;
    std::vector<double> xs(K_s > 1 ? K_s * n : 0);
#pragma omp for schedule(dynamic, 64)
    for (std::int64_t f = flow_lo; f < flow_hi; ++f) {
      bool stop;
#pragma omp atomic read
      stop = failed;
      if (stop || progress.cancelled()) continue;  // a cancellation: End() throws below
      try {
        const std::int64_t s = f / A;
        const int a = static_cast<int>(f % A);
        if (any_copied && canonical(s) != s) continue;
        ++integrated;
        sub_multi(s, multi.data());
        for (int d = 0; d < n; ++d) x[d] = grid.axis(d).node(multi[d]);
        if (K_s > 1) {
          flow.StepSampled(x.data(), actions[a].data(), dt, K_s, xs.data());
          for (int j = 0; j < K_s - 1; ++j)
            for (int d = 0; d < n; ++d)
              sample_offset[(f * (K_s - 1) + j) * n + d] = xs[j * n + d] - x[d];
          for (int d = 0; d < n; ++d) x1[d] = xs[(K_s - 1) * n + d];
        } else if (!watch) {
          flow.Step(x.data(), actions[a].data(), dt, x1.data());
        } else if (shifted) {
          flow.StepRecorded(x.data(), actions[a].data(), dt, x1.data(), paths.path(f));
        } else {
          double t_hit = dt;
          flow_met[f] = flow.StepChecked(x.data(), actions[a].data(), dt, x1.data(), &t_hit);
          if (flow_met[f]) flow.Step(x.data(), actions[a].data(), dt, x1.data());  // Φ(x, u)
        }
        for (int d = 0; d < n; ++d) offset[f * n + d] = x1[d] - x[d];
        if (omp_get_thread_num() == 0) {
          std::int64_t dn;
#pragma omp atomic read
          dn = done;
          progress.Update(dn);
        }
      } catch (...) {  // an exception must not leave an OpenMP region: kept, rethrown below
#pragma omp critical(frdp_successor_failure)
        if (!failure) failure = std::current_exception();
#pragma omp atomic write
        failed = true;
      }
#pragma omp atomic
      ++done;
    }
  }
  progress.End();
  if (failure) std::rethrow_exception(failure);
  if (any_copied) {
#pragma omp parallel for schedule(static)
    for (std::int64_t f = flow_lo; f < flow_hi; ++f) {
      const std::int64_t c = canonical(f / A) * A + f % A;
      if (c == f) continue;
      for (int d = 0; d < n; ++d) offset[f * n + d] = offset[c * n + d];
      for (int e = 0; e < (K_s - 1) * n; ++e)
        sample_offset[f * (K_s - 1) * n + e] = sample_offset[c * (K_s - 1) * n + e];
    }
  }
  t.stats_.integrations = integrated;
  if (shifted) {  // a flow copied along a non-uniform drift-free axis checks its source's path
#pragma omp parallel for schedule(dynamic, 16)
    for (std::int64_t f = flow_lo; f < flow_hi; ++f) {
      std::array<int, kMaxDim> multi;
      std::array<double, kMaxDim> x0;
      sub_multi(f / A, multi.data());
      for (int d = 0; d < n; ++d) x0[d] = grid.axis(d).node(multi[d]);
      paths.Finish(f, any_copied ? canonical(f / A) * A + f % A : f, x0.data());
    }
  }

  // Invariant storage: the stencil of (s, a) relative to its node. On a drift-free axis k
  // the successor coordinate is node + δ_k, i.e. node index i_k + o_k + f_k with
  // o_k = floor(δ_k / h_k), f_k the remainder (on a periodic axis o_k is reduced mod n_k,
  // a shift by whole periods being the identity); on the other axes the cell of the exact
  // successor coordinate, relative to the sub-node's own index.
  std::vector<int> rel_lo_drift;       // per (s, a) and drift-free axis j (df[j]): o_k
  std::vector<double> rel_frac_drift;  // per (s, a) and drift-free axis j: f_k
  if (invariant) {
    t.idx_.assign(num_flows * K, 0);
    t.w_.assign(num_flows * K, 0.0);
    t.wrap_step_.assign(num_flows * K * P, 0);
    rel_lo_drift.assign(num_flows * ndf, 0);
    rel_frac_drift.assign(num_flows * ndf, 0.0);
#pragma omp parallel for schedule(static)
    for (std::int64_t f = flow_lo; f < flow_hi; ++f) {
      std::array<int, kMaxDim> multi, i0, i1;
      std::array<double, kMaxDim> frac, xn;
      std::array<std::int64_t, kMaxStencil> off;
      std::array<double, kMaxStencil> w;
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
      for (int k = 1; k < K; ++k)
        if (w[k] > w[heavy]) heavy = k;
      for (int k = 0; k < K; ++k) {
        t.idx_[f * K + k] =
            static_cast<std::int32_t>(local_offset(f / A, w[k] > 0 ? off[k] : off[heavy]));
        t.w_[f * K + k] = w[k];
      }
      // Each entry's node step along each periodic drift-free axis p: the same cell walk
      // with every other axis held at 0 gives offsets stride_p · step.
      for (int d = 0; d < n; ++d) {
        if (wrap_of[d] < 0) continue;
        std::array<int, kMaxDim> j0{}, j1{};
        j0[d] = i0[d];
        j1[d] = i1[d];
        std::array<std::int64_t, kMaxStencil> offp;
        std::array<double, kMaxStencil> wp;
        grid.StencilFromCell(j0.data(), j1.data(), frac.data(), offp.data(), wp.data());
        for (int k = 0; k < K; ++k)
          t.wrap_step_[(f * K + k) * P + wrap_of[d]] =
              static_cast<std::int32_t>((w[k] > 0 ? offp[k] : offp[heavy]) / grid.stride(d));
      }
    }
    // Every pair kViolation (binary 10 in each 2-bit slot) until classified below.
    t.class_bytes_ = layout.ClassBytesPerNode();
    t.pair_class_.assign(t.num_nodes() * t.class_bytes_, 0xAA);
  } else {
    t.idx_.assign(t.num_nodes() * A * K, t.violation_sink());
    t.w_.assign(t.num_nodes() * A * K, 0.0);
  }
  if (options.rewards) t.reward_.assign(t.num_nodes() * A, 0.0);

  // Classify every pair at its exact successor x' = x + δ.
  const int nfaces = 2 * n;
  std::int64_t to_goal = 0, to_violation = 0, oob = 0, fallbacks = 0, wrapping = 0, met = 0;
  std::vector<std::int64_t> faces(nfaces, 0);
  progress.Begin("successor stencils", static_cast<long long>(t.free_nodes_.size()));
#pragma omp parallel
  {
    const std::unique_ptr<ModelWorkspace> ws = model.NewWorkspace();
    std::array<double, kMaxDim> x, xn;
    std::array<int, kMaxDim> multi;
    std::vector<std::int64_t> my_faces(nfaces, 0);
    std::int64_t my_goal = 0, my_violation = 0, my_oob = 0, my_fallbacks = 0, my_wrapping = 0,
                 my_met = 0;
    // Whether the step of (node x, flow f) meets a constraint before dt (the end point is
    // classified as the successor).
    auto meets_between = [&](std::int64_t f) {
      return shifted ? paths.Meets(f, x.data(), multi.data(), ws.get()) : flow_met[f] != 0;
    };
#pragma omp for schedule(static)
    for (std::int64_t k = 0; k < t.free_nodes_.size(); ++k) {
      if (progress.cancelled()) continue;  // End() throws Cancelled after the region
      const std::int64_t i = t.free_nodes_[k];
      grid.Multi(layout.GridNode(i), multi.data());
      std::int64_t s = -col0;  // the local sub-node
      for (int d = 0; d < n; ++d) {
        x[d] = grid.axis(d).node(multi[d]);
        s += sub_stride[d] * multi[d];
      }
      if (options.rewards) model.Rewards(x.data(), &t.reward_[i * A], ws.get());
      // The class of a sample point xn of a step (wrapped in place): left the box, violating,
      // in the goal, or kStencil (none of these).
      auto classify = [&](double* xp) {
        const int face = grid.OutsideFace(xp);
        if (face >= 0) {
          ++my_faces[face];
          ++my_oob;
          if ((options.exit_goal_faces >> face) & 1) {  // the diagnostic: a safe exit is won
            grid.Wrap(xp);
            if (!model.Violates(xp, ws.get())) return PairClass::kGoal;
          }
          return PairClass::kViolation;
        }
        grid.Wrap(xp);
        if (model.Violates(xp, ws.get())) return PairClass::kViolation;
        if (model.InGoal(xp, ws.get())) return PairClass::kGoal;
        return PairClass::kStencil;
      };
      for (int a = 0; a < A; ++a) {
        PairClass cls = PairClass::kStencil;
        // Held actions: the samples before the end, in order; the first terminal one decides.
        const double* so = K_s > 1 ? &sample_offset[(s * A + a) * (K_s - 1) * n] : nullptr;
        for (int j = 0; j < K_s - 1 && cls == PairClass::kStencil; ++j) {
          for (int d = 0; d < n; ++d) xn[d] = x[d] + so[j * n + d];
          cls = classify(xn.data());
        }
        const double* off = &offset[(s * A + a) * n];
        for (int d = 0; d < n; ++d) xn[d] = x[d] + off[d];
        if (cls == PairClass::kStencil) cls = classify(xn.data());
        if (watch && cls != PairClass::kViolation && meets_between(s * A + a)) {
          cls = PairClass::kViolation;
          ++my_met;
        }
        if (cls == PairClass::kGoal) ++my_goal;
        if (cls == PairClass::kViolation) ++my_violation;
        if (invariant) {
          if (cls == PairClass::kStencil) {
            // The relative stencil must stay on the grid along the drift-free axes: corner
            // lo = i_k + o_k, and lo + 1 where the fraction is positive. (An in-box
            // successor satisfies this up to rounding at a box face.) Along a periodic one
            // (o_k ≥ 0) a corner beyond the last node wraps: kWraps.
            const std::int64_t f = s * A + a;
            bool wraps = false;
            for (int j = 0; j < ndf && cls == PairClass::kStencil; ++j) {
              const int d = df[j];
              const int lo = multi[d] + rel_lo_drift[f * ndf + j];
              const int top = lo + (rel_frac_drift[f * ndf + j] > 0 ? 1 : 0);
              if (grid.axis(d).periodic) {
                wraps |= top > grid.axis(d).n - 1;
              } else if (lo < 0 || top > grid.axis(d).n - 1) {
                cls = PairClass::kViolation;
                ++my_fallbacks;
                ++my_violation;
              }
            }
            if (cls == PairClass::kStencil && wraps) {
              cls = PairClass::kWraps;
              ++my_wrapping;
            }
          }
          std::uint8_t& b = t.pair_class_[i * t.class_bytes_ + (a >> 2)];
          const int shift = (a & 3) * 2;
          b = static_cast<std::uint8_t>((b & ~(3 << shift)) | (static_cast<int>(cls) << shift));
          continue;
        }
        const std::int64_t e = t.Entry(i, a);
        if (cls == PairClass::kViolation) {
          t.w_[e] = 1.0;  // idx already the violation sink
        } else if (cls == PairClass::kGoal) {
          t.idx_[e] = t.goal_sink();
          t.w_[e] = 1.0;
        } else {
          grid.Stencil(xn.data(), &t.idx_[e], &t.w_[e]);
        }
      }
      if (omp_get_thread_num() == 0)
        progress.Update(static_cast<long long>(k) * omp_get_num_threads());
    }
#pragma omp critical
    {
      to_goal += my_goal;
      to_violation += my_violation;
      oob += my_oob;
      fallbacks += my_fallbacks;
      wrapping += my_wrapping;
      met += my_met;
      for (int f = 0; f < nfaces; ++f) faces[f] += my_faces[f];
    }
  }
  progress.End();
  if (layout.RowsLead()) {
    std::vector<double>().swap(offset);  // the build's transients, before the runs are made
    std::vector<double>().swap(sample_offset);
    std::vector<int>().swap(rel_lo_drift);
    std::vector<double>().swap(rel_frac_drift);
    paths.Release();
    t.EncodeRuns();
  }
  t.stats_.pairs_to_goal = to_goal;
  t.stats_.pairs_to_violation = to_violation;
  t.stats_.out_of_box = oob;
  t.stats_.out_of_box_face = faces;
  t.stats_.invariant_fallbacks = fallbacks;
  t.stats_.pairs_wrapping = wrapping;
  t.stats_.pairs_between_samples = met;
  t.stats_.seconds = SecondsSince(start);
  return t;
}

SuccessorTable SuccessorBuilder::Tabular(const TabularModel& model,
                                         const SuccessorOptions& options) {
  const auto start = std::chrono::steady_clock::now();
  const Grid grid = model.grid();
  RequireIndexable(grid);
  const int A = model.num_actions();
  SuccessorTable t;
  t.layout_.num_nodes = model.num_states();
  FRDP_ASSERT(t.num_nodes() == grid.size());
  t.layout_.num_actions = A;
  t.layout_.storage = TableStorage::kExplicit;
  t.kind_.resize(t.num_nodes());
  t.stats_.out_of_box_face.assign(2 * grid.dim(), 0);
  for (std::int64_t s = 0; s < t.num_nodes(); ++s) {
    t.kind_[s] = model.Violates(s) ? NodeKind::kViolation
                 : model.InGoal(s) ? NodeKind::kGoal
                                   : NodeKind::kFree;
  }
  t.ListFreeNodes();
  std::vector<std::vector<TabularModel::Outcome>> out(t.num_nodes() * A);
  int K = 1;
  for (std::int64_t s : t.free_nodes_) {
    for (int a = 0; a < A; ++a) {
      auto o = model.Transitions(s, a);
      double total = 0;
      for (const auto& e : o) {
        FRDP_THROW_UNLESS(e.p > 0 && e.next >= 0 && e.next < t.num_nodes(),
                          Str("model '", model.name(), "': bad outcome of state ", s, " action ", a,
                              " (next ", e.next, ", p ", e.p, ")"));
        total += e.p;
      }
      FRDP_THROW_UNLESS(std::abs(total - 1.0) <= 1e-12,
                        Str("model '", model.name(), "': probabilities of state ", s, " action ", a,
                            " sum to ", total, ", not 1"));
      K = std::max(K, static_cast<int>(o.size()));
      out[s * A + a] = std::move(o);
    }
  }
  t.layout_.K = K;
  RequireMemory(Str("model '", model.name(), "' (", t.num_nodes(), " states)"),
                EstimateTableBytes(t.layout_), options.memory_limit);
  t.idx_.assign(t.num_nodes() * A * K, t.violation_sink());
  t.w_.assign(t.num_nodes() * A * K, 0.0);
  t.reward_.assign(t.num_nodes() * A, 0.0);
  for (std::int64_t s : t.free_nodes_) {
    for (int a = 0; a < A; ++a) {
      const std::int64_t e = t.Entry(s, a);
      int k = 0;
      double r = 0;
      for (const auto& o : out[s * A + a]) {
        const NodeKind nk = t.kind_[o.next];
        t.idx_[e + k] = nk == NodeKind::kGoal        ? t.goal_sink()
                        : nk == NodeKind::kViolation ? t.violation_sink()
                                                     : static_cast<std::int32_t>(o.next);
        t.w_[e + k] = o.p;
        if (nk == NodeKind::kGoal) t.stats_.pairs_to_goal++;
        if (nk == NodeKind::kViolation) t.stats_.pairs_to_violation++;
        r += o.p * o.reward;
        ++k;
      }
      t.reward_[s * A + a] = r;
    }
  }
  t.stats_.seconds = SecondsSince(start);
  return t;
}

SuccessorTable BuildSuccessors(const ContinuousModel& model, const Grid& grid,
                               const SuccessorOptions& options, Progress& progress) {
  return SuccessorBuilder::Continuous(model, grid, options, progress);
}

SuccessorTable BuildSuccessors(const TabularModel& model, const SuccessorOptions& options) {
  return SuccessorBuilder::Tabular(model, options);
}

}  // namespace frdp
