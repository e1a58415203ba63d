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

double EstimateSolveBytes(const Grid& grid, int num_actions, int /*drift_free_axes*/) {
  const double n = static_cast<double>(grid.size());
  const double pairs = n * num_actions;
  const double table = pairs * (grid.stencil_size() * (4.0 + 8.0) + 8.0);  // idx, w, reward
  const double nodes = n * (1 + 8 + 3 * 8 + 4);  // kind, free list, F/F_new/scratch, policy
  return table + nodes;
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
  RequireMemory(Str("grid '", grid.name(), "' (", grid.size(), " nodes x ", A, " actions)"),
                EstimateSolveBytes(grid, A), options.memory_limit);
  RequireIndexable(grid);

  SuccessorTable t;
  t.num_nodes = grid.size();
  t.num_actions = A;
  t.K = grid.stencil_size();
  t.kind.resize(t.num_nodes);
  t.out_of_box_face.assign(2 * n, 0);
  const auto& actions = model.actions();

  // Node kinds, with violation winning over the goal: g := g (1 + c).
#pragma omp parallel for schedule(static)
  for (std::int64_t i = 0; i < t.num_nodes; ++i) {
    std::array<double, 16> x;
    grid.Point(i, x.data());
    t.kind[i] = model.Violates(x.data())  ? NodeKind::kViolation
                : model.InGoal(x.data()) ? NodeKind::kGoal
                                         : NodeKind::kFree;
  }
  for (std::int64_t i = 0; i < t.num_nodes; ++i)
    if (t.kind[i] == NodeKind::kFree) t.free_nodes.push_back(i);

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
#pragma omp parallel
  {
    FlowIntegrator flow(model, options.integrator);
    std::array<double, 16> x, x1;
    std::array<int, 16> multi;
#pragma omp for schedule(dynamic, 64)
    for (std::int64_t f = 0; f < num_flows; ++f) {
      const std::int64_t s = f / A;
      const int a = static_cast<int>(f % A);
      std::int64_t rem = s;
      for (int d = n - 1; d >= 0; --d) {
        if (drift_free[d]) {
          multi[d] = 0;
        } else {
          multi[d] = static_cast<int>(rem % grid.axis(d).n);
          rem /= grid.axis(d).n;
        }
      }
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

  // Stencils of the exact successors x' = x + δ, classified at x' itself.
  const std::int64_t entries = t.num_nodes * A * t.K;
  t.idx.assign(entries, t.violation_sink());
  t.w.assign(entries, 0.0);
  t.reward.assign(t.num_nodes * A, 0.0);
  const int nfaces = 2 * n;
  std::int64_t to_goal = 0, to_violation = 0, oob = 0;
  std::vector<std::int64_t> faces(nfaces, 0);
  progress.Begin("successor stencils", static_cast<long long>(t.free_nodes.size()));
#pragma omp parallel
  {
    std::array<double, 16> x, xn;
    std::array<int, 16> multi;
    std::vector<std::int64_t> my_faces(nfaces, 0);
    std::int64_t my_goal = 0, my_violation = 0, my_oob = 0;
#pragma omp for schedule(static)
    for (std::size_t k = 0; k < t.free_nodes.size(); ++k) {
      const std::int64_t i = t.free_nodes[k];
      grid.Multi(i, multi.data());
      std::int64_t s = 0;
      for (int d = 0; d < n; ++d) {
        x[d] = grid.axis(d).node(multi[d]);
        s += sub_stride[d] * multi[d];
      }
      for (int a = 0; a < A; ++a) {
        const std::int64_t e = t.Entry(i, a);
        t.reward[i * A + a] = model.Reward(x.data(), actions[a].data());
        const double* off = &offset[(s * A + a) * n];
        for (int d = 0; d < n; ++d) xn[d] = x[d] + off[d];
        const int face = grid.OutsideFace(xn.data());
        if (face >= 0) {
          ++my_faces[face];
          ++my_oob;
          ++my_violation;
          t.w[e] = 1.0;  // idx already the violation sink
          continue;
        }
        grid.Wrap(xn.data());
        if (model.Violates(xn.data())) {
          ++my_violation;
          t.w[e] = 1.0;
        } else if (model.InGoal(xn.data())) {
          ++my_goal;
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
      for (int f = 0; f < nfaces; ++f) faces[f] += my_faces[f];
    }
  }
  progress.End();
  t.pairs_to_goal = to_goal;
  t.pairs_to_violation = to_violation;
  t.out_of_box = oob;
  t.out_of_box_face = faces;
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
